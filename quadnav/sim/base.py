"""The Simulator interface (``sim`` group): physics replay of a planned motion."""

from __future__ import annotations

from abc import ABC, abstractmethod

from quadnav.world.world import World


class Simulator(ABC):
    """Replays a Motion under physics.

    ``replay`` receives the Motion, the World and the RobotModel; returns a dict of result
    columns (``sim_fell``, ``sim_torso_err_m`` ...) and may add a ``"trace"`` entry of
    simulated poses for the MCAP writer. Raises ``ConfigError`` (constructor) for bad
    parameters and ``InputError`` for a motion or robot it cannot replay (empty, NaN, an
    unloadable URDF); a robot that falls is a result (``sim_fell``), not an error.
    """

    @abstractmethod
    def replay(self, motion, world: World, robot) -> dict: ...


class NoSimulator(Simulator):
    """``sim=none``: no physics replay."""

    def replay(self, motion, world: World, robot) -> dict:
        return {}
