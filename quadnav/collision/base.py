"""The CollisionChecker interface (``collision`` group)."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class CollisionReport:
    self_pairs: tuple[tuple[str, str], ...] = ()  # link pairs in self-collision
    env_links: tuple[str, ...] = ()  # links touching terrain or obstacles (stance feet excused)
    min_env_distance: float = float(
        "inf"
    )  # signed: negative is penetration depth, where the backend can
    extras: dict = field(default_factory=dict)

    @property
    def self_collision(self) -> bool:
        return bool(self.self_pairs)

    @property
    def env_collision(self) -> bool:
        return bool(self.env_links)


class CollisionChecker(ABC):
    """Checks a robot configuration against itself and the world.

    Built with the ``RobotModel`` and the ``World`` (passed by the runner). ``check`` takes
    the torso pose ``(7,)`` (x, y, z, qx, qy, qz, qw), the joint vector and ``stance``
    ``(4,)`` bools (limb order 1..4): a stance foot's contact with the ground up to
    ``stance_tolerance`` metres deep is not a collision. Adjacent links and the spec's
    allowed pairs are never self-collisions. Returns a ``CollisionReport`` (colliding link
    pairs and links; a collision is reported, never raised). The constructor raises
    ``ConfigError`` for bad parameters and ``InputError`` for robot or world geometry the
    backend cannot load.
    """

    stance_tolerance: float = 0.02

    @abstractmethod
    def check(self, torso: np.ndarray, q: np.ndarray, stance: np.ndarray) -> CollisionReport: ...

    def check_batch(
        self, torsos: np.ndarray, qs: np.ndarray, stances: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Verdicts of ``n`` configurations: ``(self_collision (n,), env_collision (n,))``
        bools, for ``torsos (n, 7)``, ``qs (n, n_joints)``, ``stances (n, 4)``. The same
        verdicts as ``check`` tick by tick (this default does exactly that); backends
        override it with a cheaper batched broad phase."""
        n = len(torsos)
        self_col = np.zeros(n, dtype=bool)
        env_col = np.zeros(n, dtype=bool)
        for i in range(n):
            report = self.check(torsos[i], qs[i], stances[i])
            self_col[i], env_col[i] = report.self_collision, report.env_collision
        return self_col, env_col

    def close(self) -> None:  # noqa: B027 - optional hook: most backends hold nothing to release
        """Release backend resources (physics clients)."""
