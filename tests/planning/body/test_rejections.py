"""Why the body planners turned candidates down (BodyPath.rejections, the row's
body_rejections): known answers on tiny worlds, and the counts checked against a search that
classifies every successor itself."""

from __future__ import annotations

import heapq
import math
from collections import Counter

import numpy as np
import pytest
from body_worlds import BASE, GOAL, REGION, START, field, make_maps

from quadnav.errors import StageFailure
from quadnav.planning.body.astar import AStarBodyPlanner, Lattice
from quadnav.planning.body.base import BODY_REJECTIONS
from quadnav.planning.body.ompl_planner import OmplBodyPlanner

RES = 0.1  # coarse maps: the lattice steps are whole cells, and the tests stay fast
TERRAIN_RULES = ("unknown", "cost", "height_spread", "reach", "body_clearance")


def band_maps(value: float, gap: bool = True):
    """Flat, free ground with a 0.4 m band across x = 5 of cost ``value`` (NaN: unknown
    terrain, 1.0: above cost_threshold=0.9), open above y = 3.6 when ``gap``."""
    x, y = field(REGION, RES)
    cost = np.zeros_like(x)
    band = (np.abs(x - 5.0) <= 0.2 + 1e-9) & ((y < 3.6) if gap else True)
    cost[band] = value
    return make_maps(np.zeros_like(x), cost, REGION, RES)


def zero_except(rejections: dict, *nonzero: str, may: tuple = ()) -> None:
    """``nonzero``'s counts are > 0, ``may``'s anything, every other rule's 0."""
    assert set(rejections) == set(BODY_REJECTIONS)
    for name in nonzero:
        assert rejections[name] > 0, (name, rejections)
    for name in set(BODY_REJECTIONS) - set(nonzero) - set(may):
        assert rejections[name] == 0, (name, rejections)


@pytest.mark.parametrize("heuristic", ["report", "auto"])
def test_a_band_of_unknown_terrain_is_counted_as_unknown(heuristic):
    path = AStarBodyPlanner(heuristic=heuristic).plan(band_maps(np.nan), REGION, BASE, START, GOAL)
    assert path.poses[:, 1].max() > 3.6  # round the band, through the gap
    # (the report's heuristic spreads the search to the world's edge: feet off the map)
    zero_except(path.rejections, "unknown", may=("region",))


def test_a_band_above_the_cost_threshold_is_counted_as_cost():
    maps = band_maps(1.0)
    path = AStarBodyPlanner(heuristic="report").plan(maps, REGION, BASE, START, GOAL)
    zero_except(path.rejections, "cost", may=("region",))


def test_flat_ground_rejects_nothing(flat_maps):
    path = AStarBodyPlanner(heuristic="report").plan(flat_maps, REGION, BASE, START, GOAL)
    assert path.expansions > 0
    zero_except(path.rejections)


def test_a_wall_of_boxes_is_counted_as_reach(walled_maps):
    """The 0.8 m ring round the goal costs 0 on the cost map: what refuses a foot on it is
    the reach test (a limb 0.28 m off its nominal height > max_leg_offset_m); the search runs
    out of budget and says so, the counts in the failure's metrics."""
    planner = AStarBodyPlanner(heuristic="report", max_expansions=1500)
    region = (0.0, 0.0, 4.0, 4.0)
    with pytest.raises(StageFailure) as info:
        planner.plan(walled_maps, region, BASE, (1.0, 2.0, 0.0), (3.0, 2.0, 0.0))
    assert info.value.status == "no_body_path"
    rejections = info.value.metrics["body_rejections"]
    assert rejections["reach"] > 0 and rejections["budget"] == 1
    assert rejections["cost"] == rejections["unknown"] == rejections["height_spread"] == 0


def test_budget_and_unknown_on_failure():
    maps = band_maps(np.nan, gap=False)
    with pytest.raises(StageFailure) as info:
        AStarBodyPlanner(heuristic="report", max_expansions=800).plan(
            maps, REGION, BASE, START, GOAL
        )
    assert info.value.metrics["hl_expansions"] == 800
    zero_except(info.value.metrics["body_rejections"], "unknown", "budget", may=("region",))
    assert info.value.metrics["body_rejections"]["budget"] == 1


def test_a_wall_the_bound_sees_fails_before_searching_as_a_dead_end():
    with pytest.raises(StageFailure, match="cut off") as info:
        AStarBodyPlanner(heuristic="terrain").plan(
            band_maps(np.nan, gap=False), REGION, BASE, START, GOAL
        )
    assert info.value.metrics["hl_expansions"] == 0
    assert info.value.metrics["body_rejections"] == {
        **dict.fromkeys(BODY_REJECTIONS, 0),
        "dead_end": 1,
    }


def test_an_invalid_start_counts_its_rule():
    maps = band_maps(np.nan)
    with pytest.raises(StageFailure) as info:
        AStarBodyPlanner().plan(maps, REGION, BASE, (5.0 - 0.67, 2.0, 0.0), GOAL)
    assert info.value.status == "invalid_start"
    rejections = info.value.metrics["body_rejections"]
    assert rejections == {**dict.fromkeys(BODY_REJECTIONS, 0), "unknown": 1}


def plain_astar(start, successors, h, is_goal) -> tuple[bool, int]:
    """``planning.search.astar``'s loop over a successor callable, with dicts (whether the
    goal was found, and the expansions): the same order of pops, so the same expansions."""
    g, closed, heap, expansions = {start: 0.0}, set(), [(h[start], h[start], start)], 0
    while heap:
        _, _, s = heapq.heappop(heap)
        if s in closed:
            continue
        if is_goal(s):
            return True, expansions
        closed.add(s)
        expansions += 1
        ids, costs = successors(s)
        for t, c in zip(ids.tolist(), costs.tolist(), strict=True):
            g_t = g[s] + c
            if g_t < g.get(t, math.inf) and t not in closed and g_t + h[t] < math.inf:
                g[t] = g_t
                heapq.heappush(heap, (g_t + h[t], h[t], t))
    return False, expansions


def test_counts_match_a_search_that_classifies_every_successor():
    """The planner counts after its search, in numpy; the same search run with a Python
    successor function that classifies each successor as it meets it gives the same
    counts, rule by rule (heuristic=report: the plan's h is w_h times the goal error)."""
    maps = band_maps(np.nan)
    planner = AStarBodyPlanner(heuristic="report")
    cfg = planner.cfg
    path = planner.plan(maps, REGION, BASE, START, GOAL)

    trav = cfg.traversability(maps, BASE)
    yaws = START[2] + math.radians(cfg.dyaw_deg) * np.arange(cfg.n_yaw)
    lat = Lattice.around(START, trav.footprint_region(REGION, yaws), cfg.dx, cfg.dy, cfg.n_yaw)
    foot = trav.cost_grid(lat.xs, lat.ys, lat.yaws)
    foot[:, [0, -1], :] = foot[:, :, [0, -1]] = np.inf
    entry = np.where(np.isfinite(foot), cfg.w_g * foot, np.inf).ravel()
    err = planner._goal_error(lat, GOAL)
    h = cfg.w_h * err
    offsets, move_cost = planner._offsets(lat), planner._plane_move_costs(lat)
    n_yaw, ny, nx = lat.shape
    counts = Counter()

    def successors(s):
        k = s // (ny * nx)
        ids = s + offsets[k]
        for t in ids.tolist():
            i, j, _ = lat.ijk(t)
            if not math.isfinite(entry[t]):
                if i in (0, nx - 1) or j in (0, ny - 1):
                    counts["region"] += 1
                else:
                    x, y, yaw = lat.poses([t])[0]
                    counts[BODY_REJECTIONS[int(trav.reasons(x, y, yaw))]] += 1
            elif not math.isfinite(h[t]):
                counts["dead_end"] += 1
        return ids, entry[ids] + move_cost[k]

    found, expansions = plain_astar(
        lat.index_of(START), successors, h, lambda s: err[s] < cfg.goal_threshold
    )
    assert found and expansions == path.expansions
    assert {**dict.fromkeys(BODY_REJECTIONS, 0), **counts} == path.rejections
    assert path.rejections["unknown"] > 0


def mixed_maps():
    """Unknown cells, a costly patch and a 0.8 m box, for the rule-by-rule agreements."""
    x, y = field(REGION, 0.05)
    h, cost = np.zeros_like(x), np.zeros_like(x)
    cost[(np.abs(x - 3.0) < 0.5) & (np.abs(y - 3.0) < 0.5)] = np.nan
    h[(np.abs(x - 3.0) < 0.3) & (np.abs(y - 3.0) < 0.3)] = np.nan
    cost[(np.abs(x - 6.0) < 0.5) & (np.abs(y - 1.5) < 0.5)] = 1.0
    h[(np.abs(x - 7.0) < 0.4) & (np.abs(y - 4.0) < 0.4)] = 0.8
    h[(np.abs(x - 8.5) < 0.3) & (np.abs(y - 1.5) < 0.3)] = np.nan  # unknown height, known cost
    return make_maps(h, cost, REGION, 0.05)


def test_reasons_refuse_exactly_what_cost_refuses_and_cost_one_counts_the_same():
    maps = mixed_maps()
    trav = AStarBodyPlanner().cfg.traversability(maps, BASE)
    rng = np.random.default_rng(0)
    n = 4000
    x, y = rng.uniform(-0.5, 10.5, n), rng.uniform(-0.5, 6.5, n)
    yaw = rng.uniform(-np.pi, np.pi, n)
    code = trav.reasons(x, y, yaw)
    np.testing.assert_array_equal(code >= 0, ~np.isfinite(trav.cost(x, y, yaw)))
    found = {BODY_REJECTIONS[c] for c in code[code >= 0]}
    assert {"region", "unknown", "cost", "reach"} <= found
    fx, fy = trav.feet(x, y, yaw)
    over_nan_height = np.isnan(trav._heights(fx, fy)).any(axis=-1) & trav.cost_map.contains(
        fx, fy
    ).all(axis=-1)
    assert over_nan_height.any() and np.all(code[over_nan_height] == 1)  # unknown
    counts = dict.fromkeys(BODY_REJECTIONS, 0)
    one = [trav.cost_one(a, b, c, counts) for a, b, c in zip(x, y, yaw, strict=True)]
    np.testing.assert_array_equal(np.isfinite(one), code < 0)
    expected = np.bincount(code[code >= 0], minlength=len(BODY_REJECTIONS))
    assert counts == dict(zip(BODY_REJECTIONS, expected.tolist(), strict=True))


def test_ompl_counts_what_its_validity_checker_refused():
    path = OmplBodyPlanner(seed=0).plan(band_maps(np.nan), REGION, BASE, START, GOAL)
    rejections = path.rejections
    assert rejections["unknown"] > 0 and rejections["budget"] == 0
    assert rejections["cost"] == rejections["reach"] == rejections["dead_end"] == 0
    assert sum(rejections.values()) < path.expansions  # (expansions: its validity checks)


def test_ompl_budget_on_failure(walled_maps):
    with pytest.raises(StageFailure) as info:
        OmplBodyPlanner(time_limit_s=0.2).plan(
            walled_maps, (0.0, 0.0, 4.0, 4.0), BASE, (1.0, 2.0, 0.0), (3.0, 2.0, 0.0)
        )
    rejections = info.value.metrics["body_rejections"]
    assert rejections["budget"] == 1 and rejections["reach"] > 0
    assert rejections["cost"] == rejections["unknown"] == 0
