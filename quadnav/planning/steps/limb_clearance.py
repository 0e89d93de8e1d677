"""Limb clearance: a foothold is kept only when the terrain around it stays below the limb
that will stand on it.

The limb's shape in stance is ``robot.limb_underside.LimbUnderside``: heights of its lowest
link surfaces over offsets from the foot, in the heading frame, at the level nearest the
foot's height above the plane of the feet (how high the torso stands over it). For a
foothold at ground point ``p`` and heading ``yaw``, every point ``(u, h)`` must clear the terrain at
``p + R(yaw) u`` by ``margin``: ``terrain < p_z + h - margin``. The terrain is read from the
height map max-filtered over one cell each way, so a point between cell centres cannot slip
past a face.

Most footholds are nowhere near a face: the terrain within the underside's reach of them
rises less than its lowest point. One lookup in a precomputed "rise" map (the highest
terrain within that reach, less the cell's own height) passes those, and only the rest are
checked point by point.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import maximum_filter

from quadnav.maps.grid_map import GridMap
from quadnav.robot.limb_underside import LimbUnderside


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
        reach = max(
            (float(np.abs(u).max()) for per_level in underside.xy for u in per_level if len(u)),
            default=0.0,
        )
        k = int(np.ceil(reach / self.res)) + 1
        with np.errstate(invalid="ignore"):  # -inf - -inf where the map is unknown
            rise = maximum_filter(h, size=2 * k + 1, mode="nearest") - h
        self.rise = np.where(np.isfinite(rise), rise, np.inf)
        # a foothold whose surroundings rise less than this needs no point-by-point check
        self.floor = [
            [float(z.min()) - self.margin if len(z) else np.inf for z in per_level]
            for per_level in underside.z
        ]

    def _cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        ny, nx = self.top.shape
        ix = np.rint((xy[..., 0] - self.origin[0]) / self.res).astype(np.int64)
        iy = np.rint((xy[..., 1] - self.origin[1]) / self.res).astype(np.int64)
        return np.clip(iy, 0, ny - 1), np.clip(ix, 0, nx - 1)

    def ok(
        self, limb_index: int, feet: np.ndarray, yaw: np.ndarray, offset: np.ndarray | None = None
    ) -> np.ndarray:
        """``(n,)`` True where limb ``limb_index`` (0..3) standing on ground points
        ``feet (n, 3)`` at headings ``yaw (n,)`` clears the terrain; ``offset (n,)``: each
        foot's height above the plane of the feet (m; None: 0, on the plane)."""
        feet = np.asarray(feet, dtype=np.float64)
        n = len(feet)
        out = np.ones(n, dtype=bool)
        levels = (
            self.under.level_of(offset)
            if offset is not None
            else np.full(n, self.under.level_of(np.zeros(1))[0])
        )
        iy, ix = self._cells(feet[:, :2])
        rise = self.rise[iy, ix]
        yaw = np.broadcast_to(np.asarray(yaw, dtype=np.float64), (n,))
        for level in np.unique(levels):
            near = (levels == level) & (rise >= self.floor[limb_index][level])
            if not near.any() or len(self.under.z[limb_index][level]) == 0:
                continue
            xy, z = self.under.world_points(limb_index, int(level), feet[near], yaw[near])
            py, px = self._cells(xy)
            out[near] = np.all(self.top[py, px] < z - self.margin, axis=1)
        return out
