"""The gradient map: dh/dx and dh/dy of the height map by central differences (report 2.2).

``grad_x = (h(x + dx, y) - h(x - dx, y)) / (2 dx)``, and likewise in y. Where one
neighbour is missing (the map's border, or a NaN cell) the one-sided difference with the
other neighbour is used; where both are missing, or the cell itself is NaN, the gradient
is NaN.
"""

from __future__ import annotations

import numpy as np

from quadnav.maps.grid_map import GridMap


def _axis_gradient(h: np.ndarray, axis: int, step: float) -> np.ndarray:
    """NaN-aware central difference along ``axis``, one-sided where a neighbour is unknown."""
    h = np.moveaxis(h, axis, 0)
    nan = np.full_like(h[:1], np.nan)
    ahead = np.concatenate([h[1:], nan])  # h[i + 1], NaN past the border
    behind = np.concatenate([nan, h[:-1]])  # h[i - 1]
    central = (ahead - behind) / (2.0 * step)
    forward = (ahead - h) / step
    backward = (h - behind) / step
    g = np.where(np.isfinite(central), central, np.where(np.isfinite(forward), forward, backward))
    g[~np.isfinite(h)] = np.nan
    return np.moveaxis(g, 0, axis)


def gradient_map(height: GridMap) -> GridMap:
    """The gradient of ``height`` (a single-layer GridMap) as a GridMap named ``gradient``.

    Returns layers ``("x", "y")`` (dh/dx, dh/dy, dimensionless) on the same grid; NaN where
    the height is NaN or has no known neighbour along that axis.
    """
    h = np.asarray(height.data, dtype=np.float64)
    if h.ndim != 2:
        raise ValueError(
            f"gradient_map needs a single-layer height map, got layers {height.layers}"
        )
    r = height.resolution
    data = np.stack([_axis_gradient(h, 1, r), _axis_gradient(h, 0, r)], axis=-1)
    return height.with_data(data, name="gradient", layers=("x", "y"))
