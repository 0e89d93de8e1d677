"""Known answers of the body planners' state cost on rough terrain with every rule on: the
scalar path (``cost_one``, OMPL's) and both lattice paths equal ``cost``; feet exactly on a
map's edge; each reason ``why_untraversable`` gives (issue 19's traversability survivors)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest
from body_worlds import BASE, make_maps

from quadnav.errors import StageFailure
from quadnav.maps.grid_map import GridMap
from quadnav.planning.body.base import BODY_REJECTIONS
from quadnav.planning.body.traversability import Traversability, path_cost

REGION = (0.0, 0.0, 5.0, 4.0)
RULES = {
    "cost_threshold": 0.9,
    "max_height_spread_m": 0.35,
    "body_clearance_m": 0.25,
    "max_leg_offset_m": 0.1,
    "w_side_slope": 2.0,
    "w_roughness": 1.0,
}


def _rough(resolution=0.05, seed=3):
    """Bumps up to ~0.35 m high, cost in [0, 1), a patch of unknown cost, one over the cost
    threshold and one of unknown height."""
    grid = GridMap.from_region(REGION, resolution)
    x, y = grid.mesh_xy()
    rng = np.random.default_rng(seed)
    h = np.zeros_like(x)
    for cx, cy, r, a in zip(
        *(rng.uniform(lo, hi, 12) for lo, hi in [(0, 5), (0, 4), (0.2, 0.8), (-0.2, 0.35)]),
        strict=True,
    ):
        h += a * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * r * r))
    cost = rng.uniform(0.0, 1.0, x.shape) ** 2
    cost[(np.abs(x - 1.2) < 0.15) & (np.abs(y - 1.0) < 0.15)] = np.nan
    cost[(np.abs(x - 2.5) < 0.4) & (np.abs(y - 3.2) < 0.4)] = 0.95  # over the threshold
    h[(np.abs(x - 3.8) < 0.1) & (np.abs(y - 2.9) < 0.1)] = np.nan
    return make_maps(h, cost, REGION, resolution)


@pytest.fixture(scope="module")
def rough_trav():
    return Traversability(_rough(), BASE, foot_slack_m=0.1, **RULES)


def _same(a, b):
    a, b = np.asarray(a), np.asarray(b)
    np.testing.assert_array_equal(np.isinf(a), np.isinf(b))
    np.testing.assert_allclose(a[np.isfinite(a)], b[np.isfinite(b)], rtol=1e-9, atol=1e-12)


def test_every_rule_refuses_some_states_and_the_scalar_path_agrees(rough_trav):
    rng = np.random.default_rng(11)
    n = 600
    x, y = rng.uniform(0.5, 4.5, n), rng.uniform(0.5, 3.5, n)
    yaw = rng.uniform(-math.pi, math.pi, n)
    vec = rough_trav.cost(x, y, yaw)
    counts = dict.fromkeys(BODY_REJECTIONS, 0)
    one = [rough_trav.cost_one(*s, counts=counts) for s in zip(x, y, yaw, strict=True)]
    _same(one, vec)
    assert 50 < np.isfinite(vec).sum() < n - 50
    # the reasons the scalar path counts are the vectorised ranking's
    assert counts == rough_trav.count_reasons(x, y, yaw, dict.fromkeys(BODY_REJECTIONS, 0))
    for rule in ("region", "unknown", "cost", "height_spread", "reach", "body_clearance"):
        assert counts[rule] > 0, (rule, counts)


@pytest.mark.parametrize("strided", [True, False])
def test_the_lattice_costs_are_cost_on_the_meshgrid(rough_trav, strided):
    """Whole-cell steps (strided views) and steps of no whole cells (index sums): the same
    costs as ``cost`` state by state, every rule on, at yaws that are no full turn."""
    if strided:
        xs, ys = np.arange(0.3, 4.8, 0.1), np.arange(0.2, 3.9, 0.15)
    else:
        xs, ys = np.arange(0.313, 4.8, 0.07), np.arange(0.21, 3.9, 0.083)
    yaws = np.array([0.0, 0.4, 1.9, -2.5])
    grid = rough_trav.cost_grid(xs, ys, yaws)
    assert grid.shape == (4, len(ys), len(xs))
    k, j, i = np.meshgrid(np.arange(4), np.arange(len(ys)), np.arange(len(xs)), indexing="ij")
    _same(grid, rough_trav.cost(xs[i], ys[j], yaws[k]))
    assert 0.1 < np.isfinite(grid).mean() < 0.9


SQUARE = np.array([[0.5, 0.5], [0.5, -0.5], [-0.5, -0.5], [-0.5, 0.5]])  # exact in binary


def _edge_world(edge_cost: float):
    """A 3 x 3 m flat world of 0.25 m cells whose outermost ring of cells costs
    ``edge_cost`` (the rest 0.1): the map reaches 0.125 m beyond its outer cell centres."""
    grid = GridMap.from_region((0.0, 0.0, 3.0, 3.0), 0.25)
    x, y = grid.mesh_xy()
    cost = np.where((x == 0) | (x == 3) | (y == 0) | (y == 3), edge_cost, 0.1)
    return make_maps(np.zeros_like(x), cost, (0.0, 0.0, 3.0, 3.0), 0.25)


# states with two feet exactly on one edge of the map (-0.125 or 3.125), yaw 0
EDGE_STATES = [(0.375, 1.5), (2.625, 1.5), (1.5, 0.375), (1.5, 2.625)]


@pytest.mark.parametrize(("x", "y"), EDGE_STATES)
def test_feet_exactly_on_the_maps_edge_are_on_it(x, y):
    trav = Traversability(_edge_world(0.3), SQUARE, max_height_spread_m=0.3)
    assert trav.cost_one(x, y, 0.0) == pytest.approx(2 * 0.3 + 2 * 0.1, abs=1e-12)
    assert float(trav.cost(x, y, 0.0)) == pytest.approx(0.8, abs=1e-12)
    # a hair further out: off the map
    dx, dy = (np.sign(x - 1.5) * 1e-9, np.sign(y - 1.5) * 1e-9)
    assert trav.cost_one(x + dx, y + dy, 0.0) == math.inf
    counts = dict.fromkeys(BODY_REJECTIONS, 0)
    trav.cost_one(x + dx, y + dy, 0.0, counts=counts)
    assert counts["region"] == 1


@pytest.mark.parametrize(("x", "y"), EDGE_STATES)
def test_a_costly_foot_exactly_on_the_edge_is_refused_for_its_cost(x, y):
    trav = Traversability(_edge_world(0.95), SQUARE, max_height_spread_m=0.3)
    counts = dict.fromkeys(BODY_REJECTIONS, 0)
    assert trav.cost_one(x, y, 0.0, counts=counts) == math.inf
    assert counts["cost"] == 1 and sum(counts.values()) == 1


def _flat(region=REGION, resolution=0.05):
    """Cell centres' x and y, and zero height and cost."""
    grid = GridMap.from_region(region, resolution)
    x, y = grid.mesh_xy()
    return x, y, np.zeros_like(x), np.zeros_like(x)


def _under_foot(x, y, foot, r=0.06):
    """Cells within ``r`` of ``foot``'s position for the torso at (2.5, 2.0), yaw 0."""
    fx, fy = 2.5 + BASE[foot, 0], 2.0 + BASE[foot, 1]
    return (np.abs(x - fx) <= r) & (np.abs(y - fy) <= r)


def _why(height, cost, resolution=0.05, **rules):
    trav = Traversability(make_maps(height, cost, REGION, resolution), BASE, **rules)
    return trav.why_untraversable(2.5, 2.0, 0.0), trav


def test_why_a_state_is_untraversable():
    x, y, h, c = _flat()
    assert (
        Traversability(make_maps(h, c, REGION, 0.05), BASE).why_untraversable(0.2, 2.0, 0.0)
        == "a foot is outside the map"
    )
    c1 = np.where(_under_foot(x, y, 0), np.nan, c)
    assert _why(h, c1)[0] == "a foot is over unknown terrain (NaN cost)"
    c1 = np.where(_under_foot(x, y, 1), 0.95, c)
    assert _why(h, c1)[0] == "a foot's cost 0.95 exceeds cost_threshold=0.9"
    c1 = np.where(_under_foot(x, y, 1), 0.9, c)  # at the threshold: allowed
    why, trav = _why(h, c1)
    assert why == "traversable" and math.isfinite(float(trav.cost(2.5, 2.0, 0.0)))
    h1 = np.where(_under_foot(x, y, 2), np.nan, h)
    assert _why(h1, c)[0] == "a foot is over unknown height"
    h1 = np.where(_under_foot(x, y, 3), 0.4, h)
    why, trav = _why(h1, c, max_height_spread_m=0.3)
    assert why == "the feet's heights spread 0.4 m > max_height_spread_m=0.3"
    assert float(trav.cost(2.5, 2.0, 0.0)) == math.inf
    bump = (np.abs(x - 2.5) < 0.1) & (np.abs(y - 2.0) < 0.1)  # under the torso's centre
    why, trav = _why(np.where(bump, 0.3, h), c, body_clearance_m=0.25)
    assert why == (
        "the ground under the torso rises more than body_clearance_m=0.25 above the feet's plane"
    )
    assert float(trav.cost(2.5, 2.0, 0.0)) == math.inf


def test_why_a_limb_cannot_reach_on_a_tilted_plane():
    """A plane rising 0.35 m per m in x and in y (26 deg): the torso tilts 15 deg towards it
    and the limbs take up the rest, 0.5 (1 - tan 15 / tilt) (max - min) of the feet's
    heights along the rise; the reason states that need, the tilt and the limit."""
    x, y, _, c = _flat(resolution=0.01)  # the feet on cell centres
    h = 0.35 * (x - 2.5) + 0.35 * (y - 2.0)
    why, trav = _why(h, c, 0.01, max_leg_offset_m=0.15)
    feet = np.array([2.5, 2.0]) + BASE
    z = 0.35 * (feet[:, 0] - 2.5) + 0.35 * (feet[:, 1] - 2.0)  # cell centres: exact heights
    tilt = math.hypot(0.35, 0.35)
    follow = math.tan(math.radians(15.0)) / tilt
    need = 0.5 * (1 - follow) * (z.max() - z.min())
    assert need > 0.15
    assert why == (
        f"a limb would be {need:.3g} m off its nominal height at the crawl's torso height "
        f"(the feet's plane tilts {math.degrees(math.atan(tilt)):.1f} deg, the torso follows up "
        "to 15.0) > max_leg_offset_m=0.15"
    )
    assert float(trav.cost(2.5, 2.0, 0.0)) == math.inf


def test_an_invalid_start_reports_its_time_and_reason():
    _, _, h, c = _flat()
    trav = Traversability(make_maps(h, c, REGION, 0.05), BASE)
    import time

    t0 = time.perf_counter()
    with pytest.raises(StageFailure, match=re.escape("a foot is outside the map")) as info:
        trav.check_endpoints((0.2, 2.0, 0.0), (2.5, 2.0, 0.0), t0)
    assert info.value.status == "invalid_start"
    assert 0.0 <= info.value.metrics["hl_search_s"] < 60.0
    assert info.value.metrics["hl_expansions"] == 0
    assert info.value.metrics["body_rejections"]["region"] == 1


def test_the_cost_of_a_path_of_one_pose_is_zero():
    _, _, h, c = _flat()
    trav = Traversability(make_maps(h, c + 0.2, REGION, 0.05), BASE)
    assert path_cost(trav, np.array([[2.5, 2.0, 0.0]])) == 0.0
    assert path_cost(trav, np.array([[2.5, 2.0, 0.0], [2.6, 2.0, 0.0]])) == pytest.approx(
        4 * 0.2 + 0.1, rel=1e-9
    )


@pytest.mark.parametrize("rule", ["cost", "height_spread", "body_clearance"])
def test_a_torso_point_over_unknown_height_is_counted_as_unknown_first(rule):
    """``reasons`` ranks unknown before the cost and height rules; ``cost_one``, which
    refuses a foot before it looks at the torso points, counts the same."""
    x, y, h, c = _flat()
    h = np.where((np.abs(x - 2.5) < 0.06) & (np.abs(y - 2.0) < 0.06), np.nan, h)  # centre
    if rule == "cost":
        c = np.where(_under_foot(x, y, 1), 0.95, c)
    elif rule == "height_spread":
        h = np.where(_under_foot(x, y, 3), 0.4, h)
    else:  # a torso point halfway to foot 1 over a 0.3 m rise, the centre still unknown
        half = (np.abs(x - 2.5 - 0.5 * BASE[0, 0]) < 0.06) & (
            np.abs(y - 2.0 - 0.5 * BASE[0, 1]) < 0.06
        )
        h = np.where(half, 0.3, h)
    trav = Traversability(
        make_maps(h, c, REGION, 0.05), BASE, max_height_spread_m=0.3, body_clearance_m=0.25
    )
    assert BODY_REJECTIONS[int(trav.reasons(2.5, 2.0, 0.0))] == "unknown"
    counts = dict.fromkeys(BODY_REJECTIONS, 0)
    assert trav.cost_one(2.5, 2.0, 0.0, counts=counts) == math.inf
    assert counts["unknown"] == 1 and sum(counts.values()) == 1
    # with the centre known, the rule itself
    h_known = np.nan_to_num(h)
    trav = Traversability(
        make_maps(h_known, c, REGION, 0.05), BASE, max_height_spread_m=0.3, body_clearance_m=0.25
    )
    counts = dict.fromkeys(BODY_REJECTIONS, 0)
    trav.cost_one(2.5, 2.0, 0.0, counts=counts)
    assert counts[rule] == 1 and BODY_REJECTIONS[int(trav.reasons(2.5, 2.0, 0.0))] == rule


def test_the_configs_side_slope_weight_reaches_the_cost():
    """A plane rising 0.1 m per m across the heading (feet on cell centres): the default
    w_side_slope = 2 costs 2 * 0.1^2; along the heading the same plane costs nothing."""
    from quadnav.planning.body.traversability import StateCostConfig

    region = (3.0, 1.0, 7.0, 5.0)
    grid = GridMap.from_region(region, 0.01)
    x, y = grid.mesh_xy()
    maps = make_maps(0.1 * (y - 3.0), np.zeros_like(x), region, 0.01)
    trav = StateCostConfig().traversability(maps, BASE)
    assert float(trav.cost(5.0, 3.0, 0.0)) == pytest.approx(2.0 * 0.1**2, rel=1e-9)
    assert float(trav.cost(5.0, 3.0, 0.5 * math.pi)) == pytest.approx(0.0, abs=1e-12)


def test_a_foot_cost_exactly_at_the_threshold_is_allowed():
    """Feet on cell centres (0.01 m cells), one over a cell costing exactly the threshold."""
    region = (3.0, 1.0, 7.0, 5.0)
    grid = GridMap.from_region(region, 0.01)
    x, y = grid.mesh_xy()
    at_foot = (np.abs(x - 5.67) < 0.005) & (np.abs(y - 3.61) < 0.005)
    cost = np.where(at_foot, 0.9, 0.0)
    trav = Traversability(make_maps(np.zeros_like(x), cost, region, 0.01), BASE, 0.9)
    assert float(trav.cost(5.0, 3.0, 0.0)) == pytest.approx(0.9, abs=1e-12)
    assert trav.cost_one(5.0, 3.0, 0.0) == pytest.approx(0.9, abs=1e-12)
    assert trav.why_untraversable(5.0, 3.0, 0.0) == "traversable"
    trav = Traversability(make_maps(np.zeros_like(x), cost, region, 0.01), BASE, 0.89)
    assert trav.why_untraversable(5.0, 3.0, 0.0) == "a foot's cost 0.9 exceeds cost_threshold=0.89"


def test_a_map_whose_origin_is_off_its_diagonal():
    """Maps starting at (3, 1): x and y origins differ, so each lookup must use its own;
    the scalar and both lattice paths still equal ``cost``."""
    region = (3.0, 1.0, 7.0, 5.0)
    grid = GridMap.from_region(region, 0.05)
    x, y = grid.mesh_xy()
    h = 0.2 * np.sin(2.0 * x) * np.cos(1.5 * y) + 0.05 * (x - 3.0)
    cost = 0.5 + 0.4 * np.sin(3.0 * x + y)
    trav = Traversability(make_maps(h, cost, region, 0.05), BASE, **RULES)
    xs, ys = np.arange(3.713, 6.3, 0.07), np.arange(1.61, 4.4, 0.083)
    yaws = np.array([0.0, 0.7, -2.0])
    k, j, i = np.meshgrid(np.arange(3), np.arange(len(ys)), np.arange(len(xs)), indexing="ij")
    vec = trav.cost(xs[i], ys[j], yaws[k])
    _same(trav.cost_grid(xs, ys, yaws), vec)
    one = [
        trav.cost_one(a, b, c)
        for a, b, c in zip(xs[i].ravel(), ys[j].ravel(), yaws[k].ravel(), strict=True)
    ]
    _same(np.reshape(one, vec.shape), vec)
    assert 0.05 < np.isfinite(vec).mean() < 0.95


def test_a_foot_off_the_map_is_counted_as_region_without_height_rules():
    _, _, h, c = _flat()
    trav = Traversability(make_maps(h, c, REGION, 0.05), BASE)
    assert not trav.needs_height
    counts = dict.fromkeys(BODY_REJECTIONS, 0)
    assert trav.cost_one(0.2, 2.0, 0.0, counts=counts) == math.inf
    assert counts["region"] == 1 and sum(counts.values()) == 1
