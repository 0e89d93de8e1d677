"""The lattice A* (``planning/search.py``) against scipy's Dijkstra on random grids, with and
without a heuristic."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from quadnav.planning import search
from quadnav.planning.search import (
    EXHAUSTED,
    EXPANSION_BUDGET,
    FOUND,
    TIME_BUDGET,
    LatticeMoves,
    astar,
)

FAST = settings(max_examples=60, deadline=None, database=None)
MOVES = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)]


@st.composite
def grids(draw):
    """An 8-connected grid, a one-cell ``inf`` border, random entry costs (some walls), a
    per-move cost, and a start and a goal cell inside."""
    nx, ny = draw(st.integers(4, 9)), draw(st.integers(4, 9))
    cells = (nx - 2) * (ny - 2)
    inner = draw(
        st.lists(st.one_of(st.floats(0.0, 5.0), st.just(np.inf)), min_size=cells, max_size=cells)
    )
    entry = np.full((ny, nx), np.inf)
    entry[1:-1, 1:-1] = np.array(inner).reshape(ny - 2, nx - 2)
    move_cost = [1.0, 1.0, 1.0, 1.0] + [draw(st.floats(1.0, 2.0))] * 4
    ids = [(iy * nx + ix) for iy in range(1, ny - 1) for ix in range(1, nx - 1)]
    start, goal = draw(st.sampled_from(ids)), draw(st.sampled_from(ids))
    return nx, ny, entry.reshape(-1), move_cost, start, goal


def _graph(nx, ny, entry, move_cost):
    offsets = [dy * nx + dx for dx, dy in MOVES]
    rows, cols, w = [], [], []
    for s in range(nx * ny):
        if s % nx in (0, nx - 1) or s // nx in (0, ny - 1):
            continue  # the border is never entered, so never left
        for d, m in zip(offsets, move_cost, strict=True):
            if np.isfinite(entry[s + d]):
                rows.append(s)
                cols.append(s + d)
                w.append(entry[s + d] + m)
    n = nx * ny
    return offsets, csr_matrix((w, (rows, cols)), shape=(n, n))


def _path_cost(path, entry, offsets, move_cost):
    total = 0.0
    for a, b in zip(path[:-1], path[1:], strict=True):
        m = move_cost[offsets.index(b - a)]
        total += entry[b] + m
    return total


@FAST
@given(grid=grids(), use_h=st.booleans())
def test_astar_finds_the_dijkstra_cost_or_says_there_is_none(grid, use_h):
    nx, ny, entry, move_cost, start, goal = grid
    offsets, graph = _graph(nx, ny, entry, move_cost)
    dist = dijkstra(graph, indices=start)
    # the Chebyshev cell distance times the cheapest move: admissible and consistent
    x, y = np.arange(nx * ny) % nx, np.arange(nx * ny) // nx
    h = np.maximum(np.abs(x - goal % nx), np.abs(y - goal // nx)) * 1.0 if use_h else None
    h = np.zeros(nx * ny) if h is None else h.astype(np.float64)
    succ = LatticeMoves([offsets], move_cost, entry, group=nx * ny)
    result = astar(start, succ, h, lambda s: s == goal, n_states=nx * ny)
    if start != goal and not np.isfinite(dist[goal]):
        assert result.status == EXHAUSTED and result.path == [] and result.cost == np.inf
        reachable = int(np.isfinite(dist).sum())
        assert result.expansions == reachable  # every reachable state, once
        return
    assert result.status == FOUND
    assert result.cost == pytest.approx(dist[goal], abs=1e-9)
    assert result.path[0] == start and result.path[-1] == goal
    assert _path_cost(result.path, entry, offsets, move_cost) == pytest.approx(result.cost)
    assert len(set(result.path)) == len(result.path)
    assert 0 < result.search_s < 5.0
    # an expansion budget smaller than what was needed stops it, exactly there
    if result.expansions > 1:
        short = astar(
            start, succ, h, lambda s: s == goal, n_states=nx * ny,
            max_expansions=result.expansions - 1,
        )  # fmt: skip
        assert short.status == EXPANSION_BUDGET
        assert short.expansions == result.expansions - 1 and short.path == []


def test_a_spent_time_budget_ends_the_search_at_its_first_clock_check():
    """A budget of 0 s: the clock is read every _CLOCK_EVERY expansions from the first, so
    the search stops before expanding anything and says why."""
    nx = ny = 40
    entry = np.ones(nx * ny)
    offsets = [1, -1, nx, -nx]
    succ = LatticeMoves([offsets], [0.0] * 4, entry, group=nx * ny)  # each move costs 1
    start = 20 * nx + 20
    r = astar(start, succ, np.zeros(nx * ny), lambda s: False, n_states=nx * ny, time_budget_s=0.0)
    assert r.status == TIME_BUDGET and r.expansions == 0 and r.path == []
    # a budget that is not spent: the clock checks change nothing (Manhattan heuristic,
    # exact here: three expansions straight to the goal)
    x, y = np.arange(nx * ny) % nx, np.arange(nx * ny) // nx
    h = (np.abs(x - 23) + np.abs(y - 20)).astype(np.float64)
    r = astar(start, succ, h, lambda s: s == start + 3, n_states=nx * ny, time_budget_s=60.0)
    assert r.status == FOUND and r.expansions == 3 and search._CLOCK_EVERY == 256


def test_lattice_move_costs_per_group():
    """``move_cost`` with one row per group: two yaw planes of a 1-D chain where a step
    costs 1 in plane 0 and 3 in plane 1, and a free move between the planes."""
    n = 8  # ids 0..3 plane 0, 4..7 plane 1 (group 4); ends are inf
    entry = np.array([np.inf, 0, 0, np.inf, np.inf, 0, 0, np.inf])
    offsets = [[1, -1, 4], [1, -1, -4]]
    costs = [[1.0, 1.0, 0.0], [3.0, 3.0, 0.0]]
    moves = LatticeMoves(offsets, costs, entry, group=4)
    r = astar(5, moves, np.zeros(n), lambda s: s == 6, n_states=n)
    assert r.found and r.path == [5, 1, 2, 6] and r.cost == 1.0  # via the cheap plane
