"""The cinder-block course (``world=cinder_blocks``): like the DARPA Robotics Challenge's
rough-terrain course, 2.4 m wide, walked along +x.

1. The floor (z = 0) around the start, then a ramp up at ``ramp_slope_deg`` from x =
   ``ramp_start`` to a platform at ``platform_height``, which carries the rest.
2. A zigzag of low ridges (4x4 lumber: ``ridge_width`` x ``ridge_height``): one row per
   entry of ``ridge_x``, each a zigzag of ``zigzag_segments`` straight pieces across the whole
   width, between x and x + ``zigzag_depth``.
3. A field of cinder blocks from x = ``field_start``: ``columns`` cells across, one row of
   cells per entry of ``levels`` (each the number of block layers stacked in that row, 1-3).
   A cell is two blocks of ``block_size`` ([length across the course, width along it,
   height]; default 0.40 x 0.20 x 0.15 m, the classic 16 x 8 x 6 in block rounded) side by
   side, a 0.4 m square. The lower layers are flat; the top layer's two blocks are tilted
   together by ``tilt_deg`` about the cell's centre, towards +x, +y, -x, -y in turn (cell
   (i, j) along x and y: direction (i + 2 j) mod 4), so neighbours tilt in alternating
   directions, pitched or rolled, as in the DRC. The seed jitters each cell's tilt by up to
   ``tilt_jitter_deg``. A tilted-top block is a convex solid whose top is the tilted plane
   (the block with the wedge under it); its top is ``block_size[2]`` above its bottom at the
   cell's centre line.

The goal stands on the platform after the field. The floor, ramp and platform are one
terrain surface; blocks and ridges are convex obstacle meshes (``block_000`` ...,
``ridge_00`` ...). The field's vertical faces sit ``primitives.OFF_LATTICE`` off the cell
lattice; the ridges are kept off it like the blocks world's blocks.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh

from quadnav.errors import ConfigError
from quadnav.world.blocks import Block, off_lattice
from quadnav.world.generator import (
    TERRAIN_MARGIN,
    RegionWorldGenerator,
    finite_number,
    number_list,
)
from quadnav.world.primitives import OFF_LATTICE, height_field, prism
from quadnav.world.world import Region

DIRECTIONS = ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))  # tilt: +x, +y, -x, -y


class CinderBlocksWorld(RegionWorldGenerator):
    """Floor, ramp, zigzag ridges and a field of stacked, tilted cinder blocks."""

    def __init__(
        self,
        name: str,
        region: Sequence[float],
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        seed: int = 0,
        ramp_start: float = 2.4,
        ramp_slope_deg: float = 10.0,
        platform_height: float = 0.15,
        ridge_x: Sequence[float] = (3.75, 4.55),
        ridge_height: float = 0.10,
        ridge_width: float = 0.09,
        zigzag_depth: float = 0.4,
        zigzag_segments: int = 4,
        field_start: float = 5.5,
        levels: Sequence[int] = (1, 2, 3, 3, 2, 1),
        columns: int = 6,
        block_size: Sequence[float] = (0.40, 0.20, 0.15),
        tilt_deg: float = 15.0,
        tilt_jitter_deg: float = 2.0,
    ) -> None:
        super().__init__(name, region, start, goal, seed)
        num = finite_number
        self.ramp_start = num(ramp_start, "world.ramp_start")
        self.ramp_slope_deg = num(ramp_slope_deg, "world.ramp_slope_deg")
        if not 0 < self.ramp_slope_deg < 45:
            raise ConfigError(f"world.ramp_slope_deg={ramp_slope_deg}: must be in (0, 45) degrees")
        self.platform_height = num(platform_height, "world.platform_height")
        if self.platform_height <= 0:
            raise ConfigError(f"world.platform_height={platform_height}: must be > 0 (metres)")
        if isinstance(ridge_x, str | bytes) or not isinstance(ridge_x, Sequence):
            raise ConfigError(f"world.ridge_x={ridge_x!r}: must be a list of x (metres)")
        self.ridge_x = tuple(sorted(num(x, "world.ridge_x") for x in ridge_x))
        for key, value in (
            ("ridge_height", ridge_height),
            ("ridge_width", ridge_width),
            ("zigzag_depth", zigzag_depth),
        ):
            if not num(value, f"world.{key}") > 0:
                raise ConfigError(f"world.{key}={value}: must be > 0 (metres)")
        self.ridge_height, self.ridge_width = float(ridge_height), float(ridge_width)
        self.zigzag_depth = float(zigzag_depth)
        self.zigzag_segments = _positive_int(zigzag_segments, "world.zigzag_segments")
        self.field_start = num(field_start, "world.field_start")
        if isinstance(levels, str | bytes) or not isinstance(levels, Sequence) or not levels:
            raise ConfigError(f"world.levels={levels!r}: must be a list of layer counts (1-3)")
        if not all(isinstance(n, int) and not isinstance(n, bool) and 1 <= n <= 3 for n in levels):
            raise ConfigError(f"world.levels={list(levels)}: each must be 1, 2 or 3 layers")
        self.levels = tuple(levels)
        self.columns = _positive_int(columns, "world.columns")
        size = number_list(block_size, 3, "world.block_size", "[length, width, height]")
        if min(size) <= 0 or abs(size[0] - 2 * size[1]) > 1e-9:
            raise ConfigError(
                f"world.block_size={list(block_size)}: needs sides > 0 and a length twice the "
                "width (two blocks side by side make a square cell)"
            )
        self.block_size = size
        self.tilt_deg = num(tilt_deg, "world.tilt_deg")
        self.tilt_jitter_deg = num(tilt_jitter_deg, "world.tilt_jitter_deg")
        limit = np.degrees(np.arctan(size[2] / size[0]))  # the top may not reach the bottom
        if not 0 <= abs(self.tilt_deg) + abs(self.tilt_jitter_deg) < limit:
            raise ConfigError(
                f"world.tilt_deg={tilt_deg}, world.tilt_jitter_deg={tilt_jitter_deg}: "
                f"|tilt| + jitter must stay below {limit:.1f} degrees for this block_size"
            )
        if self.region is not None:
            self._check_layout(self.region)

    # ---- layout -----------------------------------------------------------------------------
    @property
    def ramp_end(self) -> float:
        return self.ramp_start + self.platform_height / np.tan(np.radians(self.ramp_slope_deg))

    @property
    def cell(self) -> float:
        """Side of a cell: a block's length (two blocks side by side)."""
        return self.block_size[0]

    def field_origin(self, region: Region) -> tuple[float, float]:
        """(x, y) of the field's first corner: centred across the region, off the lattice."""
        width = self.columns * self.cell
        y0 = (region[1] + region[3] - width) / 2
        return self.field_start + OFF_LATTICE, y0 + OFF_LATTICE

    @property
    def field_end(self) -> float:
        return self.field_start + OFF_LATTICE + len(self.levels) * self.cell

    def _check_layout(self, region: Region) -> None:
        xmin, ymin, xmax, ymax = region
        marks = [
            ("world.ramp_start", self.ramp_start),
            ("the ramp's top", self.ramp_end),
            *(("world.ridge_x", x) for x in self.ridge_x),
            *(("world.ridge_x + zigzag_depth", x + self.zigzag_depth) for x in self.ridge_x),
            ("world.field_start", self.field_start),
            ("the field's end", self.field_end),
        ]
        order = (
            [m[1] for m in marks[:2]]
            + sorted(m[1] for m in marks[2:-2])
            + [m[1] for m in marks[-2:]]
        )
        if not (xmin < order[0] and order == sorted(order) and order[-1] < xmax):
            raise ConfigError(
                f"world.ramp_start={self.ramp_start}, world.ridge_x={list(self.ridge_x)}, "
                f"world.field_start={self.field_start}: the ramp ({self.ramp_start:.2f}-"
                f"{self.ramp_end:.2f}), ridges and field ({self.field_start:.2f}-"
                f"{self.field_end:.2f}) must follow each other inside world.region's x range "
                f"({xmin:g}, {xmax:g})"
            )
        if self.columns * self.cell > ymax - ymin + 1e-9:
            raise ConfigError(
                f"world.columns={self.columns}: {self.columns * self.cell:.2f} m of field is "
                f"wider than world.region ({ymax - ymin:g} m)"
            )

    def tilts(self) -> np.ndarray:
        """Tilt of each cell's top (degrees, (rows, columns)): tilt_deg plus the seed's jitter."""
        rng = np.random.default_rng([self.seed, 3301])
        jitter = rng.uniform(-1.0, 1.0, size=(len(self.levels), self.columns))
        return self.tilt_deg + self.tilt_jitter_deg * jitter

    def top_plane(self, i: int, j: int, region: Region) -> tuple[float, float, float]:
        """Cell (i, j)'s top as z = c0 + cx * x + cy * y."""
        fx, fy = self.field_origin(region)
        cx, cy = fx + (i + 0.5) * self.cell, fy + (j + 0.5) * self.cell
        dx, dy = DIRECTIONS[(i + 2 * j) % 4]
        t = np.tan(np.radians(self.tilts()[i, j]))
        zc = self.platform_height + self.levels[i] * self.block_size[2]
        return zc - t * (dx * cx + dy * cy), t * dx, t * dy

    def cinder_blocks(self, region: Region) -> list[tuple[np.ndarray, float, np.ndarray]]:
        """Every block as (footprint corners (4, 2), bottom z, top z at each corner)."""
        fx, fy = self.field_origin(region)
        length, width, h = self.block_size
        out = []
        for i, n in enumerate(self.levels):
            for j in range(self.columns):
                c0, cx, cy = self.top_plane(i, j, region)
                for half in range(2):  # two blocks side by side along x
                    x0, y0 = fx + i * length + half * width, fy + j * length
                    corners = np.array(
                        [[x0, y0], [x0 + width, y0], [x0 + width, y0 + length], [x0, y0 + length]]
                    )
                    for layer in range(n):
                        bottom = self.platform_height + layer * h
                        if layer < n - 1:
                            top = np.full(4, bottom + h)
                        else:
                            top = c0 + cx * corners[:, 0] + cy * corners[:, 1]
                        out.append((corners, bottom, top))
        return out

    def ridges(self, region: Region) -> list[Block]:
        """The zigzag pieces, each a box on the platform running across the course."""
        _, ymin, _, ymax = region
        k = self.zigzag_segments
        out = []
        for x in self.ridge_x:
            xs = [x + self.zigzag_depth * (s % 2) for s in range(k + 1)]
            ys = np.linspace(ymin, ymax, k + 1)
            for s in range(k):
                dx, dy = xs[s + 1] - xs[s], ys[s + 1] - ys[s]
                out.append(
                    Block(
                        (xs[s] + xs[s + 1]) / 2,
                        (ys[s] + ys[s + 1]) / 2,
                        float(np.arctan2(dy, dx)),
                        float(np.hypot(dx, dy)) + self.ridge_width,  # overlapping at the joints
                        self.ridge_width,
                        self.ridge_height,
                        self.platform_height,
                    )
                )
        return off_lattice(out, np.random.default_rng([self.seed, 3302]), region[:2])

    # ---- meshes ---------------------------------------------------------------------------
    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        """Floor, ramp and platform: one surface, piecewise linear along x."""
        xmin, ymin, xmax, ymax = region
        m = TERRAIN_MARGIN
        xs = np.array([xmin - m, self.ramp_start, self.ramp_end, xmax + m])
        ys = np.array([ymin - m, ymax + m])
        z = np.array([0.0, 0.0, self.platform_height, self.platform_height])
        return [height_field(xs, ys, np.tile(z, (2, 1)))]

    def obstacles(self, region: Region) -> dict[str, trimesh.Trimesh]:
        self._check_layout(region)
        out = {
            f"block_{i:03d}": prism(corners, bottom, top)
            for i, (corners, bottom, top) in enumerate(self.cinder_blocks(region))
        }
        out.update({f"ridge_{i:02d}": b.mesh() for i, b in enumerate(self.ridges(region))})
        return out


def _positive_int(value, key: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ConfigError(f"{key}={value!r}: must be an integer >= 1")
    return value
