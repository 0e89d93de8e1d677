"""LatticeSampler: strided lookups equal GridMap.value_at and nearest-cell reads."""

from __future__ import annotations

import numpy as np

from quadnav.maps.grid_map import GridMap
from quadnav.maps.lattice_sampler import LatticeSampler, cell_step


def random_map(seed: int = 0) -> GridMap:
    rng = np.random.default_rng(seed)
    data = rng.random((61, 101))
    data[rng.random(data.shape) < 0.01] = np.nan
    return GridMap(data, (0.0, 0.0), 0.05)  # 5 x 3 m


def test_cell_step():
    assert cell_step(np.arange(10) * 0.1 + 0.013, 0.05) == 2
    assert cell_step(np.arange(10) * 0.1, 0.02) == 5
    assert cell_step(np.arange(10) * 0.07, 0.05) is None  # not a whole number of cells
    assert cell_step(np.array([0.0, 0.1, 0.3]), 0.05) is None  # irregular
    assert cell_step(np.array([1.0]), 0.05) == 1


def test_bilinear_and_nearest_match_the_map_everywhere_including_off_it():
    grid = random_map()
    # a lattice running past every edge (one state beyond), anchored off the cell grid
    xs, ys = -0.4 + 0.137 + 0.1 * np.arange(55), -0.3 + 0.011 + 0.1 * np.arange(35)
    sampler = LatticeSampler(grid, xs, ys, reach=1.0)
    rng = np.random.default_rng(1)
    offsets = [(0.0, 0.0), (0.025, -0.025), (1.0, -1.0)] + list(rng.uniform(-1, 1, (20, 2)))
    for ox, oy in offsets:
        px, py = np.meshgrid(xs + ox, ys + oy)
        expected = grid.value_at(px, py, outside=np.nan)
        np.testing.assert_allclose(sampler.bilinear(ox, oy), expected, rtol=1e-12, atol=1e-12)
        ix = np.clip(np.rint((px - grid.origin[0]) / grid.resolution), 0, 100).astype(int)
        iy = np.clip(np.rint((py - grid.origin[1]) / grid.resolution), 0, 60).astype(int)
        near = np.where(grid.contains(px, py), grid.data[iy, ix], np.nan)
        np.testing.assert_array_equal(sampler.nearest(ox, oy), near)
        # inside() is the run of rows and columns on the map
        j0, j1, i0, i1 = sampler.inside(ox, oy).tolist()
        on = grid.contains(px, py)
        assert on[j0:j1, i0:i1].all() and on.sum() == (j1 - j0) * (i1 - i0)


def test_clipped_border_lookups_keep_value_at_nan_rule():
    """Past the edge cells value_at clips onto the edge but still reads the next cell in;
    a NaN there makes the value NaN, and the sampler must agree."""
    data = random_map().data.copy()
    data[:, 1] = data[:, -2] = data[1, :] = data[-2, :] = np.nan
    grid = GridMap(data, (0.0, 0.0), 0.05)
    xs, ys = -0.02 + 0.1 * np.arange(51), -0.015 + 0.1 * np.arange(31)
    sampler = LatticeSampler(grid, xs, ys, reach=0.1)
    for ox, oy in [(0.0, 0.0), (0.04, 0.03), (-0.003, 0.0)]:
        px, py = np.meshgrid(xs + ox, ys + oy)
        expected = grid.value_at(px, py, outside=np.nan)
        np.testing.assert_array_equal(np.isnan(sampler.bilinear(ox, oy)), np.isnan(expected))


def test_lattice_fully_off_the_map_is_all_nan():
    grid = random_map()
    xs, ys = 0.1 * np.arange(10), 0.1 * np.arange(5)
    sampler = LatticeSampler(grid, xs, ys, reach=20.0)
    assert np.isnan(sampler.bilinear(10.0, 0.0)).all()
    assert np.isnan(sampler.nearest(0.0, -10.0)).all()
