"""ReportCostModel: known answers on flat, ramp, step and obstacle worlds (report 2.2)."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.errors import ConfigError
from quadnav.maps.gradient import gradient_map
from quadnav.maps.grid_map import GridMap
from quadnav.maps.report_cost import ReportCostModel, window_cells
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from tests.world.worlds_from_conf import make_world, world_generator

A, B = 57.352, 99.36


def terrain_maps(name: str, res: float = 0.05, **overrides):
    height = TrimeshHeightMapper(res).build(make_world(name, **overrides))
    return height, gradient_map(height)


def interior(a: np.ndarray, cells: int = 4) -> np.ndarray:
    return a[cells:-cells, cells:-cells]


def report_slope(grad: float, grad_scale: float = 0.01) -> float:
    return A * np.arctan(B * grad_scale * grad)


def test_window_is_the_nearest_odd_cell_count():
    assert window_cells(0.1, 0.02) == 5
    assert window_cells(0.1, 0.05) == 3
    assert window_cells(0.2, 0.02) == 11
    assert window_cells(0.1, 0.5) == 3  # never fewer than 3


def test_flat_world_costs_nothing_anywhere():
    height, grad = terrain_maps("flat")
    cost = ReportCostModel().build(height, grad)
    assert cost.name == "cost" and cost.shape == height.shape
    assert not np.isnan(cost.data).any()
    assert np.array_equal(cost.data, np.zeros(height.shape))


@pytest.mark.parametrize(
    ("slope", "yaw", "grad_scale"),
    [
        (30.0, 0.0, 0.01),
        (-35.0, 0.0, 0.01),
        (30.0, 45.0, 0.01),
        (40.0, 90.0, 0.01),
        (0.3, 0.0, 1.0),
    ],
)
def test_ramp_slope_heuristic_is_the_report_formula(slope, yaw, grad_scale):
    height, grad = terrain_maps("ramp", slope_deg=slope, yaw_deg=yaw)
    model = ReportCostModel(grad_scale=grad_scale)
    parts = model.heuristics(height, grad)
    t = np.tan(np.radians(slope))
    expect = sum(
        max(abs(report_slope(t * c, grad_scale)) - 20.0, 0.0)
        for c in (np.cos(np.radians(yaw)), np.sin(np.radians(yaw)))
    )
    assert expect > 0
    assert np.allclose(interior(parts["slope"]), expect, atol=1e-9)
    assert np.allclose(interior(parts["slope_difference"]), 0.0, atol=1e-3)  # a plane is smooth
    # uniform cost normalised by its maximum: 1 everywhere
    assert np.allclose(model.build(height, grad).data, 1.0)


def test_gentle_ramp_costs_nothing():
    height, grad = terrain_maps("ramp", slope_deg=10.0, yaw_deg=20.0)
    assert report_slope(np.tan(np.radians(10.0))) < 20.0
    assert np.array_equal(ReportCostModel().build(height, grad).data, np.zeros(height.shape))


def test_step_costs_at_the_edge_and_nowhere_else():
    gen = world_generator("step", step_height=0.1)
    world = gen.build()
    edge = gen.edge_x(world.region)
    height = TrimeshHeightMapper(0.05).build(world)
    cost = ReportCostModel().build(height, gradient_map(height))
    gx, _ = cost.mesh_xy()
    reach = 0.1 / 2 + 0.2 / 2 + 2 * 0.05  # half foot window + half box + the two gradient cells
    far = np.abs(gx - edge) > reach
    assert np.all(cost.data[far] == 0.0)
    near_edge = np.abs(gx - edge) < 0.05
    assert np.all(cost.data[near_edge] > 0.5)
    assert cost.data.max() <= 1.0
    # the same along the whole edge (it spans the region's y extent)
    assert np.allclose(cost.data, cost.data[:1, :])


def test_obstacle_box_edges_cost_most():
    height, grad = terrain_maps("obstacle")
    cost = ReportCostModel().build(height, grad)
    gen = world_generator("obstacle")
    x0, y0, x1, y1 = gen.footprints()["box_a"]
    ym = (y0 + y1) / 2
    for x in (x0, x1):
        assert float(cost.value_at(x, ym)) > 0.3
    assert float(cost.value_at((x0 + x1) / 2, ym)) == 0.0  # the middle of the top is flat
    assert float(cost.value_at(1.5, 3.0)) == 0.0  # open floor at the start
    # the low platform's edge costs too (a 0.08 m step at 0.05 m cells is steeper than the cut-off)
    px0, py0, px1, py1 = gen.footprints()["platform"]
    assert float(cost.value_at(px0, (py0 + py1) / 2)) > 0.1


def test_cost_is_nan_exactly_where_the_height_is_nan():
    height = GridMap.from_region((0.0, 0.0, 2.0, 1.0), 0.05, fill=0.0, name="height")
    gx, gy = height.mesh_xy()
    h = np.where(gx > 1.0, 0.05, 0.0)
    h[(gx > 0.3) & (gx < 0.6) & (gy > 0.3) & (gy < 0.6)] = np.nan
    height = height.with_data(h)
    cost = ReportCostModel().build(height, gradient_map(height))
    assert np.array_equal(np.isnan(cost.data), np.isnan(h))
    assert np.nanmax(cost.data) > 0 and np.nanmin(cost.data) >= 0


def test_step_height_heuristic_switches_on_by_its_weight():
    height, grad = terrain_maps("step", step_height=0.1)
    only = dict(slope_weight=0.0, slope_difference_weight=0.0, edge_clearance_m=0.0)
    only_step = ReportCostModel(**only, step_weight=1.0, critical_step=0.05)
    # 1 on the two columns whose window holds the edge, spread over the 5-cell box: 0.4
    assert only_step.build(height, grad).data.max() == pytest.approx(0.4)
    below = ReportCostModel(**only, step_weight=1.0, critical_step=0.2)
    assert np.array_equal(below.build(height, grad).data, np.zeros(height.shape))
    off = ReportCostModel(**only, step_weight=0.0)
    assert np.array_equal(off.build(height, grad).data, np.zeros(height.shape))
    parts = ReportCostModel().heuristics(height, grad)
    assert parts["step"].max() == pytest.approx(0.05)  # range 0.1 minus critical 0.05


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"foot_width": 0.0}, "costmap.foot_width"),
        ({"box_size": -0.2}, "costmap.box_size"),
        ({"slope_weight": -1.0}, "costmap.slope_weight"),
        ({"max_slope_deg": 50.0, "edge_slope_deg": 40.0}, "costmap.edge_slope_deg"),
        ({"a": float("nan")}, "costmap.a"),
        ({"b": "big"}, "costmap.b"),
        ({"edge_step_m": 0.0}, "costmap.edge_step_m"),
        ({"edge_clearance_m": -0.1}, "costmap.edge_clearance_m"),
    ],
)
def test_bad_cost_parameters_name_the_key(kwargs, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        ReportCostModel(**kwargs)


def test_cells_near_a_block_face_cost_1_and_the_rest_is_the_reports():
    """A 0.1 m step at x = 2.01 m (between the cells at 2.00 and 2.02): every cell whose
    centre is closer than edge_clearance_m = 0.06 m to the face costs 1 (x 1.96 .. 2.06),
    the cells further out keep the report's cost, and the scatter list has no foothold
    there; edge_clearance_m=0 is the report's cost map exactly."""
    from quadnav.maps.scatter import build_scatter

    height = GridMap.from_region((0.0, 0.0, 4.0, 1.0), 0.02, name="height")
    gx, _ = height.mesh_xy()
    height = height.with_data(np.where(gx > 2.01, 0.1, 0.0))
    grad = gradient_map(height)
    cost = ReportCostModel().build(height, grad).data
    report = ReportCostModel(edge_clearance_m=0.0).build(height, grad).data
    face = np.abs(gx - 2.01)
    assert np.all(cost[face < 0.06 - 1e-9] == 1.0)
    assert np.array_equal(cost[face > 0.06 + 1e-9], report[face > 0.06 + 1e-9])
    assert report[face < 0.02].max() < 0.9  # the report's cost let a foot stand 1 cm from it
    scatter = build_scatter(height, height.with_data(cost, name="cost"), 0.1, 0.9)
    assert np.abs(scatter.xy[:, 0] - 2.01).min() >= 0.06
