"""RegionWorldGenerator: the parameters every built-in world shares, checked once.

Every ``world`` option file gives ``name``, ``seed``, ``region`` ([xmin, ymin, xmax,
ymax], metres), ``start`` and ``goal`` (torso [x, y, yaw], metres and radians). Subclasses
add their own parameters and implement ``terrain()`` (and ``obstacles()`` if they have
any); ``build()`` assembles the World, whose own checks reject a start or goal outside the
region.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import trimesh

from quadnav.errors import ConfigError
from quadnav.validate import number
from quadnav.world.poses import RandomPoses
from quadnav.world.world import Pose2, Region, World, WorldGenerator

# How far terrain meshes reach beyond the region, so the rays of the border cells hit the
# surface instead of grazing its edge (metres).
TERRAIN_MARGIN = 0.5


def finite_number(value, key: str) -> float:
    """``value`` as a finite float, or ConfigError naming ``key`` (quadnav.validate's wording)."""
    return number(value, key)


def number_list(value, n: int, key: str, what: str) -> tuple[float, ...]:
    """``value`` as ``n`` finite floats, or ConfigError naming ``key``."""
    if isinstance(value, str | bytes) or not isinstance(value, Sequence) or len(value) != n:
        raise ConfigError(f"{key}={value!r}: must be a list of {n} numbers {what}")
    return tuple(finite_number(v, key) for v in value)


class RegionWorldGenerator(WorldGenerator):
    """Base of the built-in worlds: validates name, seed, region, start and goal."""

    def __init__(
        self,
        name: str,
        region: Sequence[float] | None,
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        seed: int = 0,
        random_poses: Mapping[str, Any] | None = None,
    ) -> None:
        self.name = str(name)
        # drawn from the seed instead of start and goal (quadnav.world.poses)
        self.random_poses = None if random_poses is None else RandomPoses.from_mapping(random_poses)
        self._drawn: dict[Region, tuple[Pose2, Pose2]] = {}
        try:
            self.seed = int(seed)
        except (TypeError, ValueError):
            raise ConfigError(f"world.seed={seed!r}: must be an integer") from None
        self.region: Region | None = None
        if region is not None:
            xmin, ymin, xmax, ymax = number_list(
                region, 4, "world.region", "[xmin, ymin, xmax, ymax]"
            )
            if not (xmax > xmin and ymax > ymin):
                raise ConfigError(f"world.region={list(region)}: needs xmin < xmax and ymin < ymax")
            self.region = (xmin, ymin, xmax, ymax)
        self.start: Pose2 | None = (
            None if start is None else number_list(start, 3, "world.start", "[x, y, yaw]")
        )  # type: ignore[assignment]
        self.goal: Pose2 | None = (
            None if goal is None else number_list(goal, 3, "world.goal", "[x, y, yaw]")
        )  # type: ignore[assignment]
        if self.region is not None and self.random_poses is None:
            # a start or goal outside the region is a config error: say so before any work starts
            World(self.name, [], self.region, *self._poses(self.region))

    # ---- what subclasses provide -------------------------------------------------------------
    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        """The meshes the robot walks on, covering ``region`` plus TERRAIN_MARGIN."""
        raise NotImplementedError(f"{type(self).__name__} must implement terrain(region)")

    def obstacles(self, region: Region) -> dict[str, trimesh.Trimesh]:
        return {}

    # ---- random poses (``random_poses``) ---------------------------------------------------
    def pose_footprints(self, region: Region) -> list[tuple[float, float, float, float]]:
        """The x-y footprints random poses keep ``clearance`` from: every obstacle's bounds."""
        return [
            (m.bounds[0][0], m.bounds[0][1], m.bounds[1][0], m.bounds[1][1])
            for m in self.obstacles(region).values()
        ]

    def accept_poses(self, start: list[float], goal: list[float]) -> bool:
        """Whether this world can be built around drawn poses (a layout placed around them)."""
        return True

    # ---- the World ---------------------------------------------------------------------------
    def build(self) -> World:
        """The World: terrain, obstacles, region, start and goal (ConfigError if they disagree)."""
        region = self._region()
        start, goal = self._poses(region)
        return World(self.name, self.terrain(region), region, start, goal, self.obstacles(region))

    def _region(self) -> Region:
        if self.region is None:
            raise ConfigError("world.region=null: this world needs [xmin, ymin, xmax, ymax]")
        return self.region

    def _poses(self, region: Region) -> tuple[Pose2, Pose2]:
        """Start and goal: drawn from the seed with ``random_poses``; else as configured, null
        ones at the middle of the left and right edges, 15 % in."""
        if self.random_poses is not None:
            if region not in self._drawn:
                start, goal = self.random_poses.draw(
                    self.seed, region, self.pose_footprints(region), self.accept_poses
                )
                self._drawn[region] = (tuple(start), tuple(goal))  # type: ignore[assignment]
            return self._drawn[region]
        xmin, ymin, xmax, ymax = region
        inset, ymid = 0.15 * (xmax - xmin), 0.5 * (ymin + ymax)
        start = self.start if self.start is not None else (xmin + inset, ymid, 0.0)
        goal = self.goal if self.goal is not None else (xmax - inset, ymid, 0.0)
        return start, goal
