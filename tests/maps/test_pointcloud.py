"""heightmap=pointcloud: known answers for file clouds and the simulated depth camera."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from quadnav.app.config import build
from quadnav.errors import ConfigError, InputError
from quadnav.maps.gradient import gradient_map
from quadnav.maps.grid_map import GridMap
from quadnav.maps.height import HeightMapper
from quadnav.maps.pointcloud import (
    PointCloudHeightMapper,
    bin_points,
    fill_small_holes,
    read_point_cloud,
    reference_height_map,
)
from quadnav.world.obstacle import ObstacleWorld
from quadnav.world.world import World

REGION = (0.0, 0.0, 4.0, 3.0)


def plane_world(obstacles: dict | None = None) -> World:
    floor = trimesh.creation.box((6.0, 5.0, 0.1))
    floor.apply_translation((2.0, 1.5, -0.05))
    return World("test", [floor], REGION, (0.8, 1.5, 0.0), (3.2, 1.5, 0.0), obstacles or {})


def box_world() -> World:
    # faces off the 2 cm lattice of cell centres, as the built-in obstacle world's are
    box = trimesh.creation.box((1.0, 0.8, 0.3))
    box.apply_translation((2.007, 1.507, 0.15))
    return plane_world({"box": box})


def ramp_points(slope_deg: float, yaw_deg: float, spacing: float = 0.005) -> np.ndarray:
    """A dense regular grid of points on z = tan(slope) * (x cos(yaw) + y sin(yaw))."""
    t, yaw = np.tan(np.radians(slope_deg)), np.radians(yaw_deg)
    xs = np.arange(REGION[0] - 0.1, REGION[2] + 0.1, spacing) + spacing / 3
    ys = np.arange(REGION[1] - 0.1, REGION[3] + 0.1, spacing) + spacing / 3
    x, y = (a.ravel() for a in np.meshgrid(xs, ys))
    return np.column_stack([x, y, t * (x * np.cos(yaw) + y * np.sin(yaw))])


def file_mapper(path, **kw) -> PointCloudHeightMapper:
    return PointCloudHeightMapper(
        resolution=0.02, source="file", path=str(path), compare=False, **kw
    )


# ---- point cloud files -------------------------------------------------------------------
@pytest.mark.parametrize(("slope_deg", "yaw_deg"), [(15.0, 0.0), (10.0, 30.0)])
def test_ply_ramp_gives_its_slope_in_the_gradient_map(tmp_path, slope_deg, yaw_deg):
    path = tmp_path / "ramp.ply"
    trimesh.PointCloud(ramp_points(slope_deg, yaw_deg)).export(path)
    height = file_mapper(path).build(plane_world())
    grad = gradient_map(height)
    t, yaw = np.tan(np.radians(slope_deg)), np.radians(yaw_deg)
    inner = (slice(3, -3), slice(3, -3))
    np.testing.assert_allclose(grad.layer("x").data[inner], t * np.cos(yaw), atol=2e-3)
    np.testing.assert_allclose(grad.layer("y").data[inner], t * np.sin(yaw), atol=2e-3)


@pytest.mark.parametrize("suffix", [".npy", ".xyz", ".csv", ".pcd"])
def test_other_file_formats_read_the_same_points(tmp_path, suffix):
    points = ramp_points(10.0, 0.0, spacing=0.05)
    path = tmp_path / f"cloud{suffix}"
    if suffix == ".npy":
        np.save(path, points)
    elif suffix == ".xyz":
        np.savetxt(path, points, header="x y z")
    elif suffix == ".csv":
        np.savetxt(path, points, delimiter=",")
    else:
        header = (
            f"VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS {len(points)}\nDATA ascii\n"
        )
        path.write_text(
            header + "\n".join(" ".join(f"{v:.9f}" for v in row) for row in points) + "\n"
        )
    np.testing.assert_allclose(read_point_cloud(path), points, atol=1e-8)


def test_empty_cloud_is_an_input_error(tmp_path):
    np.save(tmp_path / "empty.npy", np.empty((0, 3)))
    (tmp_path / "empty.xyz").write_text("# nothing here\n")
    for name in ("empty.npy", "empty.xyz"):
        with pytest.raises(InputError, match="no .*points"):
            file_mapper(tmp_path / name).build(plane_world())


def test_nan_points_are_an_input_error_or_dropped_on_request(tmp_path):
    points = ramp_points(10.0, 0.0, spacing=0.01)
    points[::97, 2] = np.nan
    path = tmp_path / "holes.npy"
    np.save(path, points)
    with pytest.raises(InputError, match="NaN .*nan_policy=drop"):
        file_mapper(path).build(plane_world())
    height = file_mapper(path, nan_policy="drop").build(plane_world())
    assert np.isfinite(height.data).all()


def test_missing_malformed_and_out_of_region_files(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        file_mapper(tmp_path / "nope.ply").build(plane_world())
    np.save(tmp_path / "flat.npy", np.zeros((10, 2)))
    with pytest.raises(InputError, match=r"\(n, 3\)"):
        file_mapper(tmp_path / "flat.npy").build(plane_world())
    np.save(tmp_path / "far.npy", np.full((10, 3), 100.0))
    with pytest.raises(InputError, match="inside world.region"):
        file_mapper(tmp_path / "far.npy").build(plane_world())


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"resolution": 0}, "heightmap.resolution"),
        ({"source": "lidar"}, "heightmap.source"),
        ({"source": "file"}, "heightmap.path"),
        ({"reduce": "mean"}, "heightmap.reduce"),
        ({"dropout": 1.0}, "heightmap.dropout"),
        ({"noise_sigma": -0.1}, "heightmap.noise_sigma"),
        ({"max_gap_cells": -1}, "heightmap.max_hole_cells"),
        ({"nan_policy": "ignore"}, "heightmap.nan_policy"),
        ({"overlap": 1.0}, "heightmap.overlap"),
        ({"camera": {"near": 2.0, "far": 1.0}}, "heightmap.camera.near"),
        ({"views": [[0, 0, 1]]}, r"heightmap.views\[0\]"),
    ],
)
def test_bad_parameters_name_the_key(kwargs, key):
    with pytest.raises(ConfigError, match=key):
        PointCloudHeightMapper(**kwargs)


# ---- binning and holes -----------------------------------------------------------------------
def test_binning_reducers():
    grid = GridMap.from_region((0.0, 0.0, 1.0, 1.0), 0.5)
    # cell (0, 0) gets z = 0..9, cell (ix=1, iy=0) one point, the rest nothing
    pts = np.column_stack([np.linspace(-0.2, 0.2, 10), np.zeros(10), np.arange(10.0)])
    pts = np.vstack([pts, [[0.5, 0.0, 5.0]], [[0.001, 0.0, 42.0]]])
    for reduce, expect in (("max", 42.0), ("percentile", 9.0), ("nearest", 42.0)):
        h, counts = bin_points(pts, grid, reduce, percentile=90.0)
        assert h[0, 0] == expect, reduce
        assert h[0, 1] == 5.0 and np.isnan(h[1]).all()
    assert counts[0, 0] == 11 and counts[0, 1] == 1
    h, _ = bin_points(pts, grid, "max", min_points=2)
    assert np.isnan(h[0, 1])


def test_small_holes_are_filled_and_large_ones_stay_unseen():
    h = np.zeros((20, 20))
    h[5, 5] = np.nan  # a one-cell hole
    h[10:16, 10:16] = np.nan  # 36 cells
    h[0, :3] = np.nan  # touches the border: outside the view, not a hole
    out, n = fill_small_holes(h, max_hole_cells=16)
    assert n == 1 and out[5, 5] == 0.0
    assert np.isnan(out[10:16, 10:16]).all() and np.isnan(out[0, :3]).all()


@pytest.mark.parametrize("width", [1, 2, 3, 4, 5, 6])
def test_unseen_strips_up_to_max_gap_cells_wide_are_filled_from_their_nearest_side(width):
    """A strip across the whole map between a 0 m and a 1 m level (a riser's dropped depth
    edge): it touches the border and is larger than any island, yet up to max_gap_cells
    wide it is filled, each cell from the nearer side; wider, it stays unseen."""
    h = np.zeros((30, 40))
    h[:, 18 + width :] = 1.0
    h[:, 18 : 18 + width] = np.nan
    out, n = fill_small_holes(h, max_hole_cells=16, max_gap_cells=4)
    if width <= 4:
        assert n == 30 * width and np.isfinite(out).all()
        for k in range(width):  # cell 18 + k: k + 1 cells from the 0 m side, width - k from 1 m
            if k + 1 != width - k:
                assert (out[:, 18 + k] == (0.0 if k + 1 < width - k else 1.0)).all()
    else:
        assert n == 0 and np.isnan(out[:, 18 : 18 + width]).all()
    # max_gap_cells=0: only islands, as before
    assert fill_small_holes(h, max_hole_cells=16, max_gap_cells=0)[1] == 0


def test_gaps_do_not_grow_into_a_wide_unseen_region_or_one_along_the_border():
    h = np.zeros((30, 40))
    h[:, 30:] = np.nan  # the sensor's view ends: 10 cells along the border
    h[8:20, 8:20] = np.nan  # 144 cells inside: wider than any gap, larger than any hole
    out, n = fill_small_holes(h, max_hole_cells=16, max_gap_cells=4)
    assert n == 0 and np.isnan(out[:, 30:]).all() and np.isnan(out[8:20, 8:20]).all()


# ---- the simulated depth camera ---------------------------------------------------------------
def test_depth_camera_back_projection_is_exact_on_an_oblique_view():
    """A tilted view of a plane: every point at z = 0 (pixel-corner sampling, linear depth)."""
    mapper = PointCloudHeightMapper(views=[[0.5, 0.4, 2.0, 2.5, 1.8, 0.0]], compare=False)
    points, n_views = mapper.camera_points(plane_world(), np.random.default_rng(0))
    assert n_views == 1 and len(points) > 30_000
    assert np.abs(points[:, 2]).max() < 5e-4


def test_depth_camera_box_world_matches_the_ray_cast_map():
    world = box_world()
    mapper = PointCloudHeightMapper()
    height = mapper.build(world, np.random.default_rng(0))
    m = mapper.metrics()
    assert m["observed_fraction"] > 0.95
    assert m["map_rmse_m"] < 0.01
    assert height.value_at(2.0, 1.5) == pytest.approx(0.3, abs=1e-3)
    assert height.value_at(0.5, 0.5) == pytest.approx(0.0, abs=1e-3)


def test_depth_camera_leaves_no_unseen_line_along_a_riser_across_the_map():
    """A 0.3 m step across the whole width (a terrace's riser): the camera drops the pixels
    at its depth edge, an unseen line from border to border that used to cut the map in
    two (the body planner found every terrace goal cut off). It is filled now, and the
    map has the step: 0 m before it, 0.3 m after."""
    riser = trimesh.creation.box((2.0, 5.0, 0.3))
    riser.apply_translation((3.007, 1.5, 0.15))  # its face at x = 2.007 m, across y
    mapper = PointCloudHeightMapper(compare=False)
    height = mapper.build(plane_world({"riser": riser}), np.random.default_rng(0))
    seen = np.isfinite(height.data)
    assert seen.any(axis=0).all() and seen.mean() > 0.95
    xs = height.origin[0] + height.resolution * np.arange(height.shape[1])
    row = height.data[height.shape[0] // 2]
    assert np.all(row[(xs > 1.0) & (xs < 1.95)] == pytest.approx(0.0, abs=2e-3))
    assert np.all(row[(xs > 2.05) & (xs < 3.5)] == pytest.approx(0.3, abs=2e-3))
    assert mapper.metrics()["map_filled_cells"] > 0
    # without the gap rule the line is there: a column the camera never saw
    mapper = PointCloudHeightMapper(compare=False, max_gap_cells=0)
    height = mapper.build(plane_world({"riser": riser}), np.random.default_rng(0))
    assert not np.isfinite(height.data).any(axis=0).all()


def test_depth_camera_on_the_obstacle_world_within_1cm_over_observed_cells():
    world = ObstacleWorld("obstacle", [0.0, 0.0, 10.0, 6.0], None, None).build()
    # no gaps filled: the map's finite cells are then the observed ones the metric covers
    mapper = PointCloudHeightMapper(max_gap_cells=0)
    height = mapper.build(world, np.random.default_rng(0))
    m = mapper.metrics()
    assert m["map_rmse_m"] < 0.01
    assert m["observed_fraction"] > 0.9
    # the comparison is against heightmap=trimesh over the cells the camera saw
    truth = reference_height_map(world, 0.02)
    seen = np.isfinite(height.data)
    assert np.sqrt(np.nanmean((height.data[seen] - truth.data[seen]) ** 2)) == pytest.approx(
        m["map_rmse_m"], abs=2e-3
    )


def test_noise_is_seeded_by_the_runners_generator():
    world = box_world()
    mapper = PointCloudHeightMapper(noise_sigma=0.01, dropout=0.1, compare=True)
    a = mapper.build(world, np.random.default_rng(3))
    rmse = mapper.metrics()["map_rmse_m"]
    b = mapper.build(world, np.random.default_rng(3))
    c = mapper.build(world, np.random.default_rng(4))
    assert a == b and a != c
    assert 0.003 < rmse < 0.05


def test_a_camera_that_sees_nothing_of_the_region_is_an_input_error():
    looking_up = PointCloudHeightMapper(views=[[2.0, 1.5, 1.0, 2.0, 1.5, 5.0]], compare=False)
    with pytest.raises(InputError, match="depth camera .*none of its 0 points"):
        looking_up.build(plane_world())
    # it sees the floor, but only far outside the region
    elsewhere = PointCloudHeightMapper(views=[[30.0, 30.0, 2.0, 30.0, 30.0, 0.0]], compare=False)
    big_floor = trimesh.creation.box((80.0, 80.0, 0.1))
    world = World("far", [big_floor], REGION, (0.8, 1.5, 0.0), (3.2, 1.5, 0.0))
    with pytest.raises(InputError, match="inside world.region"):
        elsewhere.build(world)


def test_the_option_file_builds_a_height_mapper(cfg_factory):
    cfg = cfg_factory("heightmap=pointcloud", "heightmap.noise_sigma=0.01")
    mapper = build(cfg.heightmap, HeightMapper, "heightmap")
    assert isinstance(mapper, PointCloudHeightMapper) and mapper.noise_sigma == 0.01


def test_the_mapper_passes_its_percentile_to_the_binning(tmp_path):
    """reduce=percentile through build: a cell of 11 points at z = 0..10 m reads its 90th
    percentile, 9 m; the default percentile is conf/heightmap/pointcloud.yaml's 95."""
    floor = ramp_points(0.0, 0.0, spacing=0.05)
    cell = np.column_stack([np.full(11, 2.001), np.full(11, 1.501), np.arange(11.0)])
    path = tmp_path / "cloud.npy"
    np.save(path, np.vstack([floor, cell]))
    height = file_mapper(path, reduce="percentile", percentile=90.0).build(plane_world())
    assert height.value_at(2.0, 1.5) == pytest.approx(9.0)
    assert PointCloudHeightMapper().percentile == 95.0


def test_the_path_layout_looks_from_start_to_goal_and_no_overlap_is_allowed():
    world = box_world()  # start (0.8, 1.5), goal (3.2, 1.5), the floor (its terrain) at 0 m
    views = PointCloudHeightMapper(layout="path", spacing_m=1.0).camera_views(world)
    eyes = np.array([eye for eye, _, _ in views])
    np.testing.assert_allclose(eyes, [[0.8 + 0.8 * k, 1.5, 3.0] for k in range(3)], atol=1e-9)
    assert PointCloudHeightMapper(overlap=0.0).overlap == 0.0  # touching footprints: allowed
