"""Known answers for the shared state cost / validity test (report Algorithm 2 + additions)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from body_worlds import BASE, box_world, field, make_maps

from quadnav.errors import ConfigError
from quadnav.maps.lattice_sampler import LatticeSampler
from quadnav.planning.body.astar import AStarBodyPlanner
from quadnav.planning.body.traversability import Traversability, path_cost


def test_foot_cost_is_the_sum_under_the_four_rotated_feet():
    x, y = field()
    maps = make_maps(np.zeros_like(x), 0.01 * x + 0.02 * y, (0.0, 0.0, 10.0, 6.0), 0.05)
    trav = Traversability(maps, BASE, cost_threshold=1.0)
    # a linear cost field: the four feet's sum is 4 * the value at the torso, whatever the yaw
    for yaw in (0.0, 0.3, math.pi / 2, -2.0):
        assert trav.cost_one(5.0, 3.0, yaw) == pytest.approx(4 * (0.05 + 0.06))
    fx, fy = trav.feet(5.0, 3.0, math.pi / 2)
    np.testing.assert_allclose(
        np.column_stack([fx, fy]), [[4.39, 3.67], [5.61, 3.67], [5.61, 2.33], [4.39, 2.33]]
    )


def test_untraversable_states():
    maps = box_world([(5.0, 3.0, 0.3, 0.3)])
    trav = Traversability(maps, BASE, cost_threshold=0.9, max_height_spread_m=0.3)
    assert trav.cost_one(2.0, 3.0, 0.0) == 0.0
    assert math.isinf(trav.cost_one(5.0 - 0.67, 3.0 - 0.61, 0.0))  # one foot on the box top
    assert math.isinf(trav.cost_one(0.3, 3.0, 0.0))  # feet outside the map
    assert trav.cost_one(5.0, 3.0, 0.0) == 0.0  # the box fits between the feet ...
    clear = Traversability(maps, BASE, max_height_spread_m=0.3, body_clearance_m=0.3)
    assert math.isinf(clear.cost_one(5.0, 3.0, 0.0))  # ... but not under the torso
    nan_cost = maps.cost.data.copy()
    nan_cost[:, :40] = np.nan
    nan_maps = make_maps(maps.height.data, nan_cost, (0.0, 0.0, 10.0, 6.0), 0.05)
    assert math.isinf(Traversability(nan_maps, BASE).cost_one(2.0, 3.0, 0.0))
    high = make_maps(maps.height.data, np.full_like(nan_cost, 0.95), (0.0, 0.0, 10.0, 6.0), 0.05)
    assert math.isinf(Traversability(high, BASE, cost_threshold=0.9).cost_one(2.0, 3.0, 0.0))


# every height rule on at once (the relief rules of the defaults and the old spread rule)
RELIEF = dict(max_height_spread_m=0.5, max_leg_offset_m=0.15, w_side_slope=2.0, w_roughness=1.0)


def test_three_forms_agree():
    rng = np.random.default_rng(1)
    x, y = field()
    h = np.where(rng.random(x.shape) < 0.02, 0.8, 0.0) + 0.2 * np.sin(1.3 * x) * np.cos(0.7 * y)
    c = rng.random(x.shape)
    c[rng.random(x.shape) < 0.01] = np.nan
    maps = make_maps(h, c, (0.0, 0.0, 10.0, 6.0), 0.05)
    trav = Traversability(maps, BASE, cost_threshold=0.95, body_clearance_m=0.3, **RELIEF)
    xs, ys = np.linspace(-0.5, 10.5, 23), np.linspace(-0.2, 6.2, 17)
    yaws = np.linspace(-3.0, 3.0, 5)
    grid = trav.cost_grid(xs, ys, yaws)
    k, j, i = np.meshgrid(yaws, ys, xs, indexing="ij")
    vec = trav.cost(i, j, k)
    one = np.array(
        [trav.cost_one(a, b, t) for a, b, t in zip(i.ravel(), j.ravel(), k.ravel(), strict=True)]
    )
    np.testing.assert_allclose(grid, vec)
    np.testing.assert_allclose(one.reshape(vec.shape), vec)
    assert 0 < np.isinf(vec).mean() < 1


@pytest.mark.parametrize("offset", [0.0, 0.1])  # symmetric: yaws a half turn apart share
def test_strided_cost_grid_equals_cost(offset):
    """A lattice whose steps are whole map cells takes the strided path (LatticeSampler);
    it must give ``cost`` on the meshgrid, off-map feet, NaN cells and height rules included,
    whether the footprint is symmetric (half the yaws computed) or not."""
    rng = np.random.default_rng(2)
    x, y = field()
    h = np.where(rng.random(x.shape) < 0.02, 0.8, 0.0) + 0.2 * np.sin(1.3 * x) * np.cos(0.7 * y)
    c = rng.random(x.shape)
    c[rng.random(x.shape) < 0.01] = np.nan
    maps = make_maps(h, c, (0.0, 0.0, 10.0, 6.0), 0.05)
    base = BASE + [offset, 0.0]
    trav = Traversability(maps, base, cost_threshold=0.95, body_clearance_m=0.3, **RELIEF)
    assert trav.yaw_symmetry(16) == (2 if offset == 0.0 else 1)
    xs, ys = -0.2 + 0.013 + 0.1 * np.arange(105), -0.2 + 0.031 + 0.1 * np.arange(65)
    yaws = np.radians(22.5) * np.arange(16) + 0.1
    assert LatticeSampler.fits(maps.cost, xs, ys)
    grid = trav.cost_grid(xs, ys, yaws)
    k, j, i = np.meshgrid(yaws, ys, xs, indexing="ij")
    vec = trav.cost(i, j, k)
    np.testing.assert_array_equal(np.isinf(grid), np.isinf(vec))
    np.testing.assert_allclose(grid[np.isfinite(vec)], vec[np.isfinite(vec)], rtol=1e-12)
    assert 0.05 < np.isinf(vec).mean() < 0.95


def test_footprint_region_is_where_feet_can_all_be_on_the_map():
    x, _ = field()
    maps = make_maps(np.zeros_like(x), np.zeros_like(x), (0.0, 0.0, 10.0, 6.0), 0.05)
    trav = Traversability(maps, BASE)
    yaws = np.radians(22.5) * np.arange(16)
    region = trav.footprint_region((0.0, 0.0, 10.0, 6.0), yaws)
    # the narrowest extent over yaws: 0.61 m (turned 90 degrees), less half a cell of margin
    np.testing.assert_allclose(region, (0.585, 0.585, 9.415, 5.415), atol=1e-6)
    xs, ys = np.linspace(-0.5, 10.5, 221), np.linspace(-0.5, 6.5, 141)
    grid = trav.cost_grid(xs, ys, yaws)
    k, j, i = np.nonzero(np.isfinite(grid))
    assert xs[i].min() >= region[0] and xs[i].max() <= region[2]
    assert ys[j].min() >= region[1] and ys[j].max() <= region[3]
    assert xs[i].min() < region[0] + 0.06 and ys[j].max() > region[3] - 0.06  # and tight


def test_path_cost_counts_entered_states_and_move_lengths():
    x, _ = field()
    maps = make_maps(np.zeros_like(x), np.full_like(x, 0.1), (0.0, 0.0, 10.0, 6.0), 0.05)
    trav = Traversability(maps, BASE)
    poses = np.array([[2.0, 3.0, 0.0], [2.1, 3.0, 0.0], [2.1, 3.1, 0.5]])
    expected = 2 * (4 * 0.1) + 0.1 + math.sqrt(0.01 + 0.25)
    assert path_cost(trav, poses) == pytest.approx(expected)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("dx", -1),
        ("dy", 0),
        ("dyaw_deg", 25.0),
        ("w_h", -1),
        ("goal_threshold", 0),
        ("heuristic", "nope"),
    ],
)
def test_bad_parameters_name_the_key(key, value):
    with pytest.raises(ConfigError, match=f"planner.body.{key}="):
        AStarBodyPlanner(**{key: value})


def ramp_maps(slope_deg: float, rise_yaw_deg: float, region=(0.0, 0.0, 5.0, 4.0)):
    """A plane rising at ``slope_deg`` towards ``rise_yaw_deg``, with the report's cost model."""
    from quadnav.maps.report_cost import ReportCostModel
    from quadnav.maps.terrain import terrain_maps

    x, y = field(region, 0.02)
    a = math.radians(rise_yaw_deg)
    h = math.tan(math.radians(slope_deg)) * (x * math.cos(a) + y * math.sin(a))
    height = make_maps(h, np.zeros_like(x), region, 0.02).height
    return terrain_maps(height, ReportCostModel())


@pytest.mark.parametrize("rise_deg", [0.0, 30.0, 90.0])
@pytest.mark.parametrize("start_yaw_deg", [0.0, 30.0])
def test_a_15_degree_ramp_start_is_accepted_at_any_yaw(rise_deg, start_yaw_deg):
    """The feet of a start on a 15 degree ramp spread 0.33-0.48 m: the old absolute rule
    (max_height_spread_m=0.3) refused it; the feet's plane is only tilted, so the relative
    rules accept it, the torso follows the tilt and no limb is off its nominal height."""
    maps = ramp_maps(15.0, rise_deg)
    start, goal = (1.2, 2.0, math.radians(start_yaw_deg)), (3.8, 2.0, 0.0)
    old = Traversability(maps, BASE, max_height_spread_m=0.3)
    assert math.isinf(old.cost_one(*start))
    planner = AStarBodyPlanner()  # the defaults: conf/planner/body/astar.yaml
    trav = planner.cfg.traversability(maps, BASE)
    assert math.isfinite(trav.cost_one(*start)) and math.isfinite(trav.cost_one(*goal))
    path = planner.plan(maps, (0.0, 0.0, 5.0, 4.0), BASE, start, goal)
    np.testing.assert_allclose(path.poses[0], start, atol=1e-9)
    np.testing.assert_allclose(path.poses[-1], goal, atol=1e-9)


def test_the_side_slope_costs_and_the_climb_does_not():
    """On a plane rising along +y, heading across it (yaw 0) pays w_side_slope * tan^2(15);
    heading up it (yaw 90) pays nothing: the plane's roll across the heading is 0."""
    maps = ramp_maps(15.0, 90.0)
    trav = Traversability(maps, BASE, max_leg_offset_m=0.15, w_side_slope=2.0)
    across = trav.cost_one(2.5, 2.01, 0.0)  # (feet on cell centres: exact heights)
    up = trav.cost_one(2.5, 2.01, math.pi / 2)
    assert across == pytest.approx(2.0 * math.tan(math.radians(15.0)) ** 2, rel=1e-6)
    assert up == pytest.approx(0.0, abs=1e-3)


def test_the_reach_test_refuses_feet_on_a_tall_box_and_accepts_a_step():
    """One foot on a 0.8 m box twists the feet's plane by 0.2 m; the front feet on it tilt
    it 31 degrees, 16 more than the torso follows: a limb would be > 0.15 m off its nominal
    height. Two feet on a 0.3 m step tilt it 12.6 degrees: the torso follows, no offset."""
    maps = box_world([(5.0, 3.0, 0.3, 0.3)])
    trav = Traversability(maps, BASE, max_leg_offset_m=0.15)
    assert trav.cost_one(2.0, 3.0, 0.0) == 0.0
    assert math.isinf(trav.cost_one(5.0 - 0.67, 3.0 - 0.61, 0.0))  # one foot on the box
    wide = box_world([(6.0, 3.0, 0.5, 1.5)])  # x 5.5..6.5: the front feet on it
    assert math.isinf(Traversability(wide, BASE, max_leg_offset_m=0.15).cost_one(5.0, 3.0, 0.0))
    x, y = field()
    step = make_maps(np.where(x > 5.3, 0.3, 0.0), np.zeros_like(x), (0.0, 0.0, 10.0, 6.0), 0.05)
    assert Traversability(step, BASE, max_leg_offset_m=0.15).cost_one(5.0, 3.0, 0.0) == 0.0
    assert "off its nominal height" in trav.why_untraversable(5.0 - 0.67, 3.0 - 0.61, 0.0)
