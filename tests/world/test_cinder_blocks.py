"""The cinder-block course: ramp, zigzag ridges, stacked blocks tilted in alternating directions."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.errors import ConfigError
from quadnav.maps.gradient import gradient_map
from quadnav.maps.pybullet_heightmap import PybulletHeightMapper
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from quadnav.world.cinder_blocks import DIRECTIONS, CinderBlocksWorld
from tests.world.worlds_from_conf import make_world, world_generator

EXACT = {"tilt_jitter_deg": 0.0}


@pytest.fixture(scope="module")
def course():
    gen = world_generator("cinder_blocks", **EXACT)
    assert isinstance(gen, CinderBlocksWorld)
    world = gen.build()
    height = TrimeshHeightMapper(0.01).build(world)
    return gen, world, height, gradient_map(height)


def test_default_course_counts_and_extent(course):
    gen, world, _, _ = course
    xmin, ymin, xmax, ymax = world.region
    assert ymax - ymin == pytest.approx(2.4)  # about 2.5 m wide, as the DRC course
    assert np.hypot(world.goal[0] - world.start[0], world.goal[1] - world.start[1]) >= 7.0
    blocks = [k for k in world.obstacles if k.startswith("block_")]
    ridges = [k for k in world.obstacles if k.startswith("ridge_")]
    # rows of 1, 2, 3, 3, 2, 1 layers, 6 cells across, 2 blocks a cell
    assert len(blocks) == 2 * 6 * (1 + 2 + 3 + 3 + 2 + 1) == 144
    assert len(ridges) == 2 * 4
    assert all(m.is_watertight and m.is_convex for m in world.obstacles.values())
    assert world.start[0] < gen.ramp_start and world.goal[0] > gen.field_end


def test_ramp_and_platform(course):
    gen, world, height, grad = course
    gx, gy = height.mesh_xy()
    ramp = (gx > gen.ramp_start + 0.02) & (gx < gen.ramp_end - 0.02)
    assert np.allclose(grad.data[ramp, 0], np.tan(np.radians(10.0)))
    assert np.allclose(grad.data[ramp, 1], 0.0)
    assert gen.ramp_end - gen.ramp_start == pytest.approx(0.15 / np.tan(np.radians(10.0)))
    between = (gx > gen.ramp_end + 0.02) & (gx < gen.ridge_x[0] - 0.1)
    assert np.allclose(height.data[between], 0.15)
    for (x, y, _), z in ((world.start, 0.0), (world.goal, 0.15)):  # flat, bare pads
        pad = np.hypot(gx - x, gy - y) <= 1.0
        assert np.allclose(height.data[pad], z, atol=1e-12)


def test_zigzag_ridges_cross_the_whole_width(course):
    gen, world, height, _ = course
    gx, gy = height.mesh_xy()
    for x in gen.ridge_x:
        row = (gx >= x - 0.1) & (gx <= x + gen.zigzag_depth + 0.1)
        # every line along x through the row meets a ridge top (0.15 + 0.10)
        tops = np.where(row, height.data, 0.0).max(axis=1)
        assert np.allclose(tops, 0.25)


def test_field_tops_are_tilted_15_degrees_in_alternating_directions(course):
    gen, world, height, grad = course
    fx, fy = gen.field_origin(world.region)
    gx, gy = height.mesh_xy()
    top = 0.0
    for i, n in enumerate(gen.levels):
        for j in range(gen.columns):
            x0, y0 = fx + i * 0.4, fy + j * 0.4
            inner = (gx > x0 + 0.02) & (gx < x0 + 0.38) & (gy > y0 + 0.02) & (gy < y0 + 0.38)
            dx, dy = DIRECTIONS[(i + 2 * j) % 4]
            t = np.tan(np.radians(15.0))
            assert np.allclose(grad.data[inner, 0], t * dx) and np.allclose(
                grad.data[inner, 1], t * dy
            )
            # the top's height at the cell's centre: platform + n layers of 0.15
            c0, cx, cy = gen.top_plane(i, j, world.region)
            assert c0 + cx * (x0 + 0.2) + cy * (y0 + 0.2) == pytest.approx(0.15 + 0.15 * n)
            top = max(top, float(height.data[inner].max()))
    # three layers on the platform: up to 0.6 m at the centre, 0.6 + 0.2 tan 15 at an edge
    # (0.17-0.18 m from the centre at the inner parts' last cells)
    assert top == pytest.approx(0.6 + 0.18 * np.tan(np.radians(15.0)), abs=0.01 * 0.27)
    highest = max(m.bounds[1, 2] for m in world.obstacles.values())
    assert highest == pytest.approx(0.6 + 0.2 * np.tan(np.radians(15.0)))
    # neighbours tilt in different directions
    dirs = np.array([[(i + 2 * j) % 4 for j in range(6)] for i in range(6)])
    assert np.all(dirs[1:] != dirs[:-1]) and np.all(dirs[:, 1:] != dirs[:, :-1])


def test_seed_jitters_the_tilts_slightly():
    a, b = world_generator("cinder_blocks", seed=0), world_generator("cinder_blocks", seed=1)
    assert not np.allclose(a.tilts(), b.tilts())
    assert np.all(np.abs(a.tilts() - 15.0) <= 2.0)
    assert np.array_equal(a.tilts(), world_generator("cinder_blocks", seed=0).tilts())


def test_both_ray_casters_agree():
    world = make_world("cinder_blocks", seed=3)
    for res in (0.02, 0.025):
        a = TrimeshHeightMapper(res).build(world)
        b = PybulletHeightMapper(res).build(world)
        assert np.abs(a.data - b.data).max() < 1e-9


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"levels": [1, 4]}, r"world\.levels=\[1, 4\]: each must be 1, 2 or 3"),
        ({"levels": []}, r"world\.levels"),
        ({"tilt_deg": 25.0}, r"world\.tilt_deg=25\.0"),
        ({"ramp_slope_deg": 0.0}, r"world\.ramp_slope_deg=0\.0"),
        ({"field_start": 4.0}, r"world\.field_start=4\.0: .*must follow each other"),
        ({"columns": 7}, r"world\.columns=7"),
        ({"block_size": [0.4, 0.3, 0.15]}, r"world\.block_size"),
        ({"ridge_height": -0.1}, r"world\.ridge_height"),
    ],
)
def test_bad_cinder_blocks_parameters_name_the_key(overrides, message):
    with pytest.raises(ConfigError, match=message):
        make_world("cinder_blocks", **overrides)
