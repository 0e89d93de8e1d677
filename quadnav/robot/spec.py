"""Robot value objects: the spec read from ``robots/<name>/robot.yaml`` and the limbs' reach.

Limbs use the report's numbering: 1 front left, 2 front right, 3 back right, 4 back left,
so the report's step order [3, 2, 4, 1] is back right, front right, back left, front left.
Arrays indexed by limb use ``limb - 1``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from quadnav.robot.limb_underside import LimbUnderside
    from quadnav.robot.reach_model import VerticalReach
    from quadnav.robot.torso_reach import TorsoReach

LIMB_NAMES = {1: "front_left", 2: "front_right", 3: "back_right", 4: "back_left"}


@dataclass(frozen=True)
class LimbSpec:
    number: int  # 1..4, the report's numbering
    joints: tuple[str, ...]  # URDF joint names, shoulder to foot
    foot_link: str  # URDF link whose origin is the foot contact point's centre
    base_state: tuple[float, float]  # nominal foot (x, y) in the torso frame


@dataclass(frozen=True)
class RobotSpec:
    name: str
    urdf: Path
    limbs: tuple[LimbSpec, ...]  # ordered by number: limbs[0] is limb 1
    foot_radius: float  # end-effector radius (m): the cost map's window, the foot collision sphere
    nominal_height: float  # torso height above the ground in the base state (m)
    step_order: tuple[int, ...] = (3, 2, 4, 1)
    foot_orientation: bool = False  # True when a foot's orientation can be commanded (7-DOF limbs)
    allowed_collisions: tuple[
        tuple[str, str], ...
    ] = ()  # link pairs never reported as self-collision
    torso_link: str = "base_link"
    source: Path | None = None  # the YAML it came from, for error messages
    # Robot-scaled defaults of the planners and the gait (their config's ``null``). A spec
    # without them gets robosimian's (the report's) values scaled by size: see _scaled.
    step_length: float | None = None  # the step planner's dL (m); robosimian: the report's 0.175
    stability_target: float | None = None  # support margin that costs nothing (m); robosimian 0.25
    step_height: float | None = None  # the crawl's swing apex above the chord (m); robosimian 0.12
    vertical_range: float | None = None  # crawl torso rotation: foot's vertical range (m); 0.25
    support_margin: float | None = None  # crawl: support triangle shrunk by this (m); 0.05
    foothold_spacing: float | None = None  # the scatter list's granularity (m); robosimian 0.1
    limb_clearance: float | None = None  # step planner: a planted limb clears faces by (m); 0.02

    def __post_init__(self) -> None:
        for key, value in _scaled(self).items():
            if getattr(self, key) is None:
                object.__setattr__(self, key, value)

    @property
    def base_state(self) -> np.ndarray:
        """``(4, 2)`` nominal foot positions in the torso frame, limb order 1..4."""
        return np.array([limb.base_state for limb in self.limbs], dtype=np.float64)

    @property
    def foot_links(self) -> tuple[str, ...]:
        return tuple(limb.foot_link for limb in self.limbs)


def square_stance_margin(base_state: np.ndarray) -> float:
    """The smallest support-triangle centroid margin of the base state (m), over the 4 swings.

    The centroid's distance to a triangle's nearest edge is ``2 area / (3 longest edge)``;
    about 0.30 m for robosimian's 1.34 x 1.22 m stance.
    """
    b = np.asarray(base_state, dtype=np.float64)
    out = []
    for swing in range(4):
        p, q, r = b[[k for k in range(4) if k != swing]]
        area2 = abs((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))
        longest = max(np.hypot(*(q - p)), np.hypot(*(r - p)), np.hypot(*(r - q)))
        out.append(area2 / (3.0 * longest) if longest > 0 else 0.0)
    return float(min(out))


def _scaled(spec: RobotSpec) -> dict[str, float]:
    """Robosimian's values (the report's) scaled to another robot, for specs that omit them:
    dL, the swing apex, the vertical range, the footholds' spacing and the limb clearance by
    the nominal height (0.175, 0.12, 0.25, 0.1 and 0.02 at 0.65 m), the stability target and
    the crawl's support shrink by the base state's support margin (0.25 and 0.05 of
    robosimian's 0.30)."""
    h = float(spec.nominal_height)
    return {
        "step_length": 0.175 / 0.65 * h,
        "stability_target": 0.25 / 0.30 * square_stance_margin(spec.base_state),
        "step_height": 0.12 / 0.65 * h,
        "vertical_range": 0.25 / 0.65 * h,
        "support_margin": 0.05 / 0.30 * square_stance_margin(spec.base_state),
        "foothold_spacing": 0.1 / 0.65 * h,
        "limb_clearance": 0.02 / 0.65 * h,
    }


@dataclass(frozen=True, eq=False)
class Reach:
    """What each limb can reach, sampled from the kinematic model (cached per robot).

    - ``pair_distance[i, j] = (min, max)``: the horizontal distance between feet i+1 and
      j+1 over sampled feasible stances (the step planner's validity ranges).
    - ``foot_radius[i]``: how far (horizontally) foot i+1 can be from its base-state
      position with the torso at its nominal pose (the step planner's successor radius).
    - ``range_radius[i]``: how far (horizontally) the torso can be from its nominal place
      relative to foot i+1 (foot minus the rotated base-state offset) before the limb runs
      out of range: the gait's range circles.
    """

    pair_distance: np.ndarray  # (4, 4, 2)
    foot_radius: np.ndarray  # (4,)
    range_radius: np.ndarray  # (4,)
    extras: dict = field(default_factory=dict)
    # the limbs' lowest points in stance (robot/limb_underside.py): what the step planner's
    # limb clearance checks footholds against; None (a hand-made Reach) skips that check
    underside: LimbUnderside | None = None
    # the range circles' radius against a foot's vertical offset (reach_model.VerticalReach);
    # None: the ellipse of RobotSpec.vertical_range
    vertical: VerticalReach | None = None
    # the limbs' hip-to-wrist bands, the feet's upright rotations and the body's underside
    # points (robot/torso_reach.py): what the step planner's torso pose check serves a step
    # with; None (a hand-made Reach) skips that check
    torso: TorsoReach | None = None
