"""The lattice A* on graphs with a known shortest path."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.planning.search import (
    EXHAUSTED,
    EXPANSION_BUDGET,
    FOUND,
    TIME_BUDGET,
    LatticeMoves,
    astar,
)

# a 1-D chain 0 - 1 - ... - 9 with a costly shortcut 0 -> 9 (cost 20) and a cheap one 2 -> 7,
# as a lattice of one state per group; state 10 cannot be entered and pads every state's row
# of moves to three
EDGES = {s: [(s + 1, 1.0)] + ([(s - 1, 1.0)] if s else []) for s in range(9)}
EDGES[9] = [(8, 1.0)]
EDGES[0].append((9, 20.0))
EDGES[2].append((7, 2.0))
SINK = 10
ROWS = [EDGES[s] + [(SINK, 0.0)] * (3 - len(EDGES[s])) for s in range(10)] + [[(SINK, 0.0)] * 3]
CHAIN = LatticeMoves(
    offsets=[[t - s for t, _ in row] for s, row in enumerate(ROWS)],
    move_cost=[[c for _, c in row] for row in ROWS],
    entry=np.r_[np.zeros(10), np.inf],
    group=1,
)


def test_shortest_path_takes_the_cheap_shortcut():
    r = astar(0, CHAIN, np.zeros(11), lambda s: s == 9, n_states=11)
    assert r.status == FOUND and r.found
    assert r.path == [0, 1, 2, 7, 8, 9]
    assert r.cost == 6.0


def test_unreachable_goal_and_budgets():
    r = astar(0, CHAIN, np.zeros(11), lambda s: s == 42, n_states=11)
    assert r.status == EXHAUSTED and r.path == [] and r.cost == np.inf
    assert r.expansions == 10  # every state but the sink
    r = astar(0, CHAIN, np.zeros(11), lambda s: s == 42, n_states=11, max_expansions=3)
    assert r.status == EXPANSION_BUDGET and r.expansions == 3 and not r.found
    r = astar(0, CHAIN, np.zeros(11), lambda s: s == 42, n_states=11, time_budget_s=-1.0)
    assert r.status == TIME_BUDGET and r.expansions == 0
    # an infinite heuristic marks states that cannot reach the goal: never queued
    h = np.where(np.arange(11) > 0, np.inf, 0.0)
    r = astar(0, CHAIN, h, lambda s: s == 9, n_states=11)
    assert r.status == EXHAUSTED and r.expansions == 1


def test_an_exact_heuristic_expands_only_the_path():
    """With the true cost-to-go as heuristic (ties broken towards the smaller h) the
    search expands only the states of the shortest path before the goal."""
    to_go = np.array([6.0, 5.0, 4.0, 5.0, 4.0, 3.0, 3.0, 2.0, 1.0, 0.0, np.inf])
    r = astar(0, CHAIN, to_go, lambda s: s == 9, n_states=11)
    assert r.path == [0, 1, 2, 7, 8, 9] and r.expansions == 5


def test_of_two_equal_paths_the_first_found_is_kept():
    """A diamond 0 -> 1 -> 3 and 0 -> 2 -> 3, every move cost 1: both reach 3 at cost 2. 1
    is expanded first (ties in f and h go to the smaller id) and gives 3 its parent; 2's
    equal cost does not take it over, so the path is 0, 1, 3."""
    sink = 4
    offsets = [[1, 2], [2, sink - 1], [1, sink - 2], [sink - 3, sink - 3], [0, 0]]
    costs = [[1.0, 1.0], [1.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 0.0]]
    entry = np.array([0.0, 0.0, 0.0, 0.0, np.inf])
    moves = LatticeMoves(offsets, costs, entry, group=1)
    r = astar(0, moves, np.zeros(5), lambda s: s == 3, n_states=5)
    assert r.path == [0, 1, 3] and r.cost == 2.0


def grid(nx: int, ny: int):
    """A 4-connected nx x ny grid with a one-cell inf border; moves cost 0.5, entering a
    cell its entry cost (1 by default)."""
    entry = np.ones(nx * ny)
    border = [i for i in range(nx * ny) if i % nx in (0, nx - 1) or i // nx in (0, ny - 1)]
    entry[border] = np.inf
    return entry, [1, -1, nx, -nx]


def test_a_costly_cell_is_walked_around():
    """A 6 x 5 grid with a costly cell between start (2, 1) and goal (2, 3): the path goes
    round it, 4 moves of 1.5, not 2 moves through it (2 x 0.5 + 1 + 50)."""
    nx, ny = 6, 5
    entry, offsets = grid(nx, ny)
    entry[2 * nx + 2] = 50.0
    moves = LatticeMoves([offsets], [0.5] * 4, entry, group=nx * ny)
    start, goal = 1 * nx + 2, 3 * nx + 2
    r = astar(start, moves, np.zeros(nx * ny), lambda s: s == goal, n_states=nx * ny)
    assert r.found and r.cost == 6.0 and len(r.path) == 5
    assert 2 * nx + 2 not in r.path
    assert all(abs(b - a) in (1, nx) for a, b in zip(r.path, r.path[1:], strict=False))
    entry[2 * nx + 2] = 1.0  # cheap again: straight through, 2 moves of 1.5
    r = astar(start, moves, np.zeros(nx * ny), lambda s: s == goal, n_states=nx * ny)
    assert r.path == [start, 2 * nx + 2, goal] and r.cost == 3.0


def test_move_costs_per_group():
    """``move_cost`` with a row per group: the same offsets cost what the group of the
    state they leave says (a row of six cells, groups of three: leaving the first three
    costs 5 per move, the last three 1)."""
    n = 18  # a 6 x 3 grid; only its middle row (ids 6..11) can be entered
    entry = np.full(n, np.inf)
    entry[6:12] = 0.0
    costs = [[5.0, 5.0]] * 6
    costs[3] = [1.0, 1.0]  # ids 9, 10, 11
    moves = LatticeMoves([[1, -1]] * 6, costs, entry, group=3)
    r = astar(7, moves, np.zeros(n), lambda s: s == 11, n_states=n)
    assert r.path == [7, 8, 9, 10, 11] and r.cost == 5.0 + 5.0 + 1.0 + 1.0


def test_bad_arguments_name_the_problem():
    with pytest.raises(TypeError, match="LatticeMoves"):
        astar(0, lambda s: ([], []), np.zeros(11), lambda s: s == 9, n_states=11)
    with pytest.raises(ValueError, match=r"heuristic table has shape \(10,\)"):
        astar(0, CHAIN, np.zeros(10), lambda s: s == 9, n_states=11)
