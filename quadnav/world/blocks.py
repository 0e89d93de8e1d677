"""The blocks world (``world=blocks``): a floor strewn with low blocks to step over and onto.

Like the report's obstacle worlds: boxes 0.10-0.25 m high, 0.1-0.9 m long, 0.1-0.35 m wide
(``height``, ``length``, ``width``: [min, max] ranges, drawn uniformly), at any yaw, with
centres uniform over the region. There are ``round(density * area)`` of them (``density``
in blocks per square metre of the region); they may overlap, as strewn blocks do. None comes
within ``pose_clearance`` of the start or goal position (robosimian's feet lie 0.91 m from
its centre, plus the 0.05 m foot and the cost map's 0.1 m smoothing), so the robot stands on
a clear, flat floor there. The default density is high enough that the free floor does not
connect start and goal, even for a foot-sized disc: every route steps over or onto blocks
(tests/world/test_blocks.py checks this by a flood fill for several seeds).

Each block is its own convex obstacle mesh (``block_000``, ...): the height map sees its top
and the collision backends treat it as a solid. Its sides are kept off the usual cell
lattices (``primitives.edges_off_lattice``: the centre moved by a few millimetres until no
side passes within 0.1 mm of a cell centre of 1 or 2.5 cm maps), so the two ray casters
agree on every cell. The same seed, region, start and goal always give the same blocks.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import trimesh

from quadnav.errors import ConfigError
from quadnav.world.generator import (
    TERRAIN_MARGIN,
    RegionWorldGenerator,
    finite_number,
    number_list,
)
from quadnav.world.primitives import (
    LATTICE_CLEARANCE,
    ground_quad,
    lattice_clearance,
    polygon_distance,
    prism,
    rectangle_corners,
)
from quadnav.world.world import Pose2, Region

_TRIES = 200  # centres drawn per block before giving up
# centres are drawn this far beyond the region's sides too, so the blocks cover its borders
# as densely as its middle (metres; the floor reaches TERRAIN_MARGIN = 0.5 m beyond)
_SPILL = 0.2
# off_lattice: a block moves up to 5 mm and turns up to 2 degrees (in up to 2000 tries) to
# keep its sides off the cell lattices
_NUDGE = np.array([0.005, 0.005, np.radians(2.0)])
_NUDGE_ROUNDS = 2000


@dataclass(frozen=True)
class Block:
    """A box standing on ``z0``: centre (x, y), ``yaw`` of its length (radians), sizes (m)."""

    x: float
    y: float
    yaw: float
    length: float
    width: float
    height: float
    z0: float = 0.0

    def corners(self) -> np.ndarray:
        """The footprint's four corners (x, y), counter-clockwise."""
        return rectangle_corners((self.x, self.y), self.length, self.width, self.yaw)

    def mesh(self) -> trimesh.Trimesh:
        return prism(self.corners(), self.z0, self.z0 + self.height)


def _corners(x, y, yaw, length, width) -> np.ndarray:
    """``rectangle_corners`` of many rectangles at once: (m, 4, 2)."""
    u = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], float) / 2
    ul = u[None, :, 0] * np.asarray(length)[:, None]
    uw = u[None, :, 1] * np.asarray(width)[:, None]
    c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
    return np.stack([ul * c - uw * s + x[:, None], ul * s + uw * c + y[:, None]], axis=-1)


def size_range(value, key: str, lo: float, hi: float) -> tuple[float, float]:
    """A [min, max] range of sizes inside [lo, hi] metres, or ConfigError naming ``key``."""
    a, b = number_list(value, 2, key, "[min, max] (metres)")
    if not lo <= a <= b <= hi:
        raise ConfigError(f"{key}={list(value)}: needs {lo:g} <= min <= max <= {hi:g} (metres)")
    return a, b


def draw_block(rng: np.random.Generator, x: float, y: float, sizes, z0: float = 0.0) -> Block:
    """A block at (x, y) with a uniform random yaw and sizes from ``sizes`` ((lo, hi) of
    length, width and height)."""
    (l0, l1), (w0, w1), (h0, h1) = sizes
    length, width, height = (float(v) for v in rng.uniform([l0, w0, h0], [l1, w1, h1]))
    return Block(x, y, float(rng.uniform(-np.pi, np.pi)), length, width, height, z0)


def off_lattice(
    blocks: list[Block], rng: np.random.Generator, origin: tuple[float, float]
) -> list[Block]:
    """The blocks moved by up to 5 mm and turned by up to 2 degrees, each until no side
    passes within ``primitives.LATTICE_CLEARANCE`` of a cell centre of the usual map
    resolutions from ``origin`` (``primitives.lattice_clearance``), so that no ray of the
    height map grazes a side and the two ray casters agree. (A shift alone moves the
    lattice points' offsets from a side together, so it may find no gap; a turn does.)"""
    if not blocks:
        return []
    x, y, yaw = (np.array([getattr(b, k) for b in blocks]) for k in ("x", "y", "yaw"))
    length, width = np.array([b.length for b in blocks]), np.array([b.width for b in blocks])
    best = np.zeros((len(blocks), 3))
    gap = lattice_clearance(_corners(x, y, yaw, length, width), origin)
    for _ in range(_NUDGE_ROUNDS):
        todo = np.flatnonzero(gap < LATTICE_CLEARANCE)
        if not len(todo):
            break
        move = rng.uniform(-1, 1, size=(len(todo), 3)) * _NUDGE
        trial = lattice_clearance(
            _corners(
                x[todo] + move[:, 0],
                y[todo] + move[:, 1],
                yaw[todo] + move[:, 2],
                length[todo],
                width[todo],
            ),
            origin,
        )
        better = trial > gap[todo]
        gap[todo[better]], best[todo[better]] = trial[better], move[better]
    return [
        Block(b.x + dx, b.y + dy, b.yaw + dyaw, b.length, b.width, b.height, b.z0)
        for b, (dx, dy, dyaw) in zip(blocks, best.tolist(), strict=True)
    ]


def clear_of(block: Block, poses: Sequence[Pose2], clearance: float) -> bool:
    """Whether the block's footprint stays ``clearance`` from every pose's (x, y)."""
    corners = block.corners()
    return all(polygon_distance(p, corners) >= clearance for p in poses)


class BlocksWorld(RegionWorldGenerator):
    """A floor at z = 0 and ``round(density * area)`` low blocks standing on it."""

    def __init__(
        self,
        name: str,
        region: Sequence[float],
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        seed: int = 0,
        density: float = 6.0,
        height: Sequence[float] = (0.10, 0.25),
        length: Sequence[float] = (0.1, 0.9),
        width: Sequence[float] = (0.1, 0.35),
        pose_clearance: float = 1.2,
    ) -> None:
        super().__init__(name, region, start, goal, seed)
        self.density = finite_number(density, "world.density")
        # (a small robot's course, scaled down, is dense: robosimian's 6 per m^2 at go1's
        # scale, 0.44, is 31 per m^2)
        if not 0 <= self.density <= 200:
            raise ConfigError(f"world.density={density}: must be in [0, 200] blocks per m^2")
        self.sizes = (
            size_range(length, "world.length", 0.01, 5.0),
            size_range(width, "world.width", 0.01, 5.0),
            size_range(height, "world.height", 0.01, 2.0),
        )
        self.pose_clearance = finite_number(pose_clearance, "world.pose_clearance")
        if self.pose_clearance < 0:
            raise ConfigError(f"world.pose_clearance={pose_clearance}: must be >= 0 (metres)")
        self._blocks: dict[tuple, list[Block]] = {}

    @property
    def count(self) -> int:
        """How many blocks the region gets."""
        xmin, ymin, xmax, ymax = self._region()
        return int(round(self.density * (xmax - xmin + 2 * _SPILL) * (ymax - ymin + 2 * _SPILL)))

    def blocks(self) -> list[Block]:
        """The blocks, drawn from ``seed``: centres uniform over the region, none within
        ``pose_clearance`` of the start or goal (ConfigError if they leave no room)."""
        region = self._region()
        poses = self._poses(region)
        key = (region, *poses)
        if key not in self._blocks:
            rng = np.random.default_rng([self.seed, 5113])
            xmin, ymin, xmax, ymax = region
            out: list[Block] = []
            for _ in range(self.count):
                for _ in range(_TRIES):
                    x, y = rng.uniform(
                        [xmin - _SPILL, ymin - _SPILL], [xmax + _SPILL, ymax + _SPILL]
                    )
                    block = draw_block(rng, x, y, self.sizes)
                    # 1 cm to spare for off_lattice's nudge
                    if clear_of(block, poses, self.pose_clearance + 0.01):
                        out.append(block)
                        break
                else:
                    raise ConfigError(
                        f"world.pose_clearance={self.pose_clearance}: leaves no room for the "
                        f"blocks in world.region={list(region)}"
                    )
            self._blocks[key] = off_lattice(out, rng, (xmin, ymin))
        return self._blocks[key]

    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        return [ground_quad(region, TERRAIN_MARGIN)]

    def obstacles(self, region: Region) -> dict[str, trimesh.Trimesh]:
        return {f"block_{i:03d}": b.mesh() for i, b in enumerate(self.blocks())}
