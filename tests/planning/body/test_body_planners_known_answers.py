"""Known answers of the body planners' plumbing: the A* lattice's axes, ids and nearest
state; what a failed plan reports; OMPL's interpolated path, its cost and its times
(issue 19's astar and ompl_planner survivors)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from body_worlds import BASE, GOAL, REGION, START

from quadnav.errors import StageFailure
from quadnav.planning.body.astar import AStarBodyPlanner, Lattice
from quadnav.planning.body.ompl_planner import OmplBodyPlanner, OmplBodyPlannerConfig
from quadnav.planning.body.traversability import path_cost


@pytest.fixture
def lattice():
    # x: 2 steps of 0.5 each side of 1.0 in [0, 2], y: 2 below and 1 above 2.0 in [0, 3],
    # each with one border state more
    return Lattice.around((1.0, 2.0, 0.3), (0.0, 0.0, 2.0, 3.0), 0.5, 1.0, 4)


def test_the_lattice_axes_reach_one_state_past_the_region(lattice):
    np.testing.assert_allclose(lattice.xs, [-0.5, 0.0, 0.5, 1.0, 1.5, 2.0, 2.5], atol=1e-12)
    np.testing.assert_allclose(lattice.ys, [-1.0, 0.0, 1.0, 2.0, 3.0, 4.0], atol=1e-12)
    np.testing.assert_allclose(lattice.yaws, 0.3 + 0.5 * np.pi * np.arange(4), atol=1e-12)
    assert lattice.shape == (4, 6, 7) and lattice.size == 168


def test_lattice_ids_are_yaw_major(lattice):
    assert int(lattice.ids(2, 3, 1)) == (1 * 6 + 3) * 7 + 2 == 65
    assert [int(v) for v in lattice.ijk(65)] == [2, 3, 1]
    np.testing.assert_allclose(lattice.poses([65]), [[0.5, 2.0, 0.3 + 0.5 * np.pi]], atol=1e-12)
    ids = lattice.ids(*np.meshgrid(np.arange(7), np.arange(6), np.arange(4), indexing="ij"))
    assert sorted(ids.ravel().tolist()) == list(range(168))


def test_the_nearest_lattice_state(lattice):
    assert lattice.index_of((1.2, 2.4, 0.3)) == lattice.ids(3, 3, 0)  # (1.0, 2.0)
    assert lattice.index_of((9.0, 9.0, 0.3)) == lattice.ids(6, 5, 0)  # clipped: the far corner
    assert lattice.index_of((-9.0, -9.0, 0.3)) == lattice.ids(0, 0, 0)
    assert lattice.index_of((1.0, 2.0, 0.3 + math.pi)) == lattice.ids(3, 3, 2)
    assert lattice.index_of((1.0, 2.0, 0.3 - 0.5 * math.pi + 0.2)) == lattice.ids(3, 3, 3)
    assert lattice.index_of((1.0, 2.0, 0.3 + 0.5 * math.pi - 0.7)) == lattice.ids(3, 3, 1)


def test_no_lattice_state_at_the_goal_is_reported_before_searching(flat_maps):
    planner = AStarBodyPlanner(goal_threshold=1e-6)
    with pytest.raises(StageFailure, match="no lattice state lies within goal_threshold") as info:
        planner.plan(flat_maps, REGION, BASE, START, (GOAL[0] + 0.05, GOAL[1], 0.0))
    assert info.value.status == "no_body_path"
    assert info.value.metrics["hl_expansions"] == 0
    assert 0.0 <= info.value.metrics["hl_search_s"] < 60.0


def test_ompl_interpolates_a_straight_route_every_reference_step(flat_maps):
    """On flat ground the simplified route is the 7 m straight line, interpolated every
    0.1 m: 71 poses 0.1 m apart; its cost is the A* cost of those poses, with the metric."""
    planner = OmplBodyPlanner(seed=1, w_x=2.0, w_yaw=0.5)
    path = planner.plan(flat_maps, REGION, BASE, START, GOAL)
    assert len(path.poses) == 71
    np.testing.assert_allclose(np.linalg.norm(np.diff(path.poses[:, :2], axis=0), axis=1), 0.1)
    trav = OmplBodyPlannerConfig().traversability(flat_maps, BASE)
    assert path.cost == pytest.approx(
        path_cost(trav, path.poses, 1.0, 1.0, (2.0, 1.0, 0.5)), rel=1e-12
    )
    assert path.cost == pytest.approx(math.sqrt(2.0) * 7.0, rel=1e-9)  # flat: no foot cost
    assert 0.0 < path.search_s < 60.0
    assert path.expansions > 0


def test_ompl_failure_reports_its_time(walled_maps):
    with pytest.raises(StageFailure) as info:
        OmplBodyPlanner(time_limit_s=0.2).plan(
            walled_maps, (0.0, 0.0, 4.0, 4.0), BASE, (1.0, 2.0, 0.0), (3.0, 2.0, 0.0)
        )
    assert 0.2 <= info.value.metrics["hl_search_s"] < 60.0
    assert info.value.metrics["hl_expansions"] > 0


def test_a_move_that_turns_crabs_against_its_halfway_heading():
    """A 0.1 m step forwards while turning 22.5 degrees: its heading halfway is 11.25
    degrees, so it pays w_crab * 0.1 * sin^2(11.25 deg) on top of its metric length and
    w_turn per radian turned."""
    from quadnav.planning.body.astar import MOVES

    planner = AStarBodyPlanner(w_crab=2.0, w_turn=5.0)
    lat = Lattice.around(START, REGION, 0.1, 0.1, 16)
    cost = planner._plane_move_costs(lat)
    turn = math.radians(22.5)
    for dk in (1, -1):
        m = MOVES.tolist().index([1, 0, dk])
        expected = math.hypot(0.1, turn) + 2.0 * 0.1 * math.sin(turn / 2) ** 2 + 5.0 * turn
        assert cost[0, m] == pytest.approx(expected, rel=1e-12)


def test_a_spent_time_budget_is_no_body_path(obstacle_maps):
    with pytest.raises(StageFailure, match=r"time_budget_s=1e-09 ran out") as info:
        AStarBodyPlanner(time_budget_s=1e-9).plan(obstacle_maps, REGION, BASE, START, GOAL)
    assert info.value.status == "no_body_path"
    assert info.value.metrics["hl_expansions"] == 0
    assert info.value.metrics["body_rejections"]["budget"] == 1


def test_terrain_beyond_the_goal_the_search_never_meets_is_not_counted():
    """Unknown terrain from x = 9.4 m: goal states (within 0.25 of (8.5, 3)) have neighbours
    over it, but the search stops at the first goal state it pops and never expands one, so
    nothing is turned down: every count is 0, as on flat ground."""
    from body_worlds import field, make_maps

    from quadnav.planning.body.base import BODY_REJECTIONS

    x, _ = field()
    cost = np.where(x >= 9.4, np.nan, 0.0)
    maps = make_maps(np.zeros_like(x), cost, REGION, 0.05)
    planner = AStarBodyPlanner(heuristic="report")
    path = planner.plan(maps, REGION, BASE, START, GOAL)
    assert path.rejections == dict.fromkeys(BODY_REJECTIONS, 0)
    trav = planner.cfg.traversability(maps, BASE)
    assert not np.isfinite(trav.cost(8.8, 3.0, 0.0))  # a goal state's neighbour: refused
    assert np.isfinite(trav.cost(8.7, 3.0, 0.0))


def _exact_bound(planner, maps):
    cfg = planner.cfg
    trav = cfg.traversability(maps, BASE)
    lat = Lattice.around(START, REGION, cfg.dx, cfg.dy, cfg.n_yaw)
    foot = trav.cost_grid(lat.xs, lat.ys, lat.yaws)
    foot[:, [0, -1], :] = foot[:, :, [0, -1]] = np.inf
    entry = np.where(np.isfinite(foot), cfg.w_g * foot, np.inf).ravel()
    return lat, planner._lattice_bound(lat, entry, planner._goal_error(lat, GOAL))


def test_the_exact_bound_is_the_cost_to_go_on_a_cost_field():
    """On a floor whose cost varies (so a move's cost depends on its direction: entering the
    dearer state costs more), the exact bound at the start is the optimal plan's cost, which
    the admissible report heuristic finds too."""
    from body_worlds import field, make_maps

    x, y = field()
    cost = 0.2 + 0.15 * np.sin(1.3 * x) * np.cos(0.9 * y) + 0.05 * x
    maps = make_maps(np.zeros_like(x), cost, REGION, 0.05)
    kw = {"goal_threshold": 1e-6}
    planner = AStarBodyPlanner(heuristic="lattice", **kw)
    path = planner.plan(maps, REGION, BASE, START, GOAL)
    report = AStarBodyPlanner(heuristic="report", **kw).plan(maps, REGION, BASE, START, GOAL)
    assert path.cost == pytest.approx(report.cost, rel=1e-9)
    lat, bound = _exact_bound(planner, maps)
    assert bound[lat.index_of(START)] == pytest.approx(path.cost, abs=1e-6)


def test_the_exact_bound_with_free_moves_on_free_ground():
    """step_weight, w_crab and w_turn 0 on a cost-free floor: every edge of the bound's
    graph costs 0 (kept by its floor), so every state reaches the goal at cost 0."""
    from body_worlds import field, make_maps

    x, _ = field()
    maps = make_maps(np.zeros_like(x), np.zeros_like(x), REGION, 0.05)
    planner = AStarBodyPlanner(
        heuristic="lattice", step_weight=0.0, w_crab=0.0, w_turn=0.0, goal_threshold=1e-6
    )
    lat, bound = _exact_bound(planner, maps)
    inside = np.isfinite(bound)
    assert inside.mean() > 0.5
    np.testing.assert_allclose(bound[inside], 0.0, atol=1e-6)
    path = planner.plan(maps, REGION, BASE, START, GOAL)
    assert path.cost == pytest.approx(0.0, abs=1e-9)
