"""The step search's loop on a hand-made graph: the stall inflation, the commit past a
plateau and the reserve behind it, each with a known order of expansions.

The loop is generic over its model (``StepModel``'s interface: ``torso``, ``expand``,
``check``, ``is_goal_turn``, ``next_leg``, ``lazy``); here a node is a point on a line,
its progress along the "body path" is its x, and the heuristic is ``w (L - x)``, so every
f of the search can be worked out by hand.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from quadnav.planning.steps.astar import AStarStepPlannerConfig
from quadnav.planning.steps.search_loop import StepSearch
from quadnav.planning.steps.successors import REJECTIONS, Successors, Torso

L = 3.0  # the goal's x (the path's length)


class LineModel:
    """Nodes at ``x[n]``; ``edges[n]``: (child, cost). A state's key is ``(n, 0, 0, 0, 1)``:
    leg 1 moves every time, so the loop writes the child into the key's first slot."""

    lazy = False

    def __init__(self, x: dict[int, float], edges: dict[int, list[tuple[int, float]]]):
        self.x, self.edges = x, edges

    def torso(self, key) -> Torso:
        return Torso(self.x[key[0]], 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0)

    def is_goal_turn(self, key) -> bool:
        return True

    def next_leg(self, key) -> int:
        return 1

    def expand(self, keys, torsos, rejected, judge=True, wide=False) -> Successors:
        parent, landing, cost = [], [], []
        for b, key in enumerate(keys):
            for child, c in self.edges.get(key[0], []):
                parent.append(b)
                landing.append(child)
                cost.append(c)
        h = np.array([L - self.x[n] for n in landing])
        return Successors(
            np.array(parent, dtype=np.int64),
            np.array(landing, dtype=np.int64),
            np.array(cost, dtype=np.float64),
            h,
            [t.x for t in torsos],
        )


class LineHeuristic:
    def __call__(self, tx, ty, tyaw, near=None):
        return L - np.asarray(tx)

    def goal_error(self, tx, ty, tyaw) -> float:
        return abs(L - tx)


def search(model: LineModel, **params) -> StepSearch:
    """The loop with the planner's own config: the defaults but for a faster weight growth
    (x2 after 4 stalled expansions, to 4), one state per expansion, no clock."""
    schedule = {"inflate_after": 4, "inflate_factor": 2.0, "max_inflation": 4.0}
    one = {"expand_batch": 1, "check_ahead": 1, "max_expansions": 1000, "max_time_s": 60.0}
    c = AStarStepPlannerConfig(**{**schedule, **one, "goal_threshold": 0.05, **params})
    track = SimpleNamespace(length=L)
    return StepSearch(c, model, LineHeuristic(), track, np.zeros((40, 3)), (0, 0, 0, 0, 1))


def plateau_trap_route() -> LineModel:
    """From the start (node 0, x = 0): a plateau of 12 cheap nodes at x = 0 (1..12, a
    chain), a trap that makes progress and dead-ends (20, 21, 22 at x = 0.5, 1.0, 1.5, each
    edge costing 1.2) and the true route (30 at x = 0 for 2, then the goal 31 at x = 3).
    At weight 1 the plateau (f = 3 + 0.001 k) comes before the trap (f = 3.7) and the
    route (f = 5), at weight 2 too (6.00k against 6.2 and 8); the stall grows the weight to
    4, where the trap's f (11.2, 10.4, 9.6) beats the plateau's (12) and the route's (14)."""
    x = {0: 0.0, **{k: 0.0 for k in range(1, 13)}, 20: 0.5, 21: 1.0, 22: 1.5, 30: 0.0, 31: L}
    edges = {
        0: [(1, 0.001), (20, 1.2), (30, 2.0)],
        20: [(21, 1.2)],
        21: [(22, 1.2)],
        30: [(31, 0.1)],
    }
    for k in range(1, 12):
        edges[k] = [(k + 1, 0.001)]
    return LineModel(x, edges)


def test_past_the_plateau_the_weight_returns_to_one_and_a_dead_end_draws_the_reserve():
    """The stall grows the weight 1 -> 2 -> 4 (every 4 stalled expansions); at 4 the search
    takes the trap, and once it is commit_m = 0.5 past the stall (node 20) the weight is 1
    again and the plateau's and the route's open states wait in reserve. The trap
    dead-ends at x = 1.5 with nothing ahead; the reserve comes back (re-keyed at weight 1),
    the plateau stalls the search again, the weight goes straight back to the 4 the commit
    left (not 1 -> 2 -> 4 again), and the search finds the goal through the route: cost
    2.1, the optimum."""
    s = search(plateau_trap_route())
    goal = s.run()
    chain = [k[0] for k in s.chain(goal)]
    assert chain == [0, 30, 31]
    assert s.g[goal] == 2.1
    assert s.peak_inflation == 4.0
    assert s.inflation == 4.0 and s.resume == 1.0
    assert {20, 21, 22} <= {s.keys[n][0] for n in range(len(s.keys))}
    assert not s.reserve  # drawn


def test_without_the_commit_the_grown_weight_stays():
    """commit_m = 0: the weight stays at 4 once grown; the trap dead-ends the same way and
    the open list still holds the route, found at the grown weight."""
    s = search(plateau_trap_route(), commit_m=0.0)
    goal = s.run()
    assert [k[0] for k in s.chain(goal)] == [0, 30, 31]
    assert s.inflation == 4.0 and s.peak_inflation == 4.0
    assert not s.reserve


def test_the_commit_sets_aside_only_the_states_behind_the_stall():
    """Stopped right after the commit (the budget of expansions ends the search at the
    trap's second node): the open list holds only moves out of the trap (node 22, whose
    parent is past the stall), the reserve the plateau's and the route's."""
    s = search(plateau_trap_route(), max_expansions=1000)
    model = s.model
    # run the loop's steps by hand until the commit has happened
    while s.stall_s < 0 or s.furthest[0] < s.stall_s + s.c.commit_m:
        s._inflate_if_stuck()
        nids, torsos, goal = s._pop(1)
        assert goal is None and nids
        succ = model.expand([s.keys[n] for n in nids], torsos, dict.fromkeys(REJECTIONS, 0))
        s._note_progress(nids, torsos, succ)
        s._push(nids, [s.keys[n] for n in nids], succ, False)
    s._commit_if_past()
    assert s.inflation == 1.0 and s.resume == 4.0
    ahead = {s.keys[n][0] for _, _, n in s.heap}
    reserve = {s.keys[n][0] for _, n in s.reserve}
    assert ahead == {21}
    assert 30 in reserve and reserve <= {30, *range(1, 13)}
