"""The report's high-level trajectory planner: A* over a torso (x, y, yaw) lattice (section 2.4).

- **Lattice.** States are ``(x0 + i*dx, y0 + j*dy, yaw0 + k*dyaw)`` anchored at the start
  pose, ``i, j`` covering the world region and ``k`` the full turn (``360 / dyaw_deg`` yaw
  bins, wrapping). A state is one integer id ``(k * ny + j) * nx + i``.
- **Successors (Algorithm 1).** Every combination of ``{-1, 0, +1}`` steps of dx, dy and
  dyaw except staying put: 26 moves. Zero components are included (8-connected in x, y,
  plus yaw), otherwise no straight line along an axis would exist.
- **Cost (Algorithm 2).** Entering state q costs ``w_g * (foot cost(q) + step_weight * |move|)``
  with the foot cost of ``traversability.Traversability`` (sum of the cost map under the
  four base-state feet; ``inf`` when untraversable) and ``|move|`` the move's length in the
  metric ``sqrt(w_x dx^2 + w_y dy^2 + w_yaw dyaw^2)``. The report leaves "step-cost"
  unspecified; a length-proportional one makes straight lines the optimum on flat ground,
  and makes the heuristic admissible. *(Addition)* a move also costs
  ``w_g * w_crab * xy length * sin^2(crab angle)``, the angle between its direction and the
  heading halfway through it: with the foot plane's side slope costed (traversability), a
  route would otherwise turn the torso to face a slope and walk sideways along it; and
  ``w_g * w_turn * |dyaw|`` (radians), so the heading does not wiggle (see
  ``_plane_move_costs``).
- **Heuristic (Algorithm 3).** ``w_h * sqrt(w_x dx^2 + w_y dy^2 + w_yaw dyaw^2)`` to the
  goal, yaw wrapped to ±pi. With ``w_h <= w_g * step_weight`` it is admissible and
  consistent (the foot costs are >= 0, and the metric obeys the triangle inequality),
  so A* returns the optimal lattice path; the report's 1.0 / 1.0 satisfy this.
- **Goal (Algorithm 4).** The first popped state whose error (the heuristic's distance,
  unweighted by w_h) is below ``goal_threshold``; the exact goal pose is appended.

Rejections (``BodyPath.rejections``, the row's ``body_rejections``; ``BODY_REJECTIONS``):
every successor of an expanded state the search turned down, once per (state, move) as the
loop meets it: one it cannot enter, under the rule that makes it untraversable (``region``
for the lattice's border and feet off the map, then ``unknown``, ``cost``, ``height_spread``,
``reach``, ``body_clearance``: ``Traversability.reasons``), and a traversable one whose
heuristic bound is inf as ``dead_end`` (rare: the bounds are consistent and the moves
symmetric, so a traversable neighbour of an expanded state has a finite bound; but a plan
whose start the bound proves cut off fails before searching with ``dead_end`` 1); ``budget``
is 1 when the search ran out of ``max_expansions`` or ``time_budget_s`` (heuristic=auto's
switch to the exact bound is not).
The loop itself is unchanged: the states it expands are recorded by the goal test and their
successors classified in numpy after the search (``_RejectionCounter``).

Speed: the foot cost of every lattice state is computed up front in one vectorised pass
(``Traversability.cost_grid``), the lattice carries a one-state border of untraversable
states so a successor is one addition of a precomputed offset, and the heuristic and goal
error are tables over the lattice; the search is ``planning.search.astar`` given the moves as
``LatticeMoves`` (offsets and cost tables read through memoryviews: no per-expansion numpy
call, no Python list of the whole lattice).

Heuristics (``heuristic``; with the default weights all are admissible and consistent, so
all return the same optimal cost; they differ in expansions and in set-up time):

- ``report``: Algorithm 3 alone.
- ``terrain`` (an addition): the larger of Algorithm 3's value and a 2-D Dijkstra
  cost-to-go over the x-y cells, each entered at its cheapest yaw (scipy, a few ms). It sees
  walls (a walled-off goal fails before any search) and is exact on flat ground, but taking
  each cell's best yaw for free underestimates rough ground by ~10-15 %: 30k expansions on
  ``world=fractal``.
- ``lattice`` (an addition): the exact cost-to-go of every lattice state, as A* counts it
  (one Dijkstra over the whole 3-D lattice graph, in C), so A* expands little more than the
  path itself; that Dijkstra costs about as much as the rest of the plan together.
- ``auto`` (default): ``terrain`` for up to ``auto_expansions`` expansions, enough on open
  ground; a search not done by then restarts with ``lattice``, folded when the footprint
  is symmetric (robosimian's and a1's are under a half turn: yaw ``k`` and ``k + 8`` put
  the feet on the same four points, so one Dijkstra over half the lattice serves both; see
  ``_folded_bound``). The reported expansions are the two searches' sum. (On a lattice
  above ``lattice_bound_max_states`` it is ``terrain``.)

Where the time goes (``benchmarks/bench_body.py``; obstacle world, 33 ms on this 2-core
machine): the foot cost of every state ~5 ms (strided map views, half the yaws), the 2-D
bound ~3 ms, the folded exact bound ~15 ms (12 of them scipy's Dijkstra over ~0.5M edges),
the two searches ~6 ms. The lattice stops where no yaw can put all four feet on the map
(``Traversability.footprint_region``): those states are untraversable anyway, and leaving
them out saves a quarter of the lattice.
"""

from __future__ import annotations

import itertools
import math
import time
from collections import defaultdict
from dataclasses import dataclass, replace

import numpy as np

from quadnav.errors import ConfigError, StageFailure
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.body.base import BODY_REJECTIONS, BodyPath, BodyPlanner
from quadnav.planning.body.traversability import (
    StateCostConfig,
    Traversability,
    check_number,
    wrap_angle,
)
from quadnav.planning.search import (
    EXPANSION_BUDGET,
    TIME_BUDGET,
    LatticeMoves,
    SearchResult,
    astar,
)
from quadnav.world.world import Pose2, Region

# the 26 moves of Algorithm 1: every (di, dj, dk) in {-1, 0, 1}^3 but (0, 0, 0)
MOVES = np.array(
    [
        (di, dj, dk)
        for dk in (-1, 0, 1)
        for dj in (-1, 0, 1)
        for di in (-1, 0, 1)
        if (di, dj, dk) != (0, 0, 0)
    ],
    dtype=np.int64,
)
HEURISTICS = ("report", "terrain", "lattice", "auto")


@dataclass
class AStarBodyPlannerConfig(StateCostConfig):
    """``planner/body=astar`` (conf/planner/body/astar.yaml documents each key)."""

    dx: float = 0.1  # lattice step in x (m)
    dy: float = 0.1  # lattice step in y (m)
    dyaw_deg: float = 22.5  # lattice step in yaw (degrees); 360 / dyaw_deg must be an integer
    w_h: float = 1.0  # the report's heuristic weight
    goal_threshold: float = 0.25  # goal reached when the metric error is below this
    max_expansions: int = 500_000  # expansion budget, then no_body_path
    time_budget_s: float = 20.0  # wall-clock budget, then no_body_path
    heuristic: str = "auto"  # report (Algorithm 3), terrain, lattice or auto: see the docstring
    auto_expansions: int = 250  # heuristic=auto: terrain-bound expansions before the exact bound
    w_crab: float = 2.0  # cost per metre of x-y move times sin^2(move direction - heading)
    w_turn: float = 5.0  # cost per radian of yaw change
    max_lattice_states: int = 20_000_000  # refuse lattices bigger than this (memory)
    lattice_bound_max_states: int = 3_000_000  # the exact bound's graph: ~300 bytes per state

    def __post_init__(self) -> None:
        super().__post_init__()
        check_number("dx", self.dx, "metres")
        check_number("dy", self.dy, "metres")
        check_number("dyaw_deg", self.dyaw_deg, "degrees")
        bins = 360.0 / self.dyaw_deg
        if abs(bins - round(bins)) > 1e-6 or round(bins) < 1:
            raise ConfigError(
                f"planner.body.dyaw_deg={self.dyaw_deg}: 360 / dyaw_deg must be a whole number "
                "of yaw bins (e.g. 22.5, 30, 45, 90)"
            )
        check_number("w_h", self.w_h, "weight", strict=False)
        check_number("w_crab", self.w_crab, "weight", strict=False)
        check_number("w_turn", self.w_turn, "weight", strict=False)
        check_number("goal_threshold", self.goal_threshold, "metric units")
        check_number("max_expansions", self.max_expansions, "expansions", minimum=1, strict=False)
        check_number("time_budget_s", self.time_budget_s, "seconds")
        check_number("auto_expansions", self.auto_expansions, "expansions", strict=False)
        self.auto_expansions = int(self.auto_expansions)
        check_number("lattice_bound_max_states", self.lattice_bound_max_states, "states")
        if self.heuristic not in HEURISTICS:
            raise ConfigError(
                f"planner.body.heuristic={self.heuristic}: must be one of {', '.join(HEURISTICS)}"
            )
        check_number(
            "max_lattice_states", self.max_lattice_states, "states", minimum=1, strict=False
        )
        self.max_expansions = int(self.max_expansions)

    @property
    def n_yaw(self) -> int:
        return int(round(360.0 / self.dyaw_deg))


@dataclass(frozen=True)
class Lattice:
    """The (x, y, yaw) lattice of one plan: axes anchored at the start pose.

    The x and y axes carry one extra state beyond the region on each side: the planner
    makes these border states untraversable, so successors never need a bounds test.
    """

    xs: np.ndarray  # (nx,) world x of column i
    ys: np.ndarray  # (ny,)
    yaws: np.ndarray  # (n_yaw,) unwrapped yaw of bin k (start yaw + k * dyaw)

    @classmethod
    def around(cls, start: Pose2, region: Region, dx: float, dy: float, n_yaw: int) -> Lattice:
        xmin, ymin, xmax, ymax = region

        def axis(s: float, lo: float, hi: float, d: float) -> np.ndarray:
            below = int(math.floor((s - lo) / d + 1e-9))
            above = int(math.floor((hi - s) / d + 1e-9))
            return s + d * np.arange(-below - 1, above + 2)

        yaws = start[2] + (2 * np.pi / n_yaw) * np.arange(n_yaw)
        return cls(axis(start[0], xmin, xmax, dx), axis(start[1], ymin, ymax, dy), yaws)

    @property
    def shape(self) -> tuple[int, int, int]:
        return len(self.yaws), len(self.ys), len(self.xs)

    @property
    def size(self) -> int:
        return len(self.yaws) * len(self.ys) * len(self.xs)

    def ids(self, i, j, k) -> np.ndarray:
        return (np.asarray(k) * len(self.ys) + j) * len(self.xs) + i

    def ijk(self, ids) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        k, rest = np.divmod(np.asarray(ids), len(self.ys) * len(self.xs))
        j, i = np.divmod(rest, len(self.xs))
        return i, j, k

    def poses(self, ids) -> np.ndarray:
        i, j, k = self.ijk(ids)
        return np.column_stack([self.xs[i], self.ys[j], self.yaws[k]])

    def index_of(self, pose: Pose2) -> int:
        """Id of the lattice state nearest to ``pose`` (clipped to the lattice)."""
        n_yaw, ny, nx = self.shape
        dx = self.xs[1] - self.xs[0] if nx > 1 else 1.0
        dy = self.ys[1] - self.ys[0] if ny > 1 else 1.0
        i = int(np.clip(np.rint((pose[0] - self.xs[0]) / dx), 0, nx - 1))
        j = int(np.clip(np.rint((pose[1] - self.ys[0]) / dy), 0, ny - 1))
        k = int(np.rint(wrap_angle(pose[2] - self.yaws[0]) / (2 * np.pi / n_yaw))) % n_yaw
        return int(self.ids(i, j, k))


class AStarBodyPlanner(BodyPlanner):
    """The report's A* body planner; keyword arguments are ``AStarBodyPlannerConfig``'s."""

    def __init__(self, **params) -> None:
        self.cfg = AStarBodyPlannerConfig(**params)

    def plan(
        self, maps: TerrainMaps, region: Region, base_state: np.ndarray, start: Pose2, goal: Pose2
    ) -> BodyPath:
        t0 = time.perf_counter()
        cfg = self.cfg
        start = tuple(float(v) for v in start)
        goal = tuple(float(v) for v in goal)
        trav = cfg.traversability(maps, base_state)
        end_cost = trav.check_endpoints(start, goal, t0)
        rejected = dict.fromkeys(BODY_REJECTIONS, 0)  # successors turned down, per rule
        # no lattice state beyond where the feet can all be on the map (they would all be
        # untraversable): the same plan on ~1/3 fewer states
        yaws = start[2] + math.radians(cfg.dyaw_deg) * np.arange(cfg.n_yaw)
        region = trav.footprint_region(region, yaws)
        lat = Lattice.around(start, region, cfg.dx, cfg.dy, cfg.n_yaw)
        if lat.size > cfg.max_lattice_states:
            raise ConfigError(
                f"planner.body: the lattice has {lat.size} states > max_lattice_states="
                f"{cfg.max_lattice_states}; raise dx, dy or dyaw_deg, or max_lattice_states"
            )
        exact_fits = lat.size <= cfg.lattice_bound_max_states
        if cfg.heuristic == "lattice" and not exact_fits:
            raise ConfigError(
                f"planner.body: the lattice has {lat.size} states > lattice_bound_max_states="
                f"{cfg.lattice_bound_max_states} (the exact bound's graph would not fit in "
                "memory); use heuristic=auto or terrain, or coarsen the lattice"
            )
        err = self._goal_error(lat, goal)
        if err.min() >= cfg.goal_threshold:
            raise StageFailure(
                "no_body_path",
                f"no lattice state lies within goal_threshold={cfg.goal_threshold} of the goal "
                f"(closest {float(err.min()):.3g}); raise goal_threshold or refine the lattice",
                hl_search_s=time.perf_counter() - t0,
                hl_expansions=0,
                body_rejections=dict(rejected),
            )
        foot_cost = trav.cost_grid(lat.xs, lat.ys, lat.yaws)
        foot_cost[:, [0, -1], :] = np.inf  # the border outside the region
        foot_cost[:, :, [0, -1]] = np.inf
        h = cfg.w_h * err
        with np.errstate(invalid="ignore"):  # w_g = 0 times inf
            entry = np.where(np.isfinite(foot_cost), cfg.w_g * foot_cost, np.inf).ravel()
        bounded = cfg.w_h > 0  # (w_h = 0 is Dijkstra: no bound)
        if bounded and cfg.heuristic in ("terrain", "auto"):
            bound = cfg.w_h * self._terrain_bound(lat, foot_cost, goal)  # (ny, nx), every yaw
            h = np.maximum(h.reshape(lat.shape), bound[None]).ravel()
        elif bounded and cfg.heuristic == "lattice":
            h = np.maximum(h, cfg.w_h * self._lattice_bound(lat, entry, err))
        s0 = lat.index_of(start)
        offsets = self._offsets(lat)
        counter = _RejectionCounter(lat, trav, entry, offsets, rejected)

        def check_reachable(h: np.ndarray, expansions: int) -> None:
            if not math.isfinite(h[s0]):  # the bounds see walls: fail before searching
                counter.finish()
                rejected["dead_end"] += 1  # the start itself, cut off from the goal
                raise StageFailure(
                    "no_body_path",
                    f"the goal is cut off: no chain of traversable states joins start and goal "
                    f"(bound of heuristic={cfg.heuristic})",
                    hl_search_s=time.perf_counter() - t0,
                    hl_expansions=expansions,
                    body_rejections=dict(rejected),
                )

        check_reachable(h, 0)
        goals = np.flatnonzero(err < cfg.goal_threshold).tolist()
        moves = self._successors(lat, entry, offsets)

        def search(h: np.ndarray, max_expansions: int) -> SearchResult:
            left_s = max(cfg.time_budget_s - (time.perf_counter() - t0), 0.0)
            # the goal test, which also records the states it is asked about: 1 for a goal
            # state, else 0, inserted (C: defaultdict(int)). The search asks once per popped
            # state, just before expanding it, so the first `expansions` keys after the goals
            # are the states expanded; their successors are counted after the search, in
            # numpy (nothing added per successor in the loop)
            tested = defaultdict(int, dict.fromkeys(goals, 1))
            result = astar(s0, moves, h, tested.__getitem__, lat.size, max_expansions, left_s)
            n = len(goals)
            counter.add(h, list(itertools.islice(tested, n, n + result.expansions)))
            return result

        switch = exact_fits and cfg.max_expansions > cfg.auto_expansions
        if bounded and cfg.heuristic == "auto" and switch:
            # the cheap terrain bound first; a search it does not finish soon restarts with
            # the exact bound (both optimal: the same cost, far fewer expansions in all;
            # on a lattice too big for the exact bound, auto is terrain)
            result = search(h, cfg.auto_expansions)
            if result.status == EXPANSION_BUDGET:
                spent = result.expansions
                fold = trav.yaw_symmetry(cfg.n_yaw)
                h = np.maximum(h, cfg.w_h * self._folded_bound(lat, entry, err, fold))
                check_reachable(h, spent)
                result = search(h, cfg.max_expansions - spent)
                result = replace(result, expansions=result.expansions + spent)
        else:
            result = search(h, cfg.max_expansions)
        counter.finish()
        if result.status in (EXPANSION_BUDGET, TIME_BUDGET):
            rejected["budget"] += 1
        if not result.found:
            why = {
                EXPANSION_BUDGET: f"max_expansions={cfg.max_expansions} ran out",
                TIME_BUDGET: f"time_budget_s={cfg.time_budget_s} ran out",
            }.get(result.status, "every reachable lattice state was expanded: the goal is cut off")
            raise StageFailure(
                "no_body_path",
                f"A* found no body path after {result.expansions} expansions: {why}",
                hl_search_s=time.perf_counter() - t0,
                hl_expansions=result.expansions,
                body_rejections=dict(rejected),
            )
        poses = lat.poses(result.path)
        cost = result.cost
        last = poses[-1]
        d = np.array([goal[0] - last[0], goal[1] - last[1], wrap_angle(goal[2] - last[2])])
        if np.any(np.abs(d) > 1e-9):
            step = math.sqrt(float(np.dot(cfg.metric, d * d)))
            cost += cfg.w_g * (float(end_cost[1]) + cfg.step_weight * step)
            poses = np.vstack([poses, goal])
        poses[:, 2] = wrap_angle(poses[:, 2])
        return BodyPath(
            poses, float(cost), result.expansions, time.perf_counter() - t0, dict(rejected)
        )

    def _goal_error(self, lat: Lattice, goal: Pose2) -> np.ndarray:
        """Algorithm 4's error of every lattice state, flat by id (the heuristic: w_h times it)."""
        cfg = self.cfg
        ex = cfg.w_x * (lat.xs - goal[0]) ** 2
        ey = cfg.w_y * (lat.ys - goal[1]) ** 2
        eyaw = cfg.w_yaw * wrap_angle(lat.yaws - goal[2]) ** 2
        return np.sqrt(eyaw[:, None, None] + ey[None, :, None] + ex[None, None, :]).ravel()

    def _move_costs(self) -> tuple[np.ndarray, np.ndarray]:
        """(metric length of each of the 26 moves, its x-y part)."""
        cfg = self.cfg
        dxy2 = cfg.w_x * (MOVES[:, 0] * cfg.dx) ** 2 + cfg.w_y * (MOVES[:, 1] * cfg.dy) ** 2
        dyaw2 = cfg.w_yaw * (MOVES[:, 2] * math.radians(cfg.dyaw_deg)) ** 2
        return np.sqrt(dxy2 + dyaw2), np.sqrt(dxy2)

    def _plane_move_costs(self, lat: Lattice) -> np.ndarray:
        """``(n_yaw, 26)``: what each move costs from each yaw plane, entry cost aside:
        ``w_g * (step_weight * |move| + w_crab * xy length * sin^2(crab) + w_turn * |dyaw|)``,
        the crab angle
        being the move's x-y direction against the heading halfway through the move. sin^2
        is the same a half turn apart: walking backwards is not crabbing, and the cost keeps
        the half-turn symmetry the folded bound uses."""
        cfg = self.cfg
        length, xy = self._move_costs()
        cost = np.broadcast_to(cfg.step_weight * length, (len(lat.yaws), len(MOVES))).copy()
        if cfg.w_crab > 0:
            heading = lat.yaws[:, None] + 0.5 * math.radians(cfg.dyaw_deg) * MOVES[:, 2]
            direction = np.arctan2(MOVES[:, 1] * cfg.dy, MOVES[:, 0] * cfg.dx)
            cost += cfg.w_crab * xy * np.sin(direction - heading) ** 2
        # turning: the metric's yaw term alone makes a 22.5 degree turn cost 0.39, four
        # lattice steps, so routes wiggle their heading with every cheaper foothold, and a
        # stance that turns 45 degrees in 0.2 m leaves the crawl few torso positions
        cost += cfg.w_turn * math.radians(cfg.dyaw_deg) * np.abs(MOVES[:, 2])
        return cfg.w_g * cost

    @staticmethod
    def _offsets(lat: Lattice) -> np.ndarray:
        """``(n_yaw, 26)``: the id offset of each move from a state in yaw bin k (the yaw
        wraps, x and y never leave the lattice from a traversable state thanks to the
        untraversable border)."""
        n_yaw, ny, nx = lat.shape
        k = np.arange(n_yaw)[:, None]
        return ((k + MOVES[:, 2]) % n_yaw - k) * (ny * nx) + MOVES[:, 1] * nx + MOVES[:, 0]

    def _successors(
        self, lat: Lattice, entry: np.ndarray, offsets: np.ndarray | None = None
    ) -> LatticeMoves:
        """The 26 moves as id offsets per yaw plane (``offsets``, default ``_offsets``);
        ``entry`` is w_g * foot cost by id."""
        offsets = self._offsets(lat) if offsets is None else offsets
        move_cost = self._plane_move_costs(lat)
        group = lat.shape[1] * lat.shape[2]
        return LatticeMoves(offsets.tolist(), move_cost.tolist(), entry, group)

    def _terrain_bound(self, lat: Lattice, foot_cost: np.ndarray, goal: Pose2) -> np.ndarray:
        """(ny, nx) lower bound on the cost-to-go: Dijkstra over x-y cells, each entered at
        its cheapest yaw, with the moves' x-y length (both never exceed the 3-D costs)."""
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import dijkstra

        cfg = self.cfg
        n_yaw, ny, nx = lat.shape
        cheapest = foot_cost.min(axis=0)
        flat = np.arange(ny * nx).reshape(ny, nx)
        rows, cols, weights = [], [], []
        for di, dj in [(di, dj) for dj in (-1, 0, 1) for di in (-1, 0, 1) if (di, dj) != (0, 0)]:
            step = math.sqrt(cfg.w_x * (di * cfg.dx) ** 2 + cfg.w_y * (dj * cfg.dy) ** 2)
            src = flat[max(0, -dj) : ny - max(0, dj), max(0, -di) : nx - max(0, di)]
            dst = src + dj * nx + di
            c = cheapest.ravel()[dst]
            ok = np.isfinite(c)
            # reversed edges (dst -> src), so one Dijkstra from the goal gives cost-to-go;
            # a tiny floor keeps zero-cost edges (scipy drops explicit zeros)
            w = cfg.w_g * (c[ok] + cfg.step_weight * step)
            rows.append(dst[ok])
            cols.append(src[ok])
            weights.append(np.maximum(w, 1e-12))
        graph = coo_matrix(
            (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))),
            shape=(ny * nx, ny * nx),
        ).tocsr()
        gx, gy = np.meshgrid(lat.xs, lat.ys)
        near = np.sqrt(cfg.w_x * (gx - goal[0]) ** 2 + cfg.w_y * (gy - goal[1]) ** 2)
        goals = np.flatnonzero(near.ravel() < cfg.goal_threshold)
        if len(goals) == 0:
            return np.zeros((ny, nx))
        dist = dijkstra(graph, directed=True, indices=goals, min_only=True)
        slack = 1e-12 * ny * nx  # undo the floors' largest possible sum
        return np.where(np.isfinite(dist), np.maximum(dist - slack, 0.0), np.inf).reshape(ny, nx)

    def _folded_bound(
        self, lat: Lattice, entry: np.ndarray, err: np.ndarray, fold: int
    ) -> np.ndarray:
        """``_lattice_bound`` on the lattice with the yaw bins ``k`` and ``k + n_yaw / fold``
        made one state (a ``fold``-fold symmetric footprint: ``Traversability.yaw_symmetry``):
        ``1 / fold`` of the work, and still a consistent lower bound, since every lattice
        path maps onto the folded one at the same cost (its states take the cheaper entry of
        the states they stand for). It is exact except that it counts the goal reached in any
        of the symmetric headings, which the goal error tells apart."""
        if fold == 1:
            return self._lattice_bound(lat, entry, err)
        n_yaw = lat.shape[0]
        q = n_yaw // fold
        folded = Lattice(lat.xs, lat.ys, lat.yaws[:q])
        cheapest = entry.reshape(fold, q, -1).min(axis=0).ravel()
        nearest = err.reshape(fold, q, -1).min(axis=0).ravel()
        # (the moves' costs too: the crab cost repeats a half turn apart, not a quarter)
        moves = self._plane_move_costs(lat).reshape(fold, q, -1).min(axis=0)
        return np.tile(self._lattice_bound(folded, cheapest, nearest, moves), fold)

    def _lattice_bound(
        self,
        lat: Lattice,
        entry: np.ndarray,
        err: np.ndarray,
        plane_moves: np.ndarray | None = None,
    ) -> np.ndarray:
        """The exact cost-to-go of every lattice state (flat by id), as A* counts it: the
        cheapest path to a goal state ``q`` plus ``err[q]`` (the heuristic A* ends on, when
        w_h = 1). One Dijkstra (scipy, C) over the reversed lattice graph from a source
        joined to each goal state ``q`` by an edge of ``err[q]``; ``entry`` is w_g * foot cost.

        The graph is built straight in CSR form: row ``v`` holds the 26 predecessors ``u`` of
        a traversable state ``v`` (``u`` + move = ``v``), each edge costing what entering
        ``v`` by that move costs, so the rows are one (traversable states, 26) array.
        ``plane_moves`` ``(n_yaw, 26)``: the moves' costs from each yaw plane (default
        ``_plane_move_costs``).
        """
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import dijkstra

        n_yaw, ny, nx = lat.shape
        plane, n = ny * nx, lat.size
        k = np.arange(n_yaw)[:, None]
        back = ((k - MOVES[:, 2]) % n_yaw - k) * plane - MOVES[:, 1] * nx - MOVES[:, 0]
        if plane_moves is None:
            plane_moves = self._plane_move_costs(lat)
        # the edge into v (plane kk) by move m starts in plane (kk - dk_m): its cost row
        into = plane_moves[(k - MOVES[:, 2]) % n_yaw, np.arange(len(MOVES))]  # (n_yaw, 26)
        index = np.int32 if (n + 1) * len(MOVES) < 2**31 else np.int64
        v = np.flatnonzero(np.isfinite(entry)).astype(index)
        goals = np.flatnonzero(err < self.cfg.goal_threshold).astype(index)
        m, n_moves = len(v), len(MOVES)
        cols = np.empty(m * n_moves + len(goals), dtype=index)
        w = np.empty(len(cols))
        # row blocks per yaw plane (ids are sorted, so a plane's states are contiguous and
        # share one offset row): broadcast sums, no gathers
        lo = np.searchsorted(v, np.arange(n_yaw + 1) * plane)
        for kk in range(n_yaw):
            a, b = lo[kk] * n_moves, lo[kk + 1] * n_moves
            vk = v[lo[kk] : lo[kk + 1], None]
            np.add(vk, back[kk].astype(index), out=cols[a:b].reshape(-1, n_moves))
            np.add(entry[vk], into[kk], out=w[a:b].reshape(-1, n_moves))
        cols[m * n_moves :] = goals
        w[m * n_moves :] = err[goals]
        # a tiny floor keeps zero-cost edges (scipy drops explicit zeros); undone below.
        # Moves all cost > 0 unless step_weight or w_g is 0: then only the goal edges need it
        floor = 1e-12
        tail = w[m * n_moves if into.min() > floor else 0 :]
        np.maximum(tail, floor, out=tail)
        counts = np.zeros(n + 1, dtype=index)
        counts[v] = n_moves
        counts[n] = len(goals)  # the source, node n
        indptr = np.zeros(n + 2, dtype=index)
        np.cumsum(counts, out=indptr[1:])
        graph = csr_matrix((w, cols, indptr), shape=(n + 1, n + 1))
        dist = dijkstra(graph, directed=True, indices=n)[:n]
        slack = floor * (n + 1)  # the floors' largest possible sum
        return np.where(np.isfinite(dist), np.maximum(dist - slack, 0.0), np.inf)


_CHUNK = 16_384  # expanded states per numpy pass of _RejectionCounter.add (26 successors each)


class _RejectionCounter:
    """The successors the searches of one plan turned down from the states they expanded,
    into ``counts`` (BODY_REJECTIONS names), each (state, move) pair once, as the loop met
    it: a successor it could not enter (``entry`` inf) under the rule that makes it
    untraversable (``region`` on the lattice's border, else ``Traversability.reasons``), and
    a traversable one whose heuristic is inf (the bound proves it cut off from the goal) as
    ``dead_end``. Vectorised: a few numpy calls per ``_CHUNK`` expansions, the rules
    evaluated once per distinct refused state, in ``finish``."""

    def __init__(
        self,
        lat: Lattice,
        trav: Traversability,
        entry: np.ndarray,
        offsets: np.ndarray,
        counts: dict,
    ) -> None:
        self.lat, self.trav, self.entry = lat, trav, entry
        self.offsets, self.counts = offsets, counts
        self.refused: list[np.ndarray] = []

    def add(self, h: np.ndarray, expanded: list[int]) -> None:
        """The successors of the ``expanded`` states of one search with heuristic ``h``."""
        plane = self.lat.shape[1] * self.lat.shape[2]
        ids = np.asarray(expanded, dtype=np.int64)
        # dead ends: h gathered per successor; or, for a search with more successors than a
        # quarter of the lattice, the lattice's dead ends found first (often none at all)
        dead, any_dead = None, True
        if 4 * len(ids) * len(MOVES) > len(h):
            dead = np.isinf(h) & np.isfinite(self.entry)
            any_dead = bool(dead.any())
        for a in range(0, len(ids), _CHUNK):
            e = ids[a : a + _CHUNK]
            t = (e[:, None] + self.offsets[e // plane]).ravel()
            refused = self.entry[t] == np.inf
            if dead is None:
                self.counts["dead_end"] += int(np.count_nonzero(~refused & (h[t] == np.inf)))
            elif any_dead:
                self.counts["dead_end"] += int(np.count_nonzero(dead[t]))
            self.refused.append(t[refused])

    def finish(self) -> dict:
        """Classify the refused successors into ``counts`` (once; later calls add nothing)."""
        refused, self.refused = self.refused, []
        refused = np.concatenate(refused) if refused else np.zeros(0, np.int64)
        if len(refused) == 0:
            return self.counts
        _, ny, nx = self.lat.shape
        states, back = np.unique(refused, return_inverse=True)
        i, j, _ = self.lat.ijk(states)
        code = np.full(len(states), BODY_REJECTIONS.index("region"), dtype=np.int64)
        inner = (i > 0) & (i < nx - 1) & (j > 0) & (j < ny - 1)
        poses = self.lat.poses(states[inner])
        why = self.trav.reasons(poses[:, 0], poses[:, 1], poses[:, 2])
        # the lattice's cost (strided map views) and ``reasons`` (value_at) agree to
        # rounding: a state exactly at a threshold could fall on the other side; its
        # bilinear foot cost is the likeliest
        why[why < 0] = BODY_REJECTIONS.index("cost")
        code[inner] = why
        n = np.bincount(code[back.ravel()], minlength=len(BODY_REJECTIONS))
        for name, k in zip(BODY_REJECTIONS, n.tolist(), strict=True):
            self.counts[name] += k
        return self.counts
