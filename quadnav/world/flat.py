"""The flat world (``world=flat``): a horizontal plane at z = 0.

``poses=random`` (``experiment=terrain_suite`` sets it) draws the start and goal from
``seed``, since a plane has no layout to vary: the start within 0.5 m of x = xmin + 1, the
goal within 0.5 m of x = xmax - 1 (so at least ``xmax - xmin - 3`` m apart: 7 m on the default
10 m region), y anywhere at least 1.5 m inside the region, and any heading at each.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh

from quadnav.errors import ConfigError
from quadnav.world.generator import TERRAIN_MARGIN, RegionWorldGenerator
from quadnav.world.primitives import ground_quad
from quadnav.world.world import Pose2, Region

POSES = ("fixed", "random")
_END_BAND = (1.0, 1.5)  # poses=random: the start and goal lie this far in from the x ends (m)
_SIDE_INSET = 1.5  # ... and at least this far in from the y edges (m)


class FlatWorld(RegionWorldGenerator):
    """A plane covering the region (plus a margin); no obstacles."""

    def __init__(
        self,
        name: str,
        region: Sequence[float] | None,
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        seed: int = 0,
        poses: str = "fixed",
    ) -> None:
        if poses not in POSES:
            raise ConfigError(f"world.poses={poses!r}: must be one of {', '.join(POSES)}")
        self.poses = poses
        super().__init__(name, region, start, goal, seed)

    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        return [ground_quad(region, TERRAIN_MARGIN)]

    def _poses(self, region: Region) -> tuple[Pose2, Pose2]:
        if self.poses == "fixed":
            return super()._poses(region)
        xmin, ymin, xmax, ymax = region
        if xmax - xmin < 2 * _END_BAND[1] + 1.0 or ymax - ymin < 2 * _SIDE_INSET:
            raise ConfigError(
                f"world.poses=random: world.region={list(region)} is too small "
                f"(needs > {2 * _END_BAND[1] + 1.0} m in x and {2 * _SIDE_INSET} m in y)"
            )
        rng = np.random.default_rng(self.seed)
        lo, hi = _END_BAND
        x0, x1 = xmin + rng.uniform(lo, hi), xmax - rng.uniform(lo, hi)
        y0, y1 = rng.uniform(ymin + _SIDE_INSET, ymax - _SIDE_INSET, size=2)
        yaw0, yaw1 = rng.uniform(-np.pi, np.pi, size=2)
        return (float(x0), float(y0), float(yaw0)), (float(x1), float(y1), float(yaw1))
