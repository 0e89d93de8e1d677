"""The report's A* body planner: straight on flat ground, around obstacles, optimal, bounded."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest
from body_worlds import BASE, GOAL, REGION, START, feet_heights, field, make_maps, real_world_maps
from omegaconf import OmegaConf

from quadnav.app.config import build
from quadnav.errors import ConfigError, StageFailure
from quadnav.paths import CONF_DIR
from quadnav.planning.body.astar import AStarBodyPlanner, Lattice
from quadnav.planning.body.base import BodyPlanner
from quadnav.planning.body.traversability import Traversability


def assert_straight(path, start, goal, step=0.1):
    p = path.poses
    a, b = np.asarray(start[:2]), np.asarray(goal[:2])
    d = (b - a) / np.linalg.norm(b - a)
    off = np.abs((p[:, 0] - a[0]) * d[1] - (p[:, 1] - a[1]) * d[0])
    assert off.max() <= step + 1e-9
    assert path.length_m == pytest.approx(np.linalg.norm(b - a), rel=0.02)
    np.testing.assert_allclose(p[0], start, atol=1e-9)
    np.testing.assert_allclose(p[-1], goal, atol=1e-9)


def test_default_option_file_builds():
    root = OmegaConf.create(
        {"seed": 0, "body": OmegaConf.load(CONF_DIR / "planner/body/astar.yaml")}
    )
    planner = build(root.body, BodyPlanner, "planner/body")
    assert isinstance(planner, AStarBodyPlanner)
    assert planner.cfg.dyaw_deg == 22.5 and planner.cfg.w_g == 1.0 and planner.cfg.w_h == 1.0
    assert planner.cfg.heuristic == "auto"
    root.body.dxx = 0.1  # a typo is an error naming the group
    with pytest.raises(ConfigError, match="planner/body"):
        build(root.body, BodyPlanner, "planner/body")


HEURISTICS = ["report", "terrain", "lattice", "auto"]


@pytest.mark.parametrize("heuristic", HEURISTICS)
def test_flat_world_path_is_straight(flat_maps, heuristic):
    path = AStarBodyPlanner(heuristic=heuristic).plan(flat_maps, REGION, BASE, START, GOAL)
    assert_straight(path, START, GOAL)
    assert path.cost == pytest.approx(7.0)  # zero foot cost: the cost is the length
    assert path.expansions <= 100  # the heuristic is exact on flat ground


def test_flat_world_goal_off_the_lattice_and_turned(flat_maps):
    goal = (8.53, 3.04, 0.1)
    path = AStarBodyPlanner().plan(flat_maps, REGION, BASE, START, goal)
    assert_straight(path, START, goal)
    np.testing.assert_allclose(path.poses[-1], goal)


@pytest.mark.parametrize("heuristic", HEURISTICS)
def test_obstacle_world_goes_around(obstacle_maps, heuristic):
    path = AStarBodyPlanner(heuristic=heuristic).plan(obstacle_maps, REGION, BASE, START, GOAL)
    assert np.all(feet_heights(obstacle_maps, path.poses) < 0.2)  # no foot on the box
    x, y = path.poses[:, 0], path.poses[:, 1]
    assert not np.any((np.abs(x - 4.0) < 0.75) & (np.abs(y - 2.6) < 0.75))  # torso not over it
    assert path.length_m > 7.2  # a detour
    assert np.isfinite(path.cost)


def test_walled_goal_is_no_body_path(walled_maps):
    region = (0.0, 0.0, 4.5, 4.0)
    start, goal = (1.0, 2.0, 0.0), (3.0, 2.0, 0.0)
    for heuristic in HEURISTICS:
        began = time.perf_counter()
        with pytest.raises(StageFailure) as info:
            AStarBodyPlanner(heuristic=heuristic).plan(walled_maps, region, BASE, start, goal)
        elapsed = time.perf_counter() - began
        assert info.value.status == "no_body_path"
        assert "cut off" in info.value.message
        # the failed search's own time, in seconds: inside the call's
        assert 0 < info.value.metrics["hl_search_s"] <= elapsed
    # the budgets end a search that could go on
    with pytest.raises(StageFailure, match="max_expansions=50") as info:
        AStarBodyPlanner(heuristic="report", max_expansions=50).plan(
            walled_maps, region, BASE, start, goal
        )
    assert info.value.metrics["hl_expansions"] == 50


def test_admissible_heuristic_gives_the_dijkstra_cost():
    """On a small map of smooth random cost, A* (report and terrain heuristics, w_h = 1)
    returns exactly the cost of a uniform-cost (Dijkstra, w_h = 0) search."""
    region = (0.0, 0.0, 4.5, 4.0)
    x, y = field(region)
    rng = np.random.default_rng(3)
    c = 0.3 * (1 + np.sin(3 * x + rng.random()) * np.cos(2 * y)) + 0.05 * rng.random(x.shape)
    h = np.where((np.abs(x - 2.0) < 0.2) & (y < 1.6), 0.8, 0.0)  # a wall to go around
    maps = make_maps(h, c, region, 0.05)
    start, goal = (1.0, 1.5, 0.0), (3.3, 1.6, math.radians(45.0))  # goal on the lattice
    kw = dict(dx=0.1, dy=0.1, dyaw_deg=45.0, goal_threshold=1e-6)
    dijkstra = AStarBodyPlanner(w_h=0.0, heuristic="report", **kw).plan(
        maps, region, BASE, start, goal
    )
    same = AStarBodyPlanner(w_h=0.0, heuristic="terrain", **kw).plan(
        maps, region, BASE, start, goal
    )
    assert same.cost == dijkstra.cost and same.expansions == dijkstra.expansions
    variants = [{"heuristic": h} for h in HEURISTICS] + [
        {"heuristic": "auto", "auto_expansions": 5}  # switches to the exact bound
    ]
    expansions = {}
    for variant in variants:
        astar = AStarBodyPlanner(**variant, **kw).plan(maps, region, BASE, start, goal)
        assert astar.cost == pytest.approx(dijkstra.cost, rel=1e-9)
        assert astar.expansions < dijkstra.expansions
        expansions[tuple(variant.values())] = astar.expansions
    # the exact cost-to-go leaves (almost) nothing to search but the path
    assert expansions[("lattice",)] < expansions[("terrain",)] < expansions[("report",)]
    assert expansions[("auto", 5)] <= 5 + expansions[("lattice",)]


def test_lattice_bound_is_the_exact_cost_to_go(obstacle_maps):
    """With the exact cost-to-go, A* only expands states of optimal paths (on this cost-free
    floor there are many of equal length), and ends with the optimal cost."""
    kw = dict(goal_threshold=1e-6)  # the goal is on the lattice
    path = AStarBodyPlanner(heuristic="lattice", **kw).plan(
        obstacle_maps, REGION, BASE, START, GOAL
    )
    terrain = AStarBodyPlanner(heuristic="terrain", **kw).plan(
        obstacle_maps, REGION, BASE, START, GOAL
    )
    assert path.cost == pytest.approx(terrain.cost, rel=1e-12)
    assert path.expansions < terrain.expansions and path.expansions < 5 * len(path.poses)
    planner = AStarBodyPlanner(heuristic="lattice", **kw)
    cfg = planner.cfg
    trav = cfg.traversability(obstacle_maps, BASE)
    lat = Lattice.around(START, REGION, cfg.dx, cfg.dy, cfg.n_yaw)
    foot = trav.cost_grid(lat.xs, lat.ys, lat.yaws)
    foot[:, [0, -1], :] = foot[:, :, [0, -1]] = np.inf
    bound = planner._lattice_bound(lat, foot.ravel(), planner._goal_error(lat, GOAL))
    assert bound[lat.index_of(START)] == pytest.approx(path.cost, abs=1e-6)  # (the floors)


def test_folded_bound_is_a_consistent_lower_bound_exact_at_the_start(obstacle_maps):
    """robosimian's footprint is symmetric under a half turn, so heuristic=auto folds yaw
    k and k + 8 into one state: never above the exact cost-to-go, finite wherever it is,
    and equal to it at the start (the goal is not worth reaching turned round)."""
    planner = AStarBodyPlanner(goal_threshold=1e-6)
    cfg = planner.cfg
    trav = cfg.traversability(obstacle_maps, BASE)
    assert trav.yaw_symmetry(cfg.n_yaw) == 2
    lat = Lattice.around(START, REGION, cfg.dx, cfg.dy, cfg.n_yaw)
    foot = trav.cost_grid(lat.xs, lat.ys, lat.yaws)
    foot[:, [0, -1], :] = foot[:, :, [0, -1]] = np.inf
    err = planner._goal_error(lat, GOAL)
    exact = planner._lattice_bound(lat, foot.ravel(), err)
    folded = planner._folded_bound(lat, foot.ravel(), err, 2)
    assert np.array_equal(np.isfinite(exact), np.isfinite(folded))
    ok = np.isfinite(exact)
    assert np.all(folded[ok] <= exact[ok] + 1e-6)  # (to the zero-cost floors, ~1e-7)
    s0 = lat.index_of(START)
    assert folded[s0] == pytest.approx(exact[s0], abs=1e-6)
    assert (folded[ok] < exact[ok] - 1e-6).any()  # (a relaxation: lower near the goal)
    # consistency along the lattice moves: h(u) <= cost(u -> v) + h(v) for every move
    moves = planner._successors(lat, foot.ravel())
    u = np.flatnonzero(ok)
    for kk, offs in enumerate(moves.offsets):
        uk = u[(u >= kk * moves.group) & (u < (kk + 1) * moves.group)]
        for d, m in zip(offs, moves.move_cost[kk], strict=True):
            v = uk + d
            step = moves.entry[v] + m
            assert np.all(folded[uk] <= step + folded[v] + 1e-6)


def test_yaw_symmetry_of_footprints(flat_maps):
    def sym(base, n_yaw=16):
        return Traversability(flat_maps, np.asarray(base, float)).yaw_symmetry(n_yaw)

    square = [[0.5, 0.5], [0.5, -0.5], [-0.5, -0.5], [-0.5, 0.5]]
    assert sym(BASE) == 2 and sym(square) == 4
    assert sym(square, n_yaw=6) == 2 and sym(square, n_yaw=5) == 1
    assert sym(BASE + [0.1, 0.0]) == 1  # feet not centred on the torso (laikago)
    assert sym([[0.67, 0.61], [0.67, -0.61], [-0.6, -0.61], [-0.67, 0.61]]) == 1


def test_lattice_bound_memory_limit(obstacle_maps):
    with pytest.raises(ConfigError, match="lattice_bound_max_states=1000"):
        AStarBodyPlanner(heuristic="lattice", lattice_bound_max_states=1000).plan(
            obstacle_maps, REGION, BASE, START, GOAL
        )
    # auto keeps the terrain bound instead: the same optimal cost
    small = AStarBodyPlanner(lattice_bound_max_states=1000, auto_expansions=5)
    path = small.plan(obstacle_maps, REGION, BASE, START, GOAL)
    terrain = AStarBodyPlanner(heuristic="terrain").plan(obstacle_maps, REGION, BASE, START, GOAL)
    assert path.cost == terrain.cost and path.expansions == terrain.expansions


def test_invalid_start_and_goal(obstacle_maps):
    planner = AStarBodyPlanner()
    with pytest.raises(StageFailure, match="start pose") as info:
        planner.plan(obstacle_maps, REGION, BASE, (4.0, 2.0, 0.0), GOAL)
    assert info.value.status == "invalid_start"
    with pytest.raises(StageFailure, match="outside the map") as info:
        planner.plan(obstacle_maps, REGION, BASE, START, (9.9, 3.0, 0.0))
    assert info.value.status == "invalid_goal"


@pytest.mark.parametrize("name", ["flat", "obstacle"])
def test_built_in_worlds(name):
    world, maps = real_world_maps(name)
    path = AStarBodyPlanner().plan(maps, world.region, BASE, world.start, world.goal)
    ground = np.nanmin(maps.height.data)
    assert np.all(feet_heights(maps, path.poses) < ground + 0.2)
    if name == "flat":
        assert_straight(path, world.start, world.goal)
    else:
        straight = math.dist(world.start[:2], world.goal[:2])
        assert path.length_m > straight * 1.02  # it goes around box_a


def test_crabbing_and_turning_cost_known_answers():
    """From yaw 0 a 0.1 m step forwards costs 0.1, sideways 0.1 + w_crab * 0.1 (sin^2 90 = 1)
    and backwards 0.1 (sin^2 180 = 0: not crabbing); from the 90 degree yaw plane the
    sideways step is a forward one. A 22.5 degree turn on the spot costs its metric length
    plus w_turn * 22.5 degrees in radians."""
    from quadnav.planning.body.astar import MOVES

    planner = AStarBodyPlanner(w_crab=2.0, w_turn=5.0)
    lat = Lattice.around(START, REGION, 0.1, 0.1, 16)
    cost = planner._plane_move_costs(lat)  # (16 yaw planes, 26 moves)

    def move(di, dj, dk):
        return MOVES.tolist().index([di, dj, dk])

    assert cost[0, move(1, 0, 0)] == pytest.approx(0.1)
    assert cost[0, move(0, 1, 0)] == pytest.approx(0.1 + 2.0 * 0.1)
    assert cost[0, move(-1, 0, 0)] == pytest.approx(0.1)
    assert cost[4, move(0, 1, 0)] == pytest.approx(0.1)  # yaw 90: sideways is forwards
    turn = math.radians(22.5)
    assert cost[0, move(0, 0, 1)] == pytest.approx(turn + 5.0 * turn)
    # a straight route along the start heading pays neither: its cost is its length
    x, _ = field()
    flat = make_maps(np.zeros_like(x), np.zeros_like(x), REGION, 0.05)
    assert planner.plan(flat, REGION, BASE, START, GOAL).cost == pytest.approx(7.0)
