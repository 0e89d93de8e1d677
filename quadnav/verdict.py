"""What makes a run a success: the goal reached by a clean walk.

A run that planned and walked is judged on its result row. Every check that fails adds a
reason to ``failure_reasons``, in the order below; the first one becomes the row's
``status``, so a table can count why runs failed without hiding a second problem:

| reason | the walk (or its physics replay) ... |
| --- | --- |
| ``off_goal`` | ended farther than ``goal_tolerance_m`` from the goal |
| ``ik_failure`` | had at least one tick whose full-body IK failed |
| ``self_collision`` | had some time with the robot touching itself |
| ``env_collision`` | had some time with the robot in the terrain or an obstacle |
| ``unstable`` | let the static stability margin reach zero or below |
| ``sim_fell`` | fell in the physics replay (``sim_fall_reason`` says how) |
| ``sim_off_goal`` | ended, in the physics replay, farther than ``goal_tolerance_m`` from the goal |

``success`` is true only when there is no reason at all. A run that stopped before the
walk (``stop_after``) is not judged: its ``success`` is null and its status ``stopped``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

WALK_FAILURES: tuple[str, ...] = (
    "off_goal",
    "ik_failure",
    "self_collision",
    "env_collision",
    "unstable",
    "sim_fell",
    "sim_off_goal",
)


def failure_reasons(row: Mapping[str, Any], tolerance: float, replayed: bool) -> list[str]:
    """The walk failures of ``row`` (a result row after the motion stage), in WALK_FAILURES order.

    ``replayed``: a physics replay ran, so its fall and final torso count too. A metric that
    is missing (null) fails its check: nothing unmeasured passes.
    """
    reasons = []
    if not row.get("goal_reached"):
        reasons.append("off_goal")
    if (row.get("ik_failures") is None) or row["ik_failures"] > 0:
        reasons.append("ik_failure")
    if not _zero(row.get("self_collision_s")):
        reasons.append("self_collision")
    if not _zero(row.get("env_collision_s")):
        reasons.append("env_collision")
    margin = row.get("min_stability_margin_m")
    if margin is None or not margin > 0:
        reasons.append("unstable")
    if replayed:
        if row.get("sim_fell") is not False:
            reasons.append("sim_fell")
        err = row.get("sim_goal_err_m")
        if err is None or not err <= tolerance:
            reasons.append("sim_off_goal")
    return reasons


def _zero(seconds: Any) -> bool:
    return seconds is not None and seconds == 0
