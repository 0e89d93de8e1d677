"""The step search's loop: A* over the states a ``StepModel`` generates.

``StepSearch.run`` pops the open state of lowest f, has the model's costly rules judge it
if they have not yet (lazy checks), tests it for the goal and the budgets, expands it with
the model and pushes its successors, until the goal is popped (``run`` returns its node),
a budget is spent or the open list is empty (both raise ``StageFailure("no_step_plan")``
with the search's metrics; a commit's reserve is drawn on first). What each of its
departures from plain A* buys (batches once stalled, lazy checks, the heuristic's inflation
and the commit past a plateau, the budgets) is in ``astar.py``'s docstring; the constants
below are their settings.

Search nodes live in parallel lists (``keys``, ``parent``, ``g``, ``checked``); the heap
holds ``(f, h, node id)``, so ties in f go to the smaller h, then to the earlier node.
"""

from __future__ import annotations

import heapq
import math
import time

import numpy as np

from quadnav.errors import StageFailure
from quadnav.planning.steps.heuristic import StepHeuristic
from quadnav.planning.steps.path_track import PathTrack
from quadnav.planning.steps.successors import REJECTIONS, StepModel, Successors, Torso

# the search has stalled when it got no further than PROGRESS_M along the body path in the
# last STALL_EXPANSIONS expansions (a step moves the torso ~dL / 4: 4 cm for robosimian)
STALL_EXPANSIONS = 32
PROGRESS_M = 0.01
# expansions between reads of the CPU clock: on a loaded machine (a sweep's jobs on every
# core) a read took 1-5 ms here, as long as the expansion itself; 16 expansions overrun a
# budget by a few ms
CLOCK_EVERY = 16
# lazy checks: the running share of judged successors kept, updated by this much per judging
# (a memory of ~10 judgings), below which the next expansions are judged at once
KEPT_RATE = 0.1
LAZY_KEPT = 0.5

Entry = tuple[float, float, int]  # (f, h, node id)


class StepSearch:
    """One plan's search, from the state ``start`` (four foothold indices and the limb that
    moves next). ``c``: the planner's config; ``banned``: moves the walk found unclean,
    ``(*stance indices, leg, landing index)``, never taken; ``clock``: ``time.perf_counter``
    and ``time.thread_time`` when the plan began (default: now), so that its time and its
    budget include the tables built for it."""

    def __init__(
        self,
        c,
        model: StepModel,
        heuristic: StepHeuristic,
        track: PathTrack,
        xyz: np.ndarray,
        start: tuple[int, ...],
        banned: frozenset = frozenset(),
        clock: tuple[float, float] | None = None,
    ) -> None:
        self.c, self.model, self.heuristic, self.track, self.xyz = c, model, heuristic, track, xyz
        # the budget is CPU time: a sweep's jobs share the cores, and a wall-clock budget
        # made the same search succeed or fail with the machine's load. The search runs on
        # this thread, so the clock is the thread's (time.process_time sums every thread of
        # the process: pybullet's, BLAS's, embree's)
        self.t0, self.cpu0 = (
            clock if clock is not None else (time.perf_counter(), time.thread_time())
        )
        self.banned = banned
        self.banned_keys = {tuple(b[:5]) for b in banned}
        # candidate footholds turned down, by the rule that turned them down
        self.rejected = dict.fromkeys(REJECTIONS, 0)
        self.keys: list[tuple[int, ...]] = [start]
        self.parent: list[int] = [-1]
        self.g: list[float] = [0.0]
        # whether the costly rules kept the move to the node (False: not judged yet)
        self.checked: list[bool] = [True]
        self.torso_of: dict[int, Torso] = {}  # the estimated torso of each expanded node
        # each expanded node's arc length along the body path: an open state's parent's tells
        # the commit past a plateau where that state is
        self.s_at: dict[int, float] = {}
        self.best_g: dict[tuple[int, ...], float] = {start: 0.0}
        self.closed: set[tuple[int, ...]] = set()
        t = model.torso(start)
        h0 = float(heuristic(np.array([t.x]), np.array([t.y]), t.yaw)[0])
        self.heap: list[Entry] = [(h0, h0, 0)]
        self.expansions = 0
        self.progress_at = 0  # the expansion at which the search last got further along
        # how far along the body path the search got, where, and at which node: where a
        # failed search stalled is the first thing to look at
        self.furthest = (-1.0, math.nan, math.nan, 0)
        # the heuristic's weight factor, and the expansion at which it last grew
        self.inflation, self.inflated_at = 1.0, 0
        self.peak_inflation = 1.0  # the largest weight factor of the search
        self.resume = 1.0  # the weight the last commit left (the next stall's first)
        # where the search stood when the weight first grew (-1: it has not), and the open
        # entries set aside behind it once the search got commit_m past it: (h, node id)
        self.stall_s = -1.0
        self.reserve: list[tuple[float, int]] = []
        self.kept = 1.0  # the running share of popped successors the costly rules kept

    # ---- the loop ---------------------------------------------------------------------------
    def run(self) -> int:
        """The goal's node id; raises ``StageFailure`` when there is none."""
        c, model = self.c, self.model
        while self.heap or self._draw_reserve():
            # once the search has stalled (no progress along the path for STALL_EXPANSIONS
            # expansions: it is filling a plateau of f, where the order of the next few
            # states hardly matters), up to `expand_batch` states are expanded together,
            # their successors scored in one pass. While it makes progress, the best child
            # is usually the next state, and a batch would mostly expand states plain A*
            # never would
            stalled = self.expansions - self.progress_at >= STALL_EXPANSIONS
            self._inflate_if_stuck()
            self._commit_if_past()
            nids, torsos, goal = self._pop(c.expand_batch if stalled else 1)
            if goal is not None:
                return goal
            if not nids:  # the open list emptied (the loop's test draws on the reserve)
                continue
            # while the search makes progress, its successors wait to be judged until popped
            # (most never are); once it stalls most of them will be, and judging them all at
            # once is the cheaper way; so it is where the rules turn most popped ones down
            # (a terrace's riser)
            lazy = model.lazy and not stalled and self.kept >= LAZY_KEPT
            parents = [self.keys[n] for n in nids]
            succ = model.expand(parents, torsos, self.rejected, judge=not lazy, wide=stalled)
            self._note_progress(nids, torsos, succ)
            self._push(nids, parents, succ, lazy)
        raise self.fail(
            f"step search ran out of states after {self.expansions} expansions: "
            "the goal cannot be reached"
        )

    def _inflate_if_stuck(self) -> None:
        """Stalled for ``inflate_after`` expansions: grow the heuristic's weight, re-key."""
        c = self.c
        if (
            c.inflate_after
            and self.inflation < c.max_inflation
            and self.expansions - max(self.progress_at, self.inflated_at) >= c.inflate_after
        ):
            if self.inflation == 1.0:
                self.stall_s = self.furthest[0]
            # a stall after a commit goes straight back to the weight that got the search
            # through the last one (ground that stays costly needs it all the way)
            self.inflation = min(
                max(self.inflation * c.inflate_factor, self.resume), c.max_inflation
            )
            self.resume = 1.0
            self.peak_inflation = max(self.peak_inflation, self.inflation)
            self.inflated_at = self.expansions
            self._rekey()

    def _rekey(self) -> None:
        g, w = self.g, self.inflation
        self.heap = [(g[n] + w * h, h, n) for _, h, n in self.heap]
        heapq.heapify(self.heap)

    def _commit_if_past(self) -> None:
        """The grown weight got the search ``commit_m`` past where it stalled: the weight
        returns to 1 and the open states behind that point are set aside (``reserve``),
        drawn on only if those ahead run out. Without the setting aside, a weight of 1
        pulls the search back into the plateau it left; without the return to 1, the rest
        of the plan is searched greedily (plans 18 % dearer on 25 terrace layouts)."""
        c = self.c
        if not c.commit_m or self.stall_s < 0 or self.furthest[0] < self.stall_s + c.commit_m:
            return
        # ahead: the parent got further than the stall (the plateau's own states sit there)
        behind, s_at, parent = self.stall_s + PROGRESS_M, self.s_at, self.parent
        ahead = []
        for entry in self.heap:
            if s_at[parent[entry[2]]] > behind:
                ahead.append(entry)
            else:
                self.reserve.append((entry[1], entry[2]))
        self.heap = ahead
        self.resume, self.inflation, self.stall_s = self.inflation, 1.0, -1.0
        self.progress_at = self.inflated_at = self.expansions
        self._rekey()

    def _draw_reserve(self) -> bool:
        """The open states ahead ran out: the set-aside ones come back (False: none)."""
        if not self.reserve:
            return False
        self.heap = [(0.0, h, n) for h, n in self.reserve]
        self.reserve = []
        self._rekey()
        return True

    def _pop(self, batch: int) -> tuple[list[int], list[Torso], int | None]:
        """Up to ``batch`` open states of lowest f, judged, counted as expansions, with their
        torsos; or the goal's node id, when one of them is the goal."""
        c, model, keys, closed, heap = self.c, self.model, self.keys, self.closed, self.heap
        nids: list[int] = []
        torsos: list[Torso] = []
        while heap and len(nids) < batch:
            # the next few open entries: the costly rules judge the unjudged ones together;
            # those kept but not expanded now go back with the same key
            popped = []
            want = max(batch - len(nids), c.check_ahead if model.lazy else 1)
            while heap and len(popped) < want:
                entry = heapq.heappop(heap)
                if keys[entry[2]] not in closed:
                    popped.append(entry)
            for entry in self._judge(popped):
                nid = entry[2]
                key = keys[nid]
                if key in closed:
                    continue
                if len(nids) >= batch:
                    heapq.heappush(heap, entry)
                    continue
                closed.add(key)
                torso = self.torso_of[nid] = model.torso(key)
                if (
                    model.is_goal_turn(key)
                    and self.heuristic.goal_error(torso.x, torso.y, torso.yaw) < c.goal_threshold
                ):
                    return nids, torsos, nid
                self._check_budgets()
                self.expansions += 1
                nids.append(nid)
                torsos.append(torso)
        return nids, torsos, None

    def _judge(self, popped: list[Entry]) -> list[Entry]:
        """The popped entries whose move the costly rules keep (each judged once)."""
        todo = [e[2] for e in popped if not self.checked[e[2]]]
        if not todo:
            return popped
        keys, parent = self.keys, self.parent
        moved = [keys[parent[n]] for n in todo]
        ok = self.model.check(
            moved,
            [self.torso_of[parent[n]] for n in todo],
            [keys[n][k[4] - 1] for n, k in zip(todo, moved, strict=True)],
            self.rejected,
        )
        self.kept = (1.0 - KEPT_RATE) * self.kept + KEPT_RATE * float(ok.mean())
        bad = set()
        for n, good in zip(todo, ok.tolist(), strict=True):
            self.checked[n] = good
            if not good:
                bad.add(n)
        return [e for e in popped if e[2] not in bad]

    def _check_budgets(self) -> None:
        c = self.c
        if self.expansions >= c.max_expansions:
            raise self.fail(
                f"step search spent max_expansions={c.max_expansions} without reaching the goal",
                budget=True,
            )
        if self.expansions % CLOCK_EVERY == 0 and time.thread_time() - self.cpu0 > c.max_time_s:
            raise self.fail(
                f"step search spent max_time_s={c.max_time_s} s of CPU time "
                "without reaching the goal",
                budget=True,
            )

    def _note_progress(self, nids: list[int], torsos: list[Torso], succ: Successors) -> None:
        for nid, s_t, torso in zip(nids, succ.progress, torsos, strict=True):
            self.s_at[nid] = s_t
            if s_t > self.furthest[0]:
                if s_t > self.furthest[0] + PROGRESS_M:
                    self.progress_at = self.expansions
                self.furthest = (s_t, torso.x, torso.y, nid)

    def _push(self, nids: list[int], parents: list, succ: Successors, lazy: bool) -> None:
        """Open the successors: each parent's key with the moved foot's new index and the
        next limb's turn."""
        if not len(succ.landing):
            return
        model, closed, best_g = self.model, self.closed, self.best_g
        keys, parent, g, checked, w = self.keys, self.parent, self.g, self.checked, self.inflation
        child_base = []
        for key in parents:
            k = list(key)
            k[4] = model.next_leg(key)
            child_base.append(k)
        g_new = np.asarray([g[n] for n in nids])[succ.parent] + succ.step_cost
        for b, ci, gi, hi in zip(
            succ.parent.tolist(),
            succ.landing.tolist(),
            g_new.tolist(),
            succ.h.tolist(),
            strict=True,
        ):
            key = parents[b]
            if self.banned_keys and key in self.banned_keys and (*key, ci) in self.banned:
                self.rejected["banned"] += 1
                continue
            k2 = child_base[b]
            k2[key[4] - 1] = ci
            k2 = tuple(k2)
            # (an unjudged move may yet be turned down: it keeps no better one out)
            if k2 in closed or (not lazy and gi >= best_g.get(k2, math.inf)):
                continue
            if not lazy:
                best_g[k2] = gi
            keys.append(k2)
            parent.append(nids[b])
            g.append(gi)
            checked.append(not lazy)
            heapq.heappush(self.heap, (gi + w * hi, hi, len(keys) - 1))

    # ---- outcomes -----------------------------------------------------------------------------
    def fail(self, msg: str, budget: bool = False) -> StageFailure:
        """``no_step_plan`` with the search's metrics, and where it got; ``budget``: a budget
        ended the search (counted as the ``budget`` rejection, as the body planner does)."""
        if budget:
            self.rejected["budget"] = 1
        metrics = {
            "step_search_s": time.perf_counter() - self.t0,
            "step_expansions": self.expansions,
            "step_rejections": dict(self.rejected),
        }
        s, x, y, far = self.furthest
        if s >= 0:
            msg += (
                f" (it got {s:.2f} m along the body path's {self.track.length:.2f} m, "
                f"torso at ({x:.2f}, {y:.2f}))"
            )
            metrics["step_progress_m"] = s
            # the stance it stalled at, and whose turn it was there (for a look at why)
            key = self.keys[far]
            metrics["step_stall"] = (self.xyz[list(key[:4])], key[4])
        return StageFailure("no_step_plan", msg, **metrics)

    def chain(self, nid: int) -> list[tuple[int, ...]]:
        """The keys from the start to node ``nid``."""
        out = []
        while nid >= 0:
            out.append(self.keys[nid])
            nid = self.parent[nid]
        return out[::-1]
