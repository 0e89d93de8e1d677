"""Sample a GridMap on shifted copies of a regular x-y lattice with strided views.

A body planner asks for the map under each foot of every lattice state. For one yaw and one
foot the feet sit on the lattice shifted by a fixed offset; when the lattice's steps are
whole numbers of map cells (0.1 m on a 0.02 m map: 5 cells), the shifted lattice has the
same fractional cell position everywhere, so a bilinear lookup is four strided views of the
map and two scalar weights, and a nearest-cell lookup is one view. No index arrays, no
gathers: the whole foot-cost grid of the body planner's lattice (16 yaws, 4 feet, both maps)
in half the time of indexing each point.

The values equal ``GridMap.value_at`` (bilinear, clipped at the border, NaN outside the
half-cell margin) and nearest-cell lookups to rounding: the map is padded with copies of its
edge cells, which makes the clipped border lookups of ``value_at`` come out of the same
arithmetic (except where the cell next to an edge is NaN: ``_fix_clipped``), and points
outside the margin are masked per row and column.
"""

from __future__ import annotations

import math

import numpy as np

from quadnav.maps.grid_map import GridMap


def cell_step(axis: np.ndarray, resolution: float) -> int | None:
    """The step of a regular ``axis`` in whole map cells, or None when it is not one."""
    axis = np.asarray(axis, dtype=np.float64)
    if len(axis) < 2:
        return 1
    d = np.diff(axis)
    m = float(d.mean()) / resolution
    if round(m) < 1 or abs(m - round(m)) > 1e-6 or np.ptp(d) > 1e-9 * resolution:
        return None
    return int(round(m))


class LatticeSampler:
    """One map sampled on the lattice ``xs`` x ``ys`` shifted by offsets up to ``reach``.

    ``xs`` and ``ys`` must be regular with steps of whole cells (``fits``); ``reach`` (m)
    bounds the offsets' absolute x and y, so the padded map covers every lookup.
    """

    def __init__(self, grid: GridMap, xs: np.ndarray, ys: np.ndarray, reach: float) -> None:
        self.grid = grid
        self.xs, self.ys = np.asarray(xs, np.float64), np.asarray(ys, np.float64)
        res = grid.resolution
        self.mx, self.my = cell_step(self.xs, res), cell_step(self.ys, res)
        if self.mx is None or self.my is None:
            raise ValueError("LatticeSampler needs lattice steps of whole map cells")
        ny, nx = grid.shape
        ox, oy = grid.origin
        # cells needed beyond each edge: the extreme lookups and their +1 neighbours
        lo_x = math.floor((self.xs[0] - reach - ox) / res) - 1
        hi_x = math.floor((self.xs[-1] + reach - ox) / res) + 2
        lo_y = math.floor((self.ys[0] - reach - oy) / res) - 1
        hi_y = math.floor((self.ys[-1] + reach - oy) / res) + 2
        self.pad_x, self.pad_y = max(0, -lo_x), max(0, -lo_y)
        pad = ((self.pad_y, max(0, hi_y - (ny - 1))), (self.pad_x, max(0, hi_x - (nx - 1))))
        self.data = np.pad(np.asarray(grid.data, dtype=np.float64), pad, mode="edge")
        xmin, ymin, xmax, ymax = grid.bounds
        h = 0.5 * res
        self._x_in, self._y_in = (xmin - h, xmax + h), (ymin - h, ymax + h)
        # the only lookups the padding gets wrong: value_at's NaN from the cell next to an
        # edge, read with weight 0 in the half-cell margin (see _fix_clipped)
        d = np.asarray(grid.data)
        self._edge_nan = bool(np.isnan(d[:, [1, -2]]).any() or np.isnan(d[[1, -2], :]).any())
        self._phases: dict[tuple[int, int], np.ndarray] = {}

    @classmethod
    def fits(cls, grid: GridMap, xs: np.ndarray, ys: np.ndarray) -> bool:
        res = grid.resolution
        return cell_step(xs, res) is not None and cell_step(ys, res) is not None

    def _view(self, iy: int, ix: int) -> np.ndarray:
        """The padded map's cells ``[iy + my * j, ix + mx * i]`` for the whole lattice: a
        slice of the (cached, contiguous) sub-grid of cells with the same phase."""
        key = (iy % self.my, ix % self.mx)
        sub = self._phases.get(key)
        if sub is None:
            sub = self._phases[key] = np.ascontiguousarray(
                self.data[key[0] :: self.my, key[1] :: self.mx]
            )
            sub.flags.writeable = False  # views of it go out to callers
        r, c = iy // self.my, ix // self.mx
        return sub[r : r + len(self.ys), c : c + len(self.xs)]

    def inside(self, ox, oy) -> np.ndarray:
        """``(..., 4)`` int array ``(j0, j1, i0, i1)`` per offset: the lattice shifted by
        (ox, oy) lies within the map's half-cell margin exactly on rows ``j0:j1`` and
        columns ``i0:i1`` (a sorted axis is inside on one run). One numpy call for any
        number of offsets."""
        ox, oy = np.asarray(ox, np.float64), np.asarray(oy, np.float64)
        px, py = self.xs + ox[..., None], self.ys + oy[..., None]
        return np.stack(
            [
                (py < self._y_in[0]).sum(axis=-1),
                (py <= self._y_in[1]).sum(axis=-1),
                (px < self._x_in[0]).sum(axis=-1),
                (px <= self._x_in[1]).sum(axis=-1),
            ],
            axis=-1,
        )

    def _mask(self, v: np.ndarray, ox: float, oy: float) -> np.ndarray:
        """``v`` with NaN where the shifted point is outside the map."""
        j0, j1, i0, i1 = self.inside(ox, oy).tolist()
        return nan_outside(v, (j0, max(j0, j1), i0, max(i0, i1)))

    def _frac(self, ox: float, oy: float) -> tuple[float, float]:
        """Fractional cell index of the first lattice point shifted by (ox, oy)."""
        gx, gy = self.grid.origin
        res = self.grid.resolution
        return (self.xs[0] + ox - gx) / res, (self.ys[0] + oy - gy) / res

    def bilinear(self, ox: float, oy: float, masked: bool = True) -> np.ndarray:
        """``value_at`` of the lattice shifted by (ox, oy): ``(ny, nx)``. With
        ``masked=False`` the points outside the map are not set to NaN (they hold edge values
        or NaN), for callers that mask many lookups at once with ``inside``."""
        fx, fy = self._frac(ox, oy)
        ix, iy = math.floor(fx), math.floor(fy)
        tx, ty = fx - ix, fy - iy
        ix, iy = ix + self.pad_x, iy + self.pad_y
        v = self._view(iy, ix) * ((1 - tx) * (1 - ty))
        v += self._view(iy, ix + 1) * (tx * (1 - ty))
        v += self._view(iy + 1, ix) * ((1 - tx) * ty)
        v += self._view(iy + 1, ix + 1) * (tx * ty)
        if self._edge_nan:
            self._fix_clipped(v, ox, oy)
        return self._mask(v, ox, oy) if masked else v

    def _fix_clipped(self, v: np.ndarray, ox: float, oy: float) -> None:
        """Redo, with ``value_at`` itself, the rows and columns that lie in the half-cell
        margin past the map's edge cells: ``value_at`` clips them onto the edge but still
        reads the next cell in (with weight 0, which matters when it is NaN), which edge
        padding cannot mimic. At most the first and last row and column of the lattice."""
        ny, nx = self.grid.shape
        fx, fy = self._frac(ox, oy)
        cx = fx + self.mx * np.arange(len(self.xs))
        cy = fy + self.my * np.arange(len(self.ys))
        # only the margin: further out is masked, further in reads the same cells
        cols = np.flatnonzero(((cx < 0) & (cx >= -0.5)) | ((cx >= nx - 1) & (cx <= nx - 0.5)))
        rows = np.flatnonzero(((cy < 0) & (cy >= -0.5)) | ((cy >= ny - 1) & (cy <= ny - 0.5)))
        px, py = self.xs + ox, self.ys + oy
        if len(cols):
            gx, gy = np.meshgrid(px[cols], py)
            v[:, cols] = self.grid.value_at(gx, gy, outside=np.nan)
        if len(rows):
            gx, gy = np.meshgrid(px, py[rows])
            v[rows, :] = self.grid.value_at(gx, gy, outside=np.nan)

    def nearest(self, ox: float, oy: float, masked: bool = True) -> np.ndarray:
        """The nearest cell's value at the lattice shifted by (ox, oy): ``(ny, nx)``, a
        read-only view when ``masked=False`` (see ``bilinear``)."""
        fx, fy = self._frac(ox, oy)
        v = self._view(round(fy) + self.pad_y, round(fx) + self.pad_x)
        return self._mask(v, ox, oy) if masked else v


def nan_outside(v: np.ndarray, run: tuple[int, int, int, int], fill: float = np.nan) -> np.ndarray:
    """``v`` (a copy when it is a view) set to ``fill`` outside rows ``j0:j1`` and columns
    ``i0:i1``; ``v`` itself when the run covers it."""
    j0, j1, i0, i1 = run
    ny, nx = v.shape[-2:]
    if j0 == 0 and i0 == 0 and j1 == ny and i1 == nx:
        return v
    if not v.flags.owndata:
        v = v.copy()
    v[..., :j0, :], v[..., j1:, :], v[..., :, :i0], v[..., :, i1:] = fill, fill, fill, fill
    return v
