"""The Gait interface (``gait`` group) and its Motion result."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np

from quadnav.collision.base import CollisionChecker
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.steps.base import FootstepPlan


@dataclass(frozen=True, eq=False)
class Motion:
    """A timed motion at a fixed control rate: one row per tick.

    Limb arrays are in limb order 1..4. ``torso`` rows are (x, y, z, qx, qy, qz, qw).
    """

    dt: float
    torso: np.ndarray  # (t, 7)
    joints: np.ndarray  # (t, n_joints), the robot model's joint order
    feet: np.ndarray  # (t, 4, 3) commanded foot positions
    stance: np.ndarray  # (t, 4) bool: foot on the ground
    ik_ok: np.ndarray  # (t,) bool
    self_collision: np.ndarray  # (t,) bool
    env_collision: np.ndarray  # (t,) bool
    stability_margin: np.ndarray  # (t,) metres; negative = CoM projection outside support
    step_index: np.ndarray  # (t,) which footstep the tick belongs to
    joint_names: tuple[str, ...] = ()
    flags: tuple[str, ...] = ()  # notable events, e.g. "step 4: empty support region"
    extras: dict = field(default_factory=dict)

    @property
    def n_ticks(self) -> int:
        return len(self.torso)

    @property
    def times(self) -> np.ndarray:
        return self.dt * np.arange(self.n_ticks)

    @property
    def duration_s(self) -> float:
        return self.dt * max(self.n_ticks - 1, 0)


class Gait(ABC):
    """Turns a footstep sequence into a timed, checked motion.

    ``run`` receives the FootstepPlan, the TerrainMaps, the RobotModel and a
    CollisionChecker; returns a Motion. Infeasible ticks are flagged in the Motion
    (``ik_ok`` False, collision flags), never raised; the constructor raises
    ``ConfigError`` for bad parameters.

    A gait with ``closed_loop`` True takes ``replan=`` too: a callable ``(stance indices
    (4,), next leg, banned moves) -> FootstepPlan | None`` that re-plans the rest of the
    walk from a stance (``StepPlanner.replan``); the pipeline passes it.
    """

    closed_loop: bool = False

    @abstractmethod
    def run(
        self, plan: FootstepPlan, maps: TerrainMaps, robot, collision: CollisionChecker
    ) -> Motion: ...
