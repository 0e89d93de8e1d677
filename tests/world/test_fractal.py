"""The fractal world: the report's rough terrain by default, the old gentle terrain on request.

Slopes are measured as the pipeline sees them: the height map ray cast by the default
mapper, its gradient map (``quadnav.maps.terrain.terrain_maps``), slope = atan(|grad|), over
the walked region (inside the region, outside the start and goal pads).
"""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.maps.report_cost import ReportCostModel
from quadnav.maps.terrain import terrain_maps
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from quadnav.world.fractal import FractalWorld
from tests.world.worlds_from_conf import GENTLE_FRACTAL, make_world, world_generator

FOOT_REACH = 0.91 + 0.05  # robosimian: feet 0.91 m from the torso centre, 0.05 m foot radius


def slope_stats(seed: int, **overrides) -> dict[str, float]:
    gen = world_generator("fractal", seed=seed, **overrides)
    assert isinstance(gen, FractalWorld)
    world = gen.build()
    height = TrimeshHeightMapper(0.02).build(world)
    maps = terrain_maps(height, ReportCostModel())
    gx, gy = height.mesh_xy()
    walked = gen.walked_mask(gx, gy, world.region, world.start, world.goal)
    slope = np.degrees(np.arctan(np.hypot(maps.gradient.data[..., 0], maps.gradient.data[..., 1])))
    z = height.data[walked]
    pads = [np.hypot(gx - x, gy - y) <= FOOT_REACH for x, y, _ in (world.start, world.goal)]
    return {
        "median": float(np.median(slope[walked])),
        "p95": float(np.percentile(slope[walked], 95)),
        "relief": float(z.max() - z.min()),
        "pad_range": max(float(np.ptp(height.data[p])) for p in pads),
        "pad_slope": max(float(slope[p].max()) for p in pads),
    }


@pytest.mark.parametrize("seed", range(6))
def test_default_is_the_reports_terrain_for_every_seed(seed):
    s = slope_stats(seed)
    assert 12.0 <= s["median"] <= 16.0, s
    assert 25.0 <= s["p95"] <= 30.0, s
    assert 0.8 <= s["relief"] <= 1.4, s  # the report: ~1.1 m over 8.5 m x 3 m
    # the robot stands on flat pads at start and goal: every foot within reach is level
    # (to within the mesh triangles that reach past flatten_radius = 1.0 m)
    assert s["pad_range"] < 1e-3 and s["pad_slope"] < 0.5, s


def test_default_region_is_long_and_narrow_with_start_and_goal_8m_apart():
    world = make_world("fractal")
    assert world.region == (0.0, 0.0, 11.0, 4.0)
    assert np.hypot(world.goal[0] - world.start[0], world.goal[1] - world.start[1]) >= 7.0


def test_median_slope_is_the_parameter():
    s = slope_stats(3, median_slope_deg=8.0)
    assert s["median"] == pytest.approx(8.0, abs=0.5)
    assert s["relief"] < 0.8


def test_gentle_values_give_the_old_terrain():
    s = slope_stats(0, **GENTLE_FRACTAL)
    assert s["median"] < 5.0 and s["p95"] < 12.0, s
    mesh = make_world("fractal", **GENTLE_FRACTAL).terrain[0]
    tilt = np.degrees(np.arccos(np.clip(np.abs(mesh.face_normals[:, 2]), 0, 1)))
    assert np.percentile(tilt, 99) < 20.0  # the cost model's default max slope


def test_fractal_world_is_seeded_bounded_and_flat_at_start_and_goal():
    a = make_world("fractal", seed=7, **GENTLE_FRACTAL).terrain[0]
    b = make_world("fractal", seed=7, **GENTLE_FRACTAL).terrain[0]
    c = make_world("fractal", seed=8, **GENTLE_FRACTAL).terrain[0]
    assert np.array_equal(a.vertices, b.vertices)
    assert not np.allclose(a.vertices[:, 2], c.vertices[:, 2])
    z = a.vertices[:, 2]
    assert np.abs(z).max() == pytest.approx(0.1, rel=1e-6)  # amplitude
    world = make_world("fractal", seed=7, **GENTLE_FRACTAL)
    for x, y, _ in (world.start, world.goal):
        near = np.hypot(a.vertices[:, 0] - x, a.vertices[:, 1] - y) <= 1.0
        assert near.any() and np.allclose(z[near], 0.0)  # pad_height=0
    rough = make_world("fractal", seed=7, **{**GENTLE_FRACTAL, "amplitude": 0.3}).terrain[0]
    assert np.abs(rough.vertices[:, 2]).max() == pytest.approx(0.3, rel=1e-6)


def test_default_pads_sit_in_the_terrain():
    """pad_height=null: each pad at the noise's mean around it, so different pads differ."""
    gen = world_generator("fractal", seed=2)
    world = gen.build()
    v = world.terrain[0].vertices
    levels = []
    for x, y, _ in (world.start, world.goal):
        near = np.hypot(v[:, 0] - x, v[:, 1] - y) <= gen.flatten_radius
        assert np.ptp(v[near, 2]) < 1e-9
        levels.append(v[near, 2][0])
    assert abs(levels[0] - levels[1]) > 1e-3


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"median_slope_deg": None}, r"world\.median_slope_deg=None, world\.amplitude=None"),
        ({"amplitude": 0.2}, r"give exactly one"),
        ({"median_slope_deg": 95.0}, r"world\.median_slope_deg=95"),
        ({"median_slope_deg": None, "amplitude": -0.1}, r"world\.amplitude"),
        ({"roughness": 0.0}, r"world\.roughness"),
        ({"octaves": 0}, r"world\.octaves"),
        ({"pad_height": "low"}, r"world\.pad_height"),
        ({"seed": "x"}, r"world\.seed"),
    ],
)
def test_bad_fractal_parameters_name_the_key(overrides, key):
    with pytest.raises(Exception, match=key) as info:
        make_world("fractal", **overrides)
    assert type(info.value).__name__ == "ConfigError"
