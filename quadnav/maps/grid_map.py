"""GridMap: the one value object for every map (height, gradient, cost).

A GridMap is a regular grid of cell *centres*: cell ``[iy, ix]`` sits at world
``(origin[0] + ix * resolution, origin[1] + iy * resolution)``. ``data`` is ``(ny, nx)``
for a single layer or ``(ny, nx, k)`` for named layers (the gradient map's ``x`` and
``y``). Rows are y, columns are x, so ``data[iy, ix]`` reads like an image of the region
seen from above with y pointing down the rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from quadnav.errors import InputError


class OutOfBounds(InputError):
    """A query point lies outside the map."""


@dataclass(frozen=True, eq=False)
class GridMap:
    data: np.ndarray
    origin: tuple[float, float]
    resolution: float
    layers: tuple[str, ...] = ()
    name: str = ""

    def __post_init__(self) -> None:
        if not (np.isfinite(self.resolution) and self.resolution > 0):
            raise ValueError(f"GridMap resolution must be > 0, got {self.resolution}")
        data = np.asarray(self.data)
        if data.ndim not in (2, 3) or min(data.shape[:2]) < 2:
            raise ValueError(f"GridMap data must be (ny>=2, nx>=2[, k]), got shape {data.shape}")
        if data.ndim == 3 and len(self.layers) != data.shape[2]:
            raise ValueError(f"GridMap has {data.shape[2]} layers but names {self.layers}")
        object.__setattr__(self, "origin", (float(self.origin[0]), float(self.origin[1])))
        object.__setattr__(self, "resolution", float(self.resolution))
        object.__setattr__(self, "layers", tuple(self.layers))

    # ---- construction -------------------------------------------------------------------
    @classmethod
    def from_region(
        cls,
        region: tuple[float, float, float, float],
        resolution: float,
        fill: float = np.nan,
        layers: tuple[str, ...] = (),
        name: str = "",
        dtype: type = np.float64,
    ) -> GridMap:
        """An empty map whose cell centres span ``region`` (xmin, ymin, xmax, ymax)."""
        if not (np.isfinite(resolution) and resolution > 0):
            raise ValueError(f"resolution must be > 0, got {resolution}")
        xmin, ymin, xmax, ymax = region
        nx = int(np.floor((xmax - xmin) / resolution + 1e-9)) + 1
        ny = int(np.floor((ymax - ymin) / resolution + 1e-9)) + 1
        shape = (ny, nx, len(layers)) if layers else (ny, nx)
        return cls(np.full(shape, fill, dtype=dtype), (xmin, ymin), resolution, layers, name)

    def with_data(
        self, data: np.ndarray, name: str | None = None, layers: tuple[str, ...] | None = None
    ) -> GridMap:
        """A map on the same grid with other values."""
        return GridMap(
            data,
            self.origin,
            self.resolution,
            self.layers if layers is None else layers,
            self.name if name is None else name,
        )

    # ---- geometry -------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int]:
        return self.data.shape[0], self.data.shape[1]

    @property
    def xs(self) -> np.ndarray:
        return self.origin[0] + self.resolution * np.arange(self.shape[1])

    @property
    def ys(self) -> np.ndarray:
        return self.origin[1] + self.resolution * np.arange(self.shape[0])

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of the cell centres."""
        ny, nx = self.shape
        x0, y0 = self.origin
        return x0, y0, x0 + (nx - 1) * self.resolution, y0 + (ny - 1) * self.resolution

    def mesh_xy(self) -> tuple[np.ndarray, np.ndarray]:
        """World x and y of every cell centre, each ``(ny, nx)``."""
        return np.meshgrid(self.xs, self.ys)

    def contains(self, x: np.ndarray | float, y: np.ndarray | float) -> np.ndarray:
        """True where (x, y) lies within the map (half a cell of slack at the border)."""
        xmin, ymin, xmax, ymax = self.bounds
        h = 0.5 * self.resolution
        x, y = np.asarray(x), np.asarray(y)
        return (x >= xmin - h) & (x <= xmax + h) & (y >= ymin - h) & (y <= ymax + h)

    def world_to_cell(
        self, x: np.ndarray | float, y: np.ndarray | float
    ) -> tuple[np.ndarray, np.ndarray]:
        """Indices (ix, iy) of the cell nearest to (x, y); raises OutOfBounds outside."""
        self._check_inside(x, y)
        ix = np.rint((np.asarray(x) - self.origin[0]) / self.resolution).astype(np.int64)
        iy = np.rint((np.asarray(y) - self.origin[1]) / self.resolution).astype(np.int64)
        ny, nx = self.shape
        return np.clip(ix, 0, nx - 1), np.clip(iy, 0, ny - 1)

    def cell_to_world(
        self, ix: np.ndarray | int, iy: np.ndarray | int
    ) -> tuple[np.ndarray, np.ndarray]:
        return (
            self.origin[0] + np.asarray(ix) * self.resolution,
            self.origin[1] + np.asarray(iy) * self.resolution,
        )

    # ---- values ---------------------------------------------------------------------------
    def layer(self, name: str) -> GridMap:
        """One named layer as a 2-D map."""
        if name not in self.layers:
            raise KeyError(f"map {self.name!r} has no layer {name!r}; it has {self.layers}")
        return GridMap(
            self.data[..., self.layers.index(name)],
            self.origin,
            self.resolution,
            (),
            f"{self.name}.{name}",
        )

    def value_at(
        self,
        x: np.ndarray | float,
        y: np.ndarray | float,
        layer: str | None = None,
        outside: float | None = None,
    ) -> np.ndarray:
        """Bilinear value at world (x, y); accepts arrays of any (matching) shape.

        A NaN corner makes the value NaN (unknown stays unknown). Outside the map this raises
        ``OutOfBounds``, unless ``outside`` is given, which is then returned there.
        """
        x = np.asarray(x, dtype=np.float64)
        y = np.asarray(y, dtype=np.float64)
        inside = self.contains(x, y)
        if outside is None:
            self._check_inside(x, y, inside)
        grid = self.data if layer is None else self.data[..., self.layers.index(layer)]
        if grid.ndim != 2:
            raise ValueError(f"map {self.name!r} has layers {self.layers}; name one with layer=")
        ny, nx = self.shape
        fx = np.clip((x - self.origin[0]) / self.resolution, 0.0, nx - 1.0)
        fy = np.clip((y - self.origin[1]) / self.resolution, 0.0, ny - 1.0)
        ix0 = np.minimum(np.floor(fx).astype(np.int64), nx - 2)
        iy0 = np.minimum(np.floor(fy).astype(np.int64), ny - 2)
        tx, ty = fx - ix0, fy - iy0
        v00 = grid[iy0, ix0]
        v01 = grid[iy0, ix0 + 1]
        v10 = grid[iy0 + 1, ix0]
        v11 = grid[iy0 + 1, ix0 + 1]
        value = (v00 * (1 - tx) + v01 * tx) * (1 - ty) + (v10 * (1 - tx) + v11 * tx) * ty
        if outside is not None:
            value = np.where(inside, value, outside)
        return value

    def _check_inside(self, x, y, inside: np.ndarray | None = None) -> None:
        inside = self.contains(x, y) if inside is None else inside
        if not np.all(inside):
            xa, ya = np.broadcast_arrays(np.asarray(x), np.asarray(y))
            bad = np.argwhere(~np.broadcast_to(inside, xa.shape))[0]
            px, py = float(xa[tuple(bad)]), float(ya[tuple(bad)])
            xmin, ymin, xmax, ymax = self.bounds
            raise OutOfBounds(
                f"point ({px:.3f}, {py:.3f}) is outside map {self.name!r} "
                f"[{xmin:.3f}, {xmax:.3f}] x [{ymin:.3f}, {ymax:.3f}]"
            )

    # ---- comparison -------------------------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, GridMap):
            return NotImplemented
        return (
            self.origin == other.origin
            and self.resolution == other.resolution
            and self.layers == other.layers
            and self.name == other.name
            and self.data.shape == other.data.shape
            and bool(np.array_equal(self.data, other.data, equal_nan=True))
        )

    __hash__ = None  # type: ignore[assignment]
