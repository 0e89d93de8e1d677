"""The flat world (``world=flat``): a horizontal plane at z = 0.

A plane has no layout to vary, so ``experiment=terrain_suite`` varies its start and goal:
``random_poses`` (``quadnav.world.poses``) draws them from ``seed``.
"""

from __future__ import annotations

import trimesh

from quadnav.world.generator import TERRAIN_MARGIN, RegionWorldGenerator
from quadnav.world.primitives import ground_quad
from quadnav.world.world import Region


class FlatWorld(RegionWorldGenerator):
    """A plane covering the region (plus a margin); no obstacles."""

    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        return [ground_quad(region, TERRAIN_MARGIN)]
