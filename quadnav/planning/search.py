"""A best-first (A*) search over the integer states of a regular lattice.

The planner gives the search its moves as a ``LatticeMoves``: from each state, fixed id
offsets to its neighbours, and the cost of entering each state (a table over the lattice,
``inf`` where a state cannot be entered) plus each move's own cost. The loop reads those
tables itself (no call, no lists built per expansion; the tables are read through
memoryviews, so nothing of size ``n_states`` is converted to Python objects). Beside them it
takes a heuristic table (``inf`` marks a state known not to reach the goal: never queued)
and ``is_goal(s) -> bool``, tested when a state is popped (so the returned cost is optimal
for an admissible, consistent heuristic).

The open list is a binary heap (``heapq``) with lazy deletion: a state whose cost improves
is pushed again and the stale entry is skipped when popped; the g-values, parents and
closed set are arrays indexed by id.

The search ends, never hangs: at the goal, when the open list is empty, after
``max_expansions`` expansions, or after ``time_budget_s`` seconds of wall clock.

(The body planner's lattice is this module's one caller; the step planner's A* has its own
loop in ``planning/steps/astar.py``, over states known only as they are found.)
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

# search outcomes (SearchResult.status)
FOUND = "found"
EXHAUSTED = "exhausted"  # every reachable state expanded, no goal among them
EXPANSION_BUDGET = "expansion_budget"
TIME_BUDGET = "time_budget"

_CLOCK_EVERY = 256  # expansions between wall-clock checks (time.perf_counter costs ~50 ns)


@dataclass(frozen=True)
class LatticeMoves:
    """Successors on a regular lattice: from state ``s`` the move ``m`` leads to
    ``s + offsets[s // group][m]`` and costs ``entry[that state] + move_cost[m]`` (or
    ``move_cost[s // group][m]`` when ``move_cost`` has one row per group, e.g. a move's
    cost that depends on the heading of the yaw plane it starts from).

    ``offsets`` has one row per group of ``group`` consecutive ids (e.g. one row per yaw
    plane, so a yaw that wraps around gets its own offsets); ``entry`` is a float array over
    all ids, ``inf`` for a state that cannot be entered. The caller guarantees that every
    offset from an enterable state stays inside the lattice (e.g. by an ``inf`` border).
    """

    offsets: Sequence[Sequence[int]]
    move_cost: Sequence[float] | Sequence[Sequence[float]]
    entry: np.ndarray
    group: int


@dataclass(frozen=True)
class SearchResult:
    """What a search found; ``path`` (state ids, start first) is empty unless it was found."""

    status: str
    path: list[int]
    cost: float
    expansions: int
    search_s: float

    @property
    def found(self) -> bool:
        return self.status == FOUND


def astar(
    start: int,
    moves: LatticeMoves,
    heuristic: np.ndarray,
    is_goal: Callable[[int], bool],
    n_states: int,
    max_expansions: int = 1_000_000,
    time_budget_s: float = float("inf"),
) -> SearchResult:
    """A* from ``start`` until ``is_goal`` holds for a popped state (see the module docstring).

    Ties in f are broken towards the smaller heuristic (deeper states), which keeps the
    search near the straight line on cost-free ground. ``heuristic`` is a table over the
    ``n_states`` ids. Returns a SearchResult; never raises for an unreachable goal.
    """
    t0 = time.perf_counter()
    if not isinstance(moves, LatticeMoves):
        raise TypeError(f"astar: moves must be a LatticeMoves, not {type(moves).__name__}")
    heuristic = np.asarray(heuristic, dtype=np.float64)
    if heuristic.shape != (n_states,):
        raise ValueError(
            f"astar: the heuristic table has shape {heuristic.shape}, not ({n_states},)"
        )
    h_start = float(heuristic[start])
    return _astar_lattice(
        start, h_start, moves, heuristic, is_goal, n_states, max_expansions, time_budget_s, t0
    )


def _astar_lattice(start, h_start, moves, heuristic, is_goal, n, max_expansions, budget_s, t0):
    inf = math.inf
    g_arr = np.full(n, inf)
    parent_arr = np.full(n, -1, dtype=np.int64)
    # memoryviews index a numpy array about as fast as a list, without converting it
    g, parent = memoryview(g_arr), memoryview(parent_arr)
    entry = memoryview(np.ascontiguousarray(moves.entry, dtype=np.float64))
    h = memoryview(np.ascontiguousarray(heuristic, dtype=np.float64))
    closed = bytearray(n)
    costs = moves.move_cost
    if len(costs) and isinstance(costs[0], Sequence | np.ndarray):  # one row per group
        rows = [tuple(zip(o, c, strict=True)) for o, c in zip(moves.offsets, costs, strict=True)]
    else:
        rows = [tuple(zip(offs, costs, strict=True)) for offs in moves.offsets]
    group = moves.group
    g[start] = 0.0
    heap: list[tuple[float, float, int]] = [(h_start, h_start, start)]
    push, pop = heapq.heappush, heapq.heappop
    expansions = 0
    status = EXHAUSTED
    goal = -1
    while heap:
        _, _, s = pop(heap)
        if closed[s]:
            continue
        if is_goal(s):
            status, goal = FOUND, s
            break
        if expansions >= max_expansions:
            status = EXPANSION_BUDGET
            break
        if expansions % _CLOCK_EVERY == 0 and time.perf_counter() - t0 > budget_s:
            status = TIME_BUDGET
            break
        closed[s] = 1
        expansions += 1
        gs = g[s]
        for d, m in rows[s // group]:
            t = s + d
            g_t = gs + (entry[t] + m)
            if g_t < g[t] and not closed[t]:
                h_t = h[t]
                if g_t + h_t < inf:
                    g[t] = g_t
                    parent[t] = s
                    push(heap, (g_t + h_t, h_t, t))
    return _result(status, start, goal, parent, g, expansions, t0)


def _result(status: str, start: int, goal: int, parent, g, expansions: int, t0: float):
    """The SearchResult of a finished loop: the path back from ``goal`` through ``parent``."""
    elapsed = time.perf_counter() - t0
    if status != FOUND:
        return SearchResult(status, [], math.inf, expansions, elapsed)
    path = [goal]
    while path[-1] != start:
        path.append(int(parent[path[-1]]))
    return SearchResult(FOUND, path[::-1], float(g[goal]), expansions, elapsed)
