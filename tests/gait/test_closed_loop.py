"""The closed loop: a step whose motion is not clean is undone and re-planned, not walked."""

from __future__ import annotations

import time

import pytest

from quadnav.app import runner
from quadnav.io import pickles

SHORT_FLAT = ["world=flat", "world.goal=[3.0,3.0,0.0]", "gait.cspace_planner=none"]
SABOTAGED = "planner.steps._target_=tests.gait.sabotaged.SabotagedPlanner"


@pytest.mark.slow
def test_a_step_made_infeasible_is_replanned_not_walked(cfg_factory, tmp_path):
    # open loop, the bad step is walked: the limb that stepped 0.8 m too far cannot hold on
    # while the others move
    cfg = cfg_factory(*SHORT_FLAT, SABOTAGED, "gait.max_replans=0")
    walked = runner.run(cfg, tmp_path / "open", skip_complete=False)
    assert walked["success"] is False
    assert walked["status"] == "ik_failure", walked.get("message")
    assert walked["step_replans"] == 0
    sabotaged = pickles.load(tmp_path / "open" / "plan.pkl")["footsteps"]
    k = sabotaged.n_steps // 2  # SabotagedPlanner's bad step
    leg = int(sabotaged.legs[k])
    bad = int(sabotaged.indices[k + 1, leg - 1])

    cfg = cfg_factory(*SHORT_FLAT, SABOTAGED)
    began = time.perf_counter()
    row = runner.run(cfg, tmp_path / "closed", skip_complete=False)
    elapsed = time.perf_counter() - began
    assert row["status"] == "ok", row.get("message")
    assert row["success"] is True and row["ik_failures"] == 0
    # the trouble shows two steps later (the others cannot move while that foot is out of
    # place); no plan exists from those stances, so the loop backs up to the bad step itself
    assert 1 <= row["step_replans"] <= 4
    # the re-plans' own search seconds: part of the run's, beside the first plan's
    assert 0 < row["replan_search_s"] < elapsed - row["step_search_s"]
    # plan.pkl holds the plan walked: the same first k steps, then never that landing
    walked_plan = pickles.load(tmp_path / "closed" / "plan.pkl")["footsteps"]
    assert (walked_plan.indices[: k + 1] == sabotaged.indices[: k + 1]).all()
    assert bad not in walked_plan.indices[k + 1 :, leg - 1]
    assert walked_plan.n_steps == row["n_steps"]
