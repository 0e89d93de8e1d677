"""Robot value objects: the spec read from ``robots/<name>/robot.yaml`` and the limbs' reach.

Limbs use the report's numbering: 1 front left, 2 front right, 3 back right, 4 back left,
so the report's step order [3, 2, 4, 1] is back right, front right, back left, front left.
Arrays indexed by limb use ``limb - 1``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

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

    @property
    def base_state(self) -> np.ndarray:
        """``(4, 2)`` nominal foot positions in the torso frame, limb order 1..4."""
        return np.array([limb.base_state for limb in self.limbs], dtype=np.float64)

    @property
    def foot_links(self) -> tuple[str, ...]:
        return tuple(limb.foot_link for limb in self.limbs)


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
