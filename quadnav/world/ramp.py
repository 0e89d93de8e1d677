"""The ramp world (``world=ramp``): a tilted plane, the known answer for slopes.

The plane passes through the region's centre at z = 0 and rises at ``slope_deg`` degrees
in the direction ``yaw_deg`` (0 = +x): ``z = tan(slope) * ((x - cx) cos(yaw) + (y - cy) sin(yaw))``,
so its gradient is ``tan(slope) * (cos(yaw), sin(yaw))`` everywhere.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh

from quadnav.errors import ConfigError
from quadnav.world.generator import TERRAIN_MARGIN, RegionWorldGenerator, finite_number
from quadnav.world.primitives import height_field_quad
from quadnav.world.world import Region


class RampWorld(RegionWorldGenerator):
    """A plane of slope ``slope_deg`` (in (-90, 90)) rising towards heading ``yaw_deg``."""

    def __init__(
        self,
        name: str,
        region: Sequence[float],
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        slope_deg: float = 10.0,
        yaw_deg: float = 0.0,
        seed: int = 0,
    ) -> None:
        super().__init__(name, region, start, goal, seed)
        self.slope_deg = finite_number(slope_deg, "world.slope_deg")
        if not -90.0 < self.slope_deg < 90.0:
            raise ConfigError(f"world.slope_deg={slope_deg}: must be in (-90, 90) degrees")
        self.yaw_deg = finite_number(yaw_deg, "world.yaw_deg")

    @property
    def gradient(self) -> tuple[float, float]:
        """The plane's exact (dz/dx, dz/dy)."""
        t, yaw = np.tan(np.radians(self.slope_deg)), np.radians(self.yaw_deg)
        return float(t * np.cos(yaw)), float(t * np.sin(yaw))

    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        gx, gy = self.gradient
        cx, cy = (region[0] + region[2]) / 2, (region[1] + region[3]) / 2
        return [
            height_field_quad(region, TERRAIN_MARGIN, lambda x, y: gx * (x - cx) + gy * (y - cy))
        ]
