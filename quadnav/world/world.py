"""The World value object and the WorldGenerator interface."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np
import trimesh

from quadnav.errors import ConfigError

Pose2 = tuple[float, float, float]  # torso (x, y, yaw) in metres and radians
Region = tuple[float, float, float, float]  # (xmin, ymin, xmax, ymax)


@dataclass(eq=False)
class World:
    """Terrain meshes plus named obstacles, a region and a start and goal torso pose.

    ``terrain`` is what the robot walks on; ``obstacles`` are things that stand on it
    (boxes, platforms). Both are ray cast for the height map; both are collision geometry.
    """

    name: str
    terrain: list[trimesh.Trimesh]
    region: Region
    start: Pose2
    goal: Pose2
    obstacles: dict[str, trimesh.Trimesh] = field(default_factory=dict)

    def __post_init__(self) -> None:
        xmin, ymin, xmax, ymax = self.region
        if not (xmax > xmin and ymax > ymin):
            raise ConfigError(
                f"world.region={list(self.region)}: needs xmin < xmax and ymin < ymax"
            )
        for key, pose in (("start", self.start), ("goal", self.goal)):
            if len(pose) != 3 or not np.all(np.isfinite(pose)):
                raise ConfigError(
                    f"world.{key}={list(pose)}: must be three finite numbers [x, y, yaw]"
                )
            x, y = pose[0], pose[1]
            if not (xmin <= x <= xmax and ymin <= y <= ymax):
                raise ConfigError(
                    f"world.{key}=[{x:g}, {y:g}, ...] lies outside world.region={list(self.region)}"
                )

    @property
    def meshes(self) -> list[trimesh.Trimesh]:
        """Every mesh of the world: terrain first, then obstacles."""
        return [*self.terrain, *self.obstacles.values()]

    def combined_mesh(self) -> trimesh.Trimesh:
        """All meshes as one (for ray casting and mesh-based collision)."""
        meshes = self.meshes
        return meshes[0] if len(meshes) == 1 else trimesh.util.concatenate(meshes)


class WorldGenerator(ABC):
    """Builds a World from its config (``world`` group).

    Receives its parameters in the constructor (region, start, goal, seed and the
    generator's own); ``build()`` returns the World. Raises ``ConfigError`` for parameters
    out of range and ``InputError`` for a mesh file that is missing or unreadable.
    """

    @abstractmethod
    def build(self) -> World: ...
