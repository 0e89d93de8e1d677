"""The terraces world (``world=terraces``): terraces up and then down across the route.

Like the report's step worlds. Along +x (start -> goal) the floor at z = 0 gives way, at
``first_edge`` metres from the region's left side, to terraces rising by each of
``step_heights`` in turn (0.10-0.40 m each), then descending the same steps in reverse
order back to the floor: n heights give 2n - 1 terraces, each ``tread`` metres deep, the
highest one at ``sum(step_heights)``. Every edge is a line of constant x, nudged off the
usual cell lattice (``primitives.OFF_LATTICE``), and every terrace spans the region's whole
width, so each route climbs and descends all of them.

On each terrace lie ``blocks_per_terrace`` low blocks (sizes as in the blocks world, heights
``block_height``, any yaw), seeded, each wholly on its terrace and ``edge_clearance`` from
its edges, kept off the cell lattices like the blocks world's. Terraces and blocks are
convex obstacle meshes (``terrace_1`` ..., ``block_000`` ...) on a floor quad.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh

from quadnav.errors import ConfigError
from quadnav.world.blocks import Block, draw_block, off_lattice, size_range
from quadnav.world.generator import TERRAIN_MARGIN, RegionWorldGenerator, finite_number
from quadnav.world.primitives import OFF_LATTICE, box, ground_quad
from quadnav.world.world import Region

STEP_RANGE = (0.10, 0.40)  # each step height (metres): the report's terraces
_TRIES = 500  # centres drawn per block before giving up


class TerracesWorld(RegionWorldGenerator):
    """Terraces of ``step_heights`` up, then the same steps down, with a few blocks on them."""

    def __init__(
        self,
        name: str,
        region: Sequence[float],
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        seed: int = 0,
        step_heights: Sequence[float] = (0.15, 0.25, 0.35),
        tread: float = 1.0,
        first_edge: float = 3.0,
        blocks_per_terrace: int = 2,
        block_height: Sequence[float] = (0.10, 0.15),
        block_length: Sequence[float] = (0.1, 0.9),
        block_width: Sequence[float] = (0.1, 0.35),
        edge_clearance: float = 0.1,
    ) -> None:
        super().__init__(name, region, start, goal, seed)
        if isinstance(step_heights, str | bytes) or not isinstance(step_heights, Sequence):
            raise ConfigError(
                f"world.step_heights={step_heights!r}: must be a list of step heights (metres)"
            )
        heights = [finite_number(h, "world.step_heights") for h in step_heights]
        lo, hi = STEP_RANGE
        if not heights or not all(lo <= h <= hi for h in heights):
            raise ConfigError(
                f"world.step_heights={list(step_heights)}: needs at least one, "
                f"each in [{lo:.2f}, {hi:.2f}] m"
            )
        self.step_heights = tuple(heights)
        self.tread = finite_number(tread, "world.tread")
        if self.tread < 0.3:
            raise ConfigError(f"world.tread={tread}: must be >= 0.3 (metres per terrace)")
        self.first_edge = finite_number(first_edge, "world.first_edge")
        if isinstance(blocks_per_terrace, bool) or not isinstance(blocks_per_terrace, int):
            raise ConfigError(
                f"world.blocks_per_terrace={blocks_per_terrace!r}: must be an integer >= 0"
            )
        if blocks_per_terrace < 0:
            raise ConfigError(f"world.blocks_per_terrace={blocks_per_terrace}: must be >= 0")
        self.blocks_per_terrace = blocks_per_terrace
        self.sizes = (
            size_range(block_length, "world.block_length", 0.01, 5.0),
            size_range(block_width, "world.block_width", 0.01, 5.0),
            size_range(block_height, "world.block_height", 0.01, 1.0),
        )
        self.edge_clearance = finite_number(edge_clearance, "world.edge_clearance")
        if self.edge_clearance < 0:
            raise ConfigError(f"world.edge_clearance={edge_clearance}: must be >= 0 (metres)")
        if self.region is not None:
            self._check_fits(self.region)
        self._blocks: dict[Region, list[Block]] = {}

    # ---- the terraces --------------------------------------------------------------------
    def levels(self) -> tuple[float, ...]:
        """The height of each terrace in order along +x (up, then down again)."""
        up = np.cumsum(self.step_heights)
        return tuple(float(v) for v in np.concatenate([up, up[-2::-1]]))

    def edges(self, region: Region) -> tuple[float, ...]:
        """x of every edge: the first terrace's near edge, ..., the last one's far edge."""
        x0 = region[0] + self.first_edge + OFF_LATTICE
        return tuple(x0 + i * self.tread for i in range(len(self.levels()) + 1))

    def _check_fits(self, region: Region) -> None:
        xmin, _, xmax, _ = region
        edges = self.edges(region)
        if not (xmin < edges[0] and edges[-1] < xmax):
            raise ConfigError(
                f"world.first_edge={self.first_edge}, world.tread={self.tread}: the terraces "
                f"span x = {edges[0]:.2f} to {edges[-1]:.2f}, outside world.region's x range "
                f"({xmin:g}, {xmax:g})"
            )

    def level_at(self, x: float, region: Region) -> float:
        """The terrace height (without blocks) at ``x``: 0 on the floor."""
        edges = self.edges(region)
        i = int(np.searchsorted(edges, x, side="right"))
        return self.levels()[i - 1] if 0 < i < len(edges) else 0.0

    # ---- the blocks on them -----------------------------------------------------------------
    def blocks(self) -> list[Block]:
        """``blocks_per_terrace`` blocks on each terrace, drawn from ``seed``."""
        region = self._region()
        if region not in self._blocks:
            rng = np.random.default_rng([self.seed, 6271])
            _, ymin, _, ymax = region
            edges, c = self.edges(region), self.edge_clearance
            out: list[Block] = []
            for i, level in enumerate(self.levels()):
                x0, x1 = edges[i], edges[i + 1]
                for _ in range(self.blocks_per_terrace):
                    for _ in range(_TRIES):
                        x, y = rng.uniform([x0, ymin], [x1, ymax])
                        block = draw_block(rng, x, y, self.sizes, z0=level)
                        corners = block.corners()
                        # 1 cm to spare for off_lattice's nudge
                        if (
                            corners[:, 0].min() >= x0 + c + 0.01
                            and corners[:, 0].max() <= x1 - c - 0.01
                            and corners[:, 1].min() >= ymin + 0.01
                            and corners[:, 1].max() <= ymax - 0.01
                        ):
                            out.append(block)
                            break
                    else:
                        raise ConfigError(
                            f"world.tread={self.tread}: no room for the blocks on a terrace "
                            f"with world.edge_clearance={c} (smaller world.block_length?)"
                        )
            self._blocks[region] = off_lattice(out, rng, region[:2])
        return self._blocks[region]

    # ---- meshes ---------------------------------------------------------------------------
    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        return [ground_quad(region, TERRAIN_MARGIN)]

    def obstacles(self, region: Region) -> dict[str, trimesh.Trimesh]:
        self._check_fits(region)
        _, ymin, _, ymax = region
        m, edges = TERRAIN_MARGIN, self.edges(region)
        out = {
            f"terrace_{i + 1}": box((edges[i], ymin - m, 0.0), (edges[i + 1], ymax + m, level))
            for i, level in enumerate(self.levels())
        }
        out.update({f"block_{i:03d}": b.mesh() for i, b in enumerate(self.blocks())})
        return out
