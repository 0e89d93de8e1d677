"""The step world (``world=step``): a flat floor and one step up across the path.

The step is a box of height ``step_height`` whose near edge is a line of constant x
(perpendicular to a start -> goal path along +x) at ``step_x`` (default: the region's
middle, nudged off the usual cell lattice); it spans the whole y extent of the region and
reaches past its far end, so the goal stands on top of it.
"""

from __future__ import annotations

from collections.abc import Sequence

import trimesh

from quadnav.errors import ConfigError
from quadnav.world.generator import TERRAIN_MARGIN, RegionWorldGenerator, finite_number
from quadnav.world.primitives import OFF_LATTICE, box, ground_quad
from quadnav.world.world import Region


class StepWorld(RegionWorldGenerator):
    """Floor at z = 0 and, for x > ``step_x``, a top at z = ``step_height`` (metres, > 0)."""

    def __init__(
        self,
        name: str,
        region: Sequence[float],
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        step_height: float = 0.1,
        step_x: float | None = None,
        seed: int = 0,
    ) -> None:
        super().__init__(name, region, start, goal, seed)
        self.step_height = finite_number(step_height, "world.step_height")
        if self.step_height <= 0:
            raise ConfigError(f"world.step_height={step_height}: must be > 0 (metres)")
        self.step_x = None if step_x is None else finite_number(step_x, "world.step_x")

    def edge_x(self, region: Region) -> float:
        """x of the step's edge."""
        if self.step_x is not None:
            return self.step_x
        return (region[0] + region[2]) / 2 + OFF_LATTICE

    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        return [ground_quad(region, TERRAIN_MARGIN)]

    def obstacles(self, region: Region) -> dict[str, trimesh.Trimesh]:
        xmin, ymin, xmax, ymax = region
        edge = self.edge_x(region)
        if not xmin < edge < xmax:
            raise ConfigError(
                f"world.step_x={edge}: must lie inside the region's x range ({xmin}, {xmax})"
            )
        m = TERRAIN_MARGIN
        return {"step": box((edge, ymin - m, 0.0), (xmax + m, ymax + m, self.step_height))}
