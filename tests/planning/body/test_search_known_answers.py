"""Known answers of the lattice A* (``planning/search.py``) at its edges: dead ends, single
successors, the wall-clock check every _CLOCK_EVERY expansions, an infinite heuristic,
malformed move tables, bad arguments (issue 19's search survivors)."""

from __future__ import annotations

import time

import numpy as np
import pytest

from quadnav.planning import search
from quadnav.planning.search import (
    EXHAUSTED,
    FOUND,
    TIME_BUDGET,
    LatticeMoves,
    astar,
)


def _chain(n):
    """A row 0 -> 1 -> ... -> n-1 (each move one to the right, cost 1), its end a border."""
    entry = np.ones(n + 1)
    entry[n] = np.inf
    return LatticeMoves([[1]], [0.0], entry, group=n + 1)


def test_a_chain_of_single_successors_is_followed_to_its_end():
    n = 12
    r = astar(0, _chain(n), np.zeros(n + 1), lambda s: s == n - 1, n_states=n + 1)
    assert r.status == FOUND and r.path == list(range(n)) and r.cost == n - 1.0
    assert r.expansions == n - 1
    r = astar(0, _chain(n), np.zeros(n + 1), lambda s: False, n_states=n + 1)
    assert r.status == EXHAUSTED and r.expansions == n and r.cost == np.inf


def test_a_dead_end_expanded_first_does_not_end_the_search():
    """0 -> 1 (cost 1, no way on) and 0 -> 2 (cost 2) -> 3 (the goal), one state per group,
    state 4 a border padding every row to two moves: 1 is expanded first, found to lead
    nowhere, and the search goes on through 2."""
    entry = np.array([0.0, 0.0, 0.0, 0.0, np.inf])
    offsets = [[1, 2], [3, 3], [1, 2], [1, 1], [0, 0]]
    costs = [[1.0, 2.0], [0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 0.0]]
    moves = LatticeMoves(offsets, costs, entry, group=1)
    r = astar(0, moves, np.zeros(5), lambda s: s == 3, n_states=5)
    assert r.status == FOUND and r.path == [0, 2, 3] and r.cost == 3.0
    assert r.expansions == 3  # 0, 1 (the dead end), 2


def _slow_goal_test(delay_s):
    def is_goal(s):
        t = time.perf_counter()
        while time.perf_counter() - t < delay_s:
            pass
        return False

    return is_goal


def test_the_wall_clock_is_read_every_clock_every_expansions():
    """Each goal test takes 0.6 ms and the budget is 40 ms: the budget is long spent by the
    first clock reading after the start, at expansion _CLOCK_EVERY (256), where the search
    stops; never before (the clock is read at 0, then not until 256)."""
    n = 3 * search._CLOCK_EVERY
    r = astar(
        0, _chain(n), np.zeros(n + 1), _slow_goal_test(6e-4), n_states=n + 1, time_budget_s=0.04
    )
    assert r.status == TIME_BUDGET
    assert r.expansions == search._CLOCK_EVERY
    assert r.path == [] and r.cost == np.inf
    assert 0.04 < r.search_s < 60.0


def test_a_failed_search_reports_its_time():
    r = astar(0, _chain(3), np.zeros(4), lambda s: False, n_states=4)
    assert r.status == EXHAUSTED
    assert isinstance(r.search_s, float) and 0.0 <= r.search_s < 60.0


def test_a_lattice_state_with_an_infinite_heuristic_is_never_queued():
    """A row 0 - 1 - 2 - 3 (border at 4): the heuristic says 1 cannot reach the goal (3).
    It is believed: 1 is never queued, so 2 and 3 are never reached."""
    entry = np.array([1.0, 1.0, 1.0, 1.0, np.inf])
    moves = LatticeMoves([[1]], [0.5], entry, group=5)
    h = np.array([0.0, np.inf, 0.0, 0.0, 0.0])
    r = astar(0, moves, h, lambda s: s == 3, n_states=5)
    assert r.status == EXHAUSTED and r.expansions == 1 and r.path == []
    r = astar(0, moves, np.zeros(5), lambda s: s == 3, n_states=5)
    assert r.status == FOUND and r.path == [0, 1, 2, 3] and r.cost == 4.5


def test_lattice_tables_of_unequal_length_are_refused():
    entry = np.array([np.inf, 1.0, 1.0, 1.0, np.inf])
    kw = {"n_states": 5}
    with pytest.raises(ValueError, match="zip"):  # 2 offsets, 1 shared cost
        astar(1, LatticeMoves([[1, -1]], [1.0], entry, group=5), np.zeros(5), bool, **kw)
    with pytest.raises(ValueError, match="zip"):  # a row of costs per group, too short
        astar(1, LatticeMoves([[1, -1]], [[1.0]], entry, group=5), np.zeros(5), bool, **kw)
    with pytest.raises(ValueError, match="zip"):  # one offsets row, two cost rows
        moves = LatticeMoves([[1, -1]], [[1.0, 1.0], [1.0, 1.0]], entry, group=5)
        astar(1, moves, np.zeros(5), bool, **kw)


def test_the_moves_must_be_a_lattice_and_the_heuristic_a_table_over_it():
    moves = LatticeMoves([[1]], [1.0], np.ones(3), group=3)
    with pytest.raises(TypeError, match=r"^astar: moves must be a LatticeMoves, not function$"):
        astar(0, lambda s: ([1], [1.0]), np.zeros(3), bool, n_states=3)
    with pytest.raises(ValueError, match=r"heuristic table has shape \(2,\), not \(3,\)"):
        astar(0, moves, np.zeros(2), bool, n_states=3)
    with pytest.raises(ValueError, match=r"heuristic table has shape \(\), not \(3,\)"):
        astar(0, moves, 0.0, bool, n_states=3)
