"""The generic A* helper on a graph with a known shortest path, both storage modes."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.planning.search import EXHAUSTED, EXPANSION_BUDGET, FOUND, LatticeMoves, astar

# a 1-D chain 0 - 1 - ... - 9 with a costly shortcut 0 -> 9 (cost 20) and a cheap one 2 -> 7
EDGES = {s: [(s + 1, 1.0)] + ([(s - 1, 1.0)] if s else []) for s in range(9)}
EDGES[9] = [(8, 1.0)]
EDGES[0].append((9, 20.0))
EDGES[2].append((7, 2.0))


def successors(s):
    ids, costs = zip(*EDGES[s], strict=True)
    return np.array(ids, dtype=np.int64), np.array(costs)


def list_successors(s):
    ids, costs = zip(*EDGES[s], strict=True)
    return list(ids), list(costs)


MODES = {  # (n_states, lists, successors)
    "arrays": (10, False, successors),
    "lists": (10, True, list_successors),
    "dicts": (None, False, successors),
}


@pytest.mark.parametrize("mode", list(MODES))
def test_shortest_path(mode):
    n_states, lists, succ = MODES[mode]
    h = np.zeros(10)
    r = astar(0, succ, h, lambda s: s == 9, n_states=n_states, lists=lists)
    assert r.status == FOUND and r.found
    assert r.path == [0, 1, 2, 7, 8, 9]
    assert r.cost == 6.0


@pytest.mark.parametrize("mode", list(MODES))
def test_unreachable_and_budget(mode):
    n_states, lists, succ = MODES[mode]
    kw = {"n_states": n_states, "lists": lists}
    r = astar(0, succ, np.zeros(10), lambda s: s == 42, **kw)
    assert r.status == EXHAUSTED and r.path == [] and r.expansions == 10
    r = astar(0, succ, np.zeros(10), lambda s: s == 42, max_expansions=3, **kw)
    assert r.status == EXPANSION_BUDGET and r.expansions == 3
    # an infinite heuristic marks states that cannot reach the goal: never queued
    h = np.where(np.arange(10) > 0, np.inf, 0.0)
    assert astar(0, succ, h, lambda s: s == 9, **kw).expansions == 1
    # a callable heuristic works as well as a table
    assert astar(0, succ, lambda ids: np.zeros(len(ids)), lambda s: s == 9, **kw).cost == 6.0


def test_lattice_moves_match_a_successor_callable():
    """A 6 x 5 grid (4-connected, a one-cell inf border, a costly cell in the middle): the
    LatticeMoves form and the callable form find the same path and cost."""
    nx, ny = 6, 5
    entry = np.ones(nx * ny)
    entry[[i for i in range(nx * ny) if i % nx in (0, nx - 1) or i // nx in (0, ny - 1)]] = np.inf
    entry[2 * nx + 2] = 50.0  # between start (2, 1) ... and goal (2, 3)
    offsets, move_cost = [1, -1, nx, -nx], [0.5, 0.5, 0.5, 0.5]
    moves = LatticeMoves([offsets], move_cost, entry, group=nx * ny)

    def succ(s):
        ids = [s + d for d in offsets]
        return ids, [entry[i] + m for i, m in zip(ids, move_cost, strict=True)]

    start, goal = 1 * nx + 2, 3 * nx + 2
    kw = {"n_states": nx * ny}
    a = astar(start, moves, np.zeros(nx * ny), lambda s: s == goal, **kw)
    b = astar(start, succ, np.zeros(nx * ny), lambda s: s == goal, lists=True, **kw)
    assert a.found and a.path == b.path and a.cost == b.cost == 6.0  # around: 4 moves of 1.5
    assert 2 * nx + 2 not in a.path
    r = astar(start, moves, np.zeros(nx * ny), lambda s: False, max_expansions=3, **kw)
    assert r.status == EXPANSION_BUDGET and r.expansions == 3
    with pytest.raises(ValueError, match="n_states"):
        astar(start, moves, np.zeros(nx * ny), lambda s: s == goal)
