"""Limb clearance: a foothold is kept only when the terrain around it stays below the limb
that will stand on it.

The limb's shape in stance is ``robot.limb_underside.LimbUnderside``: heights of its lowest
link surfaces over offsets from the foot, in the heading frame, at the level nearest the
foot's height above the plane of the feet (how high the torso stands over it) and the pitch
nearest the torso's (the plane of the feet's slope along the heading, clipped to the tilt
the gait allows). For a foothold at ground point ``p`` and heading ``yaw``, every point
``(u, h)`` must clear the terrain at ``p + R(yaw) u`` by ``margin``:
``terrain < p_z + h - margin``. The terrain is read from the height map max-filtered over
one cell each way, so a point between cell centres cannot slip past a face.

Most footholds are nowhere near a face: the terrain around them rises less than the
underside above it. A few lookups in precomputed "rise" maps (the highest terrain within a
ring's radius, less the cell's own height, against the lowest underside point in that
ring) pass those, and only the rest are checked point by point.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import maximum_filter, minimum_filter

from quadnav.maps.grid_map import GridMap
from quadnav.robot.limb_underside import LimbUnderside

RINGS = (0.15, 0.3, 0.5, 0.75, 1.0)  # the prefilter's rings, fractions of the underside's reach


class LimbClearance:
    """Built once per plan from the height map; ``ok`` answers for a batch of footholds."""

    def __init__(self, height: GridMap, underside: LimbUnderside, margin: float) -> None:
        h = np.asarray(height.data, dtype=np.float64)
        h = np.where(np.isfinite(h), h, -np.inf)  # unknown terrain: nothing to hit there
        self.origin = np.asarray(height.origin, dtype=np.float64)
        self.res = float(height.resolution)
        self.top = maximum_filter(h, size=3, mode="nearest")
        self.under = underside
        self.margin = float(margin)
        # rings about the foot: within each, the terrain's rise over the foot (a square
        # max filter of the ring's outer radius, so conservative) against the lowest
        # underside point in that ring. Passing every ring passes the foothold without the
        # point-by-point check; one ring over the whole reach let almost nothing pass on a
        # 15-degree hill (0.09 m of rise 0.35 m out, under a shin 0.1 m up at the foot)
        reach = max(
            (
                float(np.abs(u).max())
                for per_limb in underside.xy
                for per_level in per_limb
                for u in per_level
                if len(u)
            ),
            default=0.0,
        )
        self.rings = np.array(RINGS) * reach * np.sqrt(2.0)  # the square's corners too
        # the foot's height is read between cell centres (bilinear): the lowest of the cells
        # round it bounds it from below, and a point of the ring reads `top` a cell and a
        # half beyond its own distance: both margins taken, the pass is never looser than
        # the check
        low = minimum_filter(np.where(np.isfinite(h), h, np.inf), size=3, mode="nearest")
        self._low, self._h = low, h
        self._rises: list[np.ndarray] | None = None
        # passed[limb, level, pitch]: the cells where a foot of that limb at that level and
        # pitch passes every ring (one lookup per foothold in the search's inner loop), each
        # field built the first time a foothold asks for it (a plan on level ground asks for
        # a few of the 4 x levels x pitches; building them all took 40-60 ms per plan)
        shape = (4, len(underside.levels), len(underside.pitches))
        self.passed = np.ones((*shape, *h.shape), dtype=bool)
        self._built = np.zeros(shape, dtype=bool)
        self.default_level = int(underside.level_of(np.zeros(1))[0])
        self.default_pitch = int(underside.pitch_of(np.zeros(1))[0])

    def _build(self, li: int, lv: int, pi: int) -> None:
        """Fill ``passed[li, lv, pi]``."""
        if self._rises is None:
            self._rises = []
            for radius in self.rings:
                k = int(np.ceil(radius / self.res)) + 2
                with np.errstate(invalid="ignore"):  # -inf - -inf where the map is unknown
                    rise = maximum_filter(self._h, size=2 * k + 1, mode="nearest") - self._low
                self._rises.append(np.where(np.isfinite(rise), rise, np.inf))
        inner = np.concatenate([[0.0], self.rings[:-1]])
        xy, z = self.under.xy[li][lv][pi], self.under.z[li][lv][pi]
        d = np.hypot(xy[:, 0], xy[:, 1]) if len(z) else np.zeros(0)
        for a, b, rise in zip(inner, self.rings, self._rises, strict=True):
            ring = (d > a) & (d <= b)
            if ring.any():
                self.passed[li, lv, pi] &= rise < float(z[ring].min()) - self.margin
        self._built[li, lv, pi] = True

    def _cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # GridMap.world_to_cell's rounding, but clipped where it raises: a limb near the
        # map's edge reaches past it, and reads the edge's terrain there
        ny, nx = self.top.shape
        ix = np.rint((xy[..., 0] - self.origin[0]) / self.res).astype(np.int64)
        iy = np.rint((xy[..., 1] - self.origin[1]) / self.res).astype(np.int64)
        return np.clip(iy, 0, ny - 1), np.clip(ix, 0, nx - 1)

    def ok(
        self,
        limb_index: int | np.ndarray,
        feet: np.ndarray,
        yaw: np.ndarray,
        offset: np.ndarray | None = None,
        pitch: np.ndarray | None = None,
    ) -> np.ndarray:
        """``(n,)`` True where limb ``limb_index`` (0..3, or one per foot ``(n,)``) standing
        on ground points ``feet (n, 3)`` at headings ``yaw (n,)`` clears the terrain;
        ``offset (n,)``: each foot's height above the plane of the feet (m; None: 0, on the
        plane); ``pitch (n,)``: the torso's pitch along the heading (rad, + nose up; None:
        level)."""
        feet = np.asarray(feet, dtype=np.float64)
        n = len(feet)
        limbs = np.broadcast_to(np.asarray(limb_index, dtype=np.int64), (n,))
        levels = (
            self.under.level_of(offset) if offset is not None else np.full(n, self.default_level)
        )
        pitches = (
            self.under.pitch_of(pitch) if pitch is not None else np.full(n, self.default_pitch)
        )
        new = ~self._built[limbs, levels, pitches]
        if new.any():
            fields = zip(
                limbs[new].tolist(), levels[new].tolist(), pitches[new].tolist(), strict=True
            )
            for field in set(fields):
                self._build(*field)
        iy, ix = self._cells(feet[:, :2])
        out = self.passed[limbs, levels, pitches, iy, ix]
        if out.all():
            return out
        yaw = np.broadcast_to(np.asarray(yaw, dtype=np.float64), (n,))
        # the rest point by point, one (limb, level, pitch) underside at a time
        todo = ~out
        fields = zip(
            limbs[todo].tolist(), levels[todo].tolist(), pitches[todo].tolist(), strict=True
        )
        for limb, level, pi in set(fields):
            near = todo & (limbs == limb) & (levels == level) & (pitches == pi)
            if len(self.under.z[limb][level][pi]) == 0:
                out[near] = True
                continue
            xy, z = self.under.world_points(limb, level, pi, feet[near], yaw[near])
            py, px = self._cells(xy)
            out[near] = np.all(self.top[py, px] < z - self.margin, axis=1)
        return out
