"""Known answers of maps/ parts no other fast test pins (issue 19's survivors of a maps/
sample at b96add2): the chain that builds the scatter list, the mast camera's views, the
overhead grid over a region away from the origin, the lattice sampler's fit test, the
scatter list's equality."""

from __future__ import annotations

import numpy as np

from quadnav.maps.depth_camera import CameraIntrinsics, overhead_views, path_views
from quadnav.maps.grid_map import GridMap
from quadnav.maps.lattice_sampler import LatticeSampler
from quadnav.maps.report_cost import ReportCostModel
from quadnav.maps.scatter import ScatterList
from quadnav.maps.terrain import terrain_maps


def test_terrain_maps_builds_the_scatter_list_at_the_granularity():
    height = GridMap(np.zeros((41, 61)), (0.0, 0.0), 0.05, "height")  # 3 m x 2 m, flat
    maps = terrain_maps(height, ReportCostModel(), granularity=0.25, max_cost=0.9)
    assert maps.scatter.granularity == 0.25
    xy = maps.scatter.xy
    assert len(xy) > 50 and np.allclose(np.round(xy / 0.25) * 0.25, xy, atol=1e-9)
    assert maps.cost.shape == height.shape
    assert np.all(maps.gradient.layer("x").data[1:-1, 1:-1] == 0.0)  # a flat map: no slope


def test_the_mast_camera_takes_a_view_every_spacing_along_the_line():
    views = path_views((1.0, 2.0, 0.0), (4.5, 2.0, 0.0), 0.25, 3.0, 45.0, 1.0)
    eyes = np.array([eye for eye, _, _ in views])
    # ceil(3.5 / 1.0) = 4 views, from the start, 0.875 m apart, 3 m above the ground level
    np.testing.assert_allclose(eyes, [[1.0 + 0.875 * k, 2.0, 3.25] for k in range(4)], atol=1e-12)
    # looking along the line, 45 degrees down
    look = views[0][1] - views[0][0]
    np.testing.assert_allclose(look / np.linalg.norm(look), [np.sqrt(0.5), 0.0, -np.sqrt(0.5)])
    # a line shorter than one spacing: one view, at the start
    (eye, _, _), *rest = path_views((1.0, 2.0, 0.0), (1.6, 2.0, 0.0), 0.0, 3.0, 45.0, 1.0)
    assert rest == [] and np.allclose(eye, [1.0, 2.0, 3.0])


def test_the_overhead_grid_covers_a_region_away_from_the_origin():
    intr = CameraIntrinsics()
    region = (20.0, -7.0, 31.0, -1.0)  # 11 m x 6 m
    views = overhead_views(region, 0.0, 3.0, intr, 0.2)
    eyes = np.array([eye for eye, _, _ in views])
    half_y = 3.0 * intr.tan_half_fov
    half_x = half_y * intr.aspect
    # the footprints' union covers the region, and no camera stands outside it
    assert eyes[:, 0].min() - half_x <= 20.0 and eyes[:, 0].max() + half_x >= 31.0
    assert eyes[:, 1].min() - half_y <= -7.0 and eyes[:, 1].max() + half_y >= -1.0
    assert np.all((eyes[:, 0] >= 20.0) & (eyes[:, 0] <= 31.0))
    assert np.all((eyes[:, 1] >= -7.0) & (eyes[:, 1] <= -1.0))


def test_the_lattice_sampler_fits_only_whole_cell_steps_on_both_axes():
    grid = GridMap(np.zeros((10, 10)), (0.0, 0.0), 0.1, "height")
    whole = np.arange(5) * 0.2
    half = np.arange(5) * 0.15
    assert LatticeSampler.fits(grid, whole, whole)
    assert not LatticeSampler.fits(grid, half, whole)
    assert not LatticeSampler.fits(grid, whole, half)


def test_scatter_lists_are_equal_only_with_the_same_points_and_granularity():
    pts = np.array([[0.0, 0.0, 0.1, 0.2], [0.1, 0.0, 0.1, 0.3]])
    a = ScatterList(pts, 0.1)
    assert a == ScatterList(pts.copy(), 0.1)
    assert a != ScatterList(pts, 0.2)  # same points, another granularity
    assert a != ScatterList(pts[:1], 0.1)  # same granularity, other points
