"""A generic best-first (A*) search over integer state ids.

The planners give the search three things:

- ``successors(s) -> (ids, step_costs)``: the neighbours of state ``s`` as an int array and
  the cost of moving to each (a float array; ``inf`` marks a neighbour that cannot be
  entered). One call per expansion, so a planner can compute every neighbour's cost in one
  vectorised numpy call.
- ``heuristic``: a float array indexed by state id, or a callable ``ids -> array``; ``inf``
  marks a state known not to reach the goal (it is never queued).
- ``is_goal(s) -> bool``, tested when a state is popped (so the returned cost is optimal for
  an admissible, consistent heuristic).

A planner on a regular lattice can pass a ``LatticeMoves`` instead of the callable: the
neighbours are then fixed id offsets and the costs a per-state table, and the search loop
reads them itself (no call, no lists built per expansion; the tables are read through
memoryviews, so nothing of size ``n_states`` is converted to Python objects).

The open list is a binary heap (``heapq``) with lazy deletion: a state whose cost improves
is pushed again and the stale entry is skipped when popped. For a callable ``successors``
the g-values, parents and closed set are dicts (any ids, including a state space only known
as it is found); the lattice path keeps them in arrays indexed by id.

The search ends, never hangs: at the goal, when the open list is empty, after
``max_expansions`` expansions, or after ``time_budget_s`` seconds of wall clock.
"""

from __future__ import annotations

import heapq
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

Successors = Callable[[int], tuple[np.ndarray, np.ndarray]]
Heuristic = np.ndarray | Callable[[np.ndarray], np.ndarray]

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
    successors: Successors | LatticeMoves,
    heuristic: Heuristic,
    is_goal: Callable[[int], bool],
    n_states: int | None = None,
    max_expansions: int = 1_000_000,
    time_budget_s: float = float("inf"),
    lists: bool = False,
) -> SearchResult:
    """A* from ``start`` until ``is_goal`` holds for a popped state (see the module docstring).

    Ties in f are broken towards the smaller heuristic (deeper states), which keeps the
    search near the straight line on cost-free ground. A callable ``successors`` may return
    lists or arrays; its states live in dicts, so ids need not be dense (``lists`` is
    accepted for older callers and changes nothing). ``successors`` as a ``LatticeMoves``
    (the fast path) needs ``n_states`` and a heuristic table. Returns a SearchResult; never
    raises for an unreachable goal.
    """
    t0 = time.perf_counter()
    h_of = heuristic.__getitem__ if isinstance(heuristic, np.ndarray) else heuristic
    h_start = float(np.asarray(h_of(np.array([start], dtype=np.int64))).reshape(-1)[0])
    if isinstance(successors, LatticeMoves):
        if n_states is None or not isinstance(heuristic, np.ndarray):
            raise ValueError("astar with LatticeMoves needs n_states and a heuristic array")
        return _astar_lattice(
            start,
            h_start,
            successors,
            heuristic,
            is_goal,
            n_states,
            max_expansions,
            time_budget_s,
            t0,
        )
    return _astar_dicts(
        start, h_start, successors, h_of, is_goal, max_expansions, time_budget_s, t0
    )


def _astar_dicts(start, h_start, successors, h_of, is_goal, max_expansions, budget_s, t0):
    g: dict[int, float] = {start: 0.0}
    parent: dict[int, int] = {}
    closed: set[int] = set()
    heap: list[tuple[float, float, int]] = [(h_start, h_start, start)]
    expansions = 0
    status = EXHAUSTED
    goal = -1
    inf = float("inf")
    while heap:
        _, _, s = heapq.heappop(heap)
        if s in closed:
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
        closed.add(s)
        expansions += 1
        ids, costs = successors(s)
        if len(ids) == 0:
            continue
        gs = g[s]
        new_ids, new_g = [], []
        for s_i, c_i in zip(np.asarray(ids).tolist(), np.asarray(costs).tolist(), strict=True):
            g_i = gs + c_i
            if g_i < g.get(s_i, inf) and s_i not in closed:
                g[s_i] = g_i
                parent[s_i] = s
                new_ids.append(s_i)
                new_g.append(g_i)
        if new_ids:
            h = np.asarray(h_of(np.asarray(new_ids, dtype=np.int64)), dtype=np.float64).tolist()
            for s_i, g_i, h_i in zip(new_ids, new_g, h, strict=True):
                if g_i + h_i < inf:
                    heapq.heappush(heap, (g_i + h_i, h_i, s_i))
    return _result(status, start, goal, parent, g, expansions, t0)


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
            g_t = gs + (entry[t] + m)  # the list mode's order of additions: equal costs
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
