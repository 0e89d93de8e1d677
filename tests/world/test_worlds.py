"""Built-in worlds: every option file builds, and each world has the shape its design promises."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from quadnav.errors import ConfigError
from quadnav.world.obstacle import ObstacleWorld
from quadnav.world.world import World
from tests.world.worlds_from_conf import WORLD_NAMES, make_world, world_generator

# robosimian: nominal feet at (+-0.67, +-0.61) m from the torso centre, foot radius 0.05 m
FOOT_SPAN_Y = 2 * 0.61 + 2 * 0.05


def highest_z(world: World, x: float, y: float) -> float:
    """Height of the highest surface at (x, y), by a plain (non-embree) ray cast."""
    mesh = world.combined_mesh()
    ray = trimesh.ray.ray_triangle.RayMeshIntersector(mesh)
    loc, _, _ = ray.intersects_location([[x, y, 10.0]], [[0.0, 0.0, -1.0]])
    return float(loc[:, 2].max())


@pytest.mark.parametrize("name", WORLD_NAMES)
def test_every_world_option_builds(name):
    world = make_world(name)
    assert isinstance(world, World)
    assert world.name == name
    assert world.terrain and all(len(m.faces) for m in world.meshes)
    xmin, ymin, xmax, ymax = world.region
    for x, y, _ in (world.start, world.goal):
        assert xmin <= x <= xmax and ymin <= y <= ymax


@pytest.mark.parametrize("name", [n for n in WORLD_NAMES if n != "mesh"])
def test_terrain_reaches_beyond_the_region(name):
    world = make_world(name)
    (bx0, by0, _), (bx1, by1, _) = world.terrain[0].bounds
    xmin, ymin, xmax, ymax = world.region
    assert bx0 < xmin and by0 < ymin and bx1 > xmax and by1 > ymax


def test_flat_world_is_the_plane_z0():
    world = make_world("flat")
    assert world.region == (0.0, 0.0, 10.0, 6.0)
    assert np.allclose(world.terrain[0].vertices[:, 2], 0.0)
    assert world.obstacles == {}


def test_obstacle_world_blocks_the_straight_line_and_leaves_a_way_round():
    gen = world_generator("obstacle")
    assert isinstance(gen, ObstacleWorld)
    world = gen.build()
    assert set(world.obstacles) == {"box_a", "box_b", "platform"}
    feet = gen.footprints()
    tall = {k: v for k, v in feet.items() if gen.boxes[k][1][2] >= 0.5}
    assert len(tall) >= 2
    (sx, sy, _), (gx, gy, _) = world.start, world.goal
    crossed = []
    for key, (x0, y0, x1, y1) in tall.items():
        # too big to straddle, too tall to step on
        assert x1 - x0 > FOOT_SPAN_Y and y1 - y0 > FOOT_SPAN_Y
        # the straight start -> goal segment crosses it?
        t = np.linspace(0.0, 1.0, 2001)
        px, py = sx + t * (gx - sx), sy + t * (gy - sy)
        if np.any((px > x0) & (px < x1) & (py > y0) & (py < y1)):
            crossed.append(key)
            assert highest_z(world, (x0 + x1) / 2, (y0 + y1) / 2) == pytest.approx(0.8)
    assert crossed, "no tall box across the start -> goal line"
    # every pair of tall boxes is >= 2.5 m apart, and a crossed box leaves >= 2.5 m to a border
    keys = list(tall)
    for i, a in enumerate(keys):
        for b in keys[i + 1 :]:
            ax0, ay0, ax1, ay1 = tall[a]
            bx0, by0, bx1, by1 = tall[b]
            dx = max(bx0 - ax1, ax0 - bx1, 0.0)
            dy = max(by0 - ay1, ay0 - by1, 0.0)
            assert np.hypot(dx, dy) >= 2.5, (a, b)
    xmin, ymin, xmax, ymax = world.region
    for key in crossed:
        x0, y0, x1, y1 = tall[key]
        assert max(y0 - ymin, ymax - y1) >= 2.5
    # the platform is low enough to walk onto
    platform = world.obstacles["platform"]
    assert 0.05 <= platform.bounds[1, 2] <= 0.1
    assert world.terrain[0].bounds[1, 2] == 0.0  # terrain is separate from obstacles


def test_obstacle_faces_sit_off_the_cell_lattice():
    feet = world_generator("obstacle").footprints()
    for x0, y0, x1, y1 in feet.values():
        for edge in (x0, y0, x1, y1):
            for res in (0.01, 0.02, 0.025, 0.05, 0.1):
                # at least 1 mm from the nearest cell centre (origin 0)
                assert abs(edge - round(edge / res) * res) > 1e-3, (edge, res)


@pytest.mark.parametrize(("slope", "yaw"), [(10.0, 0.0), (-25.0, 30.0), (15.0, 90.0)])
def test_ramp_is_a_plane_through_the_region_centre(slope, yaw):
    gen = world_generator("ramp", slope_deg=slope, yaw_deg=yaw)
    world = gen.build()
    v = world.terrain[0].vertices
    cx, cy = 2.0, 1.5
    t = np.tan(np.radians(slope))
    expect = t * (
        (v[:, 0] - cx) * np.cos(np.radians(yaw)) + (v[:, 1] - cy) * np.sin(np.radians(yaw))
    )
    assert np.allclose(v[:, 2], expect)
    assert highest_z(world, cx, cy) == pytest.approx(0.0, abs=1e-12)
    assert gen.gradient == pytest.approx((t * np.cos(np.radians(yaw)), t * np.sin(np.radians(yaw))))


def test_step_world_has_one_step_across_the_path():
    world = make_world("step", step_height=0.15)
    step = world.obstacles["step"]
    (x0, y0, _), (x1, y1, z1) = step.bounds
    xmin, ymin, xmax, ymax = world.region
    assert z1 == pytest.approx(0.15)
    assert y0 < ymin and y1 > ymax  # spans the y extent: the edge is perpendicular to the path
    assert world.start[0] < x0 < world.goal[0] < x1
    assert highest_z(world, world.start[0], 1.5) == pytest.approx(0.0)
    assert highest_z(world, world.goal[0], 1.5) == pytest.approx(0.15)


@pytest.mark.parametrize(
    ("name", "overrides", "key"),
    [
        ("flat", {"start": [-1.0, 3.0, 0.0]}, "world.start"),
        ("obstacle", {"goal": [8.5, 7.0, 0.0]}, "world.goal"),
        ("flat", {"start": [1.0, 2.0]}, "world.start"),
        ("flat", {"region": [0, 0, -1, 6]}, "world.region"),
        ("ramp", {"slope_deg": 90.0}, "world.slope_deg"),
        ("ramp", {"slope_deg": "steep"}, "world.slope_deg"),
        ("step", {"step_height": -0.1}, "world.step_height"),
        ("step", {"step_x": 9.0}, "world.step_x"),
        ("fractal", {"amplitude": -0.1}, "world.amplitude"),
        ("fractal", {"roughness": 0.0}, "world.roughness"),
        ("fractal", {"octaves": 0}, "world.octaves"),
        ("fractal", {"seed": "x"}, "world.seed"),
        (
            "obstacle",
            {"boxes": {"b": {"centre": [1, 1], "size": [1, 1, -1]}}},
            "world.boxes.b.size",
        ),
    ],
)
def test_bad_world_parameters_name_the_key(name, overrides, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        make_world(name, **overrides)


def test_a_start_outside_the_region_fails_before_any_mesh_is_made():
    message = r"world\.start=\[-1, 3, \.\.\.\] lies outside world\.region"
    with pytest.raises(ConfigError, match=message):
        world_generator("flat", start=[-1.0, 3.0, 0.0])


@pytest.mark.parametrize("name", ["blocks", "terraces", "fractal", "cinder_blocks"])
def test_the_report_like_worlds_build_fast(name):
    import time

    world_generator(name, seed=1).build()  # imports and caches warm
    t0 = time.perf_counter()
    world = world_generator(name, seed=2).build()
    assert time.perf_counter() - t0 < 1.0  # typically 0.02-0.3 s; generous on a shared machine
    dx, dy = world.goal[0] - world.start[0], world.goal[1] - world.start[1]
    assert np.hypot(dx, dy) >= 7.0
