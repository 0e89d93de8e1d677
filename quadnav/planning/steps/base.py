"""The StepPlanner interface (``planner/steps`` group) and its FootstepPlan result."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np

from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.body.base import BodyPath
from quadnav.robot.spec import Reach, RobotSpec
from quadnav.world.world import Pose2


@dataclass(frozen=True, eq=False)
class FootstepPlan:
    """A footstep sequence. Limb arrays are in limb order 1..4 (index = limb - 1).

    - ``initial``: ``(4, 3)`` footholds before the first step.
    - ``legs``: ``(s,)`` the limb (1..4) that moves at each step.
    - ``stances``: ``(s, 4, 3)`` the four footholds *after* each step.
    - ``indices``: ``(s + 1, 4)`` scatter-list indices of the footholds, initial first.
    """

    initial: np.ndarray
    legs: np.ndarray
    stances: np.ndarray
    indices: np.ndarray
    cost: float
    expansions: int
    search_s: float
    min_stability_margin_m: float = float("nan")
    # candidate footholds the search turned down, per rule (the planner's own names)
    rejections: dict = field(default_factory=dict)
    # the largest factor the search's heuristic weight grew to (1: it never stalled long
    # enough to grow it: the plan is plain A*'s; the weight returns to 1 past a plateau)
    inflation: float = 1.0

    @property
    def n_steps(self) -> int:
        return len(self.legs)

    @property
    def targets(self) -> np.ndarray:
        """``(s, 3)`` where the moving foot lands at each step."""
        return self.stances[np.arange(self.n_steps), self.legs - 1]

    def before(self, step: int) -> np.ndarray:
        """``(4, 3)`` footholds just before step ``step``."""
        return self.initial if step == 0 else self.stances[step - 1]


class StepPlanner(ABC):
    """Plans which foot moves where along the body path.

    ``plan`` receives the TerrainMaps (scatter list, cost, height), the BodyPath, the
    RobotSpec (base state, step order), the limbs' Reach, and the start and goal poses;
    returns a FootstepPlan whose last stance puts the estimated torso pose within the goal
    threshold. Raises ``StageFailure`` with status ``no_step_plan`` (with
    ``step_search_s`` and ``step_expansions`` in its metrics) when it cannot.
    """

    @abstractmethod
    def plan(
        self,
        maps: TerrainMaps,
        body_path: BodyPath,
        robot: RobotSpec,
        reach: Reach,
        start: Pose2,
        goal: Pose2,
    ) -> FootstepPlan: ...

    def replan(
        self,
        maps: TerrainMaps,
        body_path: BodyPath,
        robot: RobotSpec,
        reach: Reach,
        goal: Pose2,
        stance: np.ndarray,
        next_leg: int,
        banned: frozenset = frozenset(),
    ) -> FootstepPlan:
        """A plan from a stance mid-walk, for the gait's closed loop.

        ``stance (4,)``: the scatter-list indices the feet stand on; ``next_leg``: the limb
        whose turn it is; ``banned``: moves not to make, each ``(i, j, k, l, leg, landing)``
        (the stance's indices, the moving limb and the landing's index). Raises
        ``StageFailure`` like ``plan``. A planner without it raises NotImplementedError,
        and the gait then walks its plan open loop.
        """
        raise NotImplementedError(f"{type(self).__name__} cannot re-plan mid-walk")
