"""The body path by OMPL (``planner/body=ompl``): the sampling-based peer of the report's A*.

The problem is the A*'s: an SE(2) state space bounded by the world region; a state is
valid when ``Traversability.cost_one`` is finite (the same feet, cost threshold, height
spread and clearance tests); the optimisation objective integrates the same state cost
along the path, ``w_g * (foot cost / reference_step_m + step_weight)`` per metre, so a
segment of one lattice step costs what the A* charges for it (``objective: path_length``
uses OMPL's path length instead). RRTConnect (the default) ignores the objective and
stops at its first solution; RRTstar, PRMstar and BITstar optimise it for the whole time
limit. The solution is simplified, interpolated to about ``reference_step_m`` between
states, and its cost reported with ``traversability.path_cost``, the A*'s own measure.

The validity checker counts the states it refuses by the rule that refuses them
(``Traversability.cost_one``'s ``counts``: region, unknown, cost, height_spread, reach,
body_clearance; ``BodyPath.rejections``), and ``budget`` is 1 when the time limit ran out
without an exact solution. OMPL also calls the checker on states it made itself (motion
checks, the simplifier): every refusal counts.

Sampling is seeded with ``seed`` (``ompl.util.RNG.setSeed`` before every plan), so a plan
is reproducible.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from quadnav.errors import ConfigError, StageFailure
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.body.base import BODY_REJECTIONS, BodyPath, BodyPlanner
from quadnav.planning.body.traversability import (
    StateCostConfig,
    Traversability,
    check_number,
    path_cost,
    wrap_angle,
)
from quadnav.world.world import Pose2, Region

PLANNERS = ("RRTConnect", "RRTstar", "PRMstar", "BITstar")
OBJECTIVES = ("state_cost", "path_length")
# planners whose solve() evaluates path costs in a second thread (OMPL's PRM family checks for
# a solution beside the roadmap's growth): with the Python state-cost objective that thread
# waits for the GIL, which solve() holds as it joins it at the end, and the run hangs for
# good (found on PRMstar: 3 minutes at 0 % CPU, where the limit was 1 s)
THREADED = ("PRMstar",)


@dataclass
class OmplBodyPlannerConfig(StateCostConfig):
    """``planner/body=ompl`` (conf/planner/body/ompl.yaml documents each key)."""

    planner: str = "RRTConnect"  # one of PLANNERS
    time_limit_s: float = 1.0  # planning time (RRTConnect stops at its first solution)
    objective: str = "state_cost"  # one of OBJECTIVES
    simplify: bool = True  # OMPL's path simplifier after solving
    simplify_time_s: float = (
        0.0  # simplifier time limit (0 = until it stops improving: deterministic)
    )
    reference_step_m: float = 0.1  # interpolation spacing and the cost's length unit (m)
    check_resolution_m: float = 0.02  # motion validity checked every this many metres
    seed: int = 0  # OMPL's RNG seed

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.planner not in PLANNERS:
            raise ConfigError(
                f"planner.body.planner={self.planner}: must be one of {', '.join(PLANNERS)}"
            )
        if self.objective not in OBJECTIVES:
            raise ConfigError(
                f"planner.body.objective={self.objective}: must be one of {', '.join(OBJECTIVES)}"
            )
        if self.planner in THREADED and self.objective == "state_cost":
            raise ConfigError(
                f"planner.body.planner={self.planner} with objective=state_cost: OMPL's "
                f"{self.planner} evaluates path costs in a second thread, which cannot call "
                "quadnav's Python state cost while solve() holds Python's lock (the run would "
                "hang); use planner.body.objective=path_length with it, or another planner"
            )
        check_number("time_limit_s", self.time_limit_s, "seconds")
        check_number("simplify_time_s", self.simplify_time_s, "seconds", strict=False)
        check_number("reference_step_m", self.reference_step_m, "metres")
        check_number("check_resolution_m", self.check_resolution_m, "metres")
        try:
            self.seed = int(self.seed)
        except (TypeError, ValueError) as exc:
            raise ConfigError(f"planner.body.seed={self.seed}: must be an integer") from exc


class OmplBodyPlanner(BodyPlanner):
    """OMPL body planner; keyword arguments are ``OmplBodyPlannerConfig``'s."""

    def __init__(self, **params) -> None:
        self.cfg = OmplBodyPlannerConfig(**params)

    def plan(
        self, maps: TerrainMaps, region: Region, base_state: np.ndarray, start: Pose2, goal: Pose2
    ) -> BodyPath:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou

        t0 = time.perf_counter()
        cfg = self.cfg
        start = tuple(float(v) for v in start)
        goal = tuple(float(v) for v in goal)
        trav = cfg.traversability(maps, base_state)
        trav.check_endpoints(start, goal, t0)
        _seed(ou, cfg.seed)
        space = ob.SE2StateSpace()
        bounds = ob.RealVectorBounds(2)
        xmin, ymin, xmax, ymax = region
        bounds.setLow(0, xmin)
        bounds.setHigh(0, xmax)
        bounds.setLow(1, ymin)
        bounds.setHigh(1, ymax)
        space.setBounds(bounds)
        ss = og.SimpleSetup(space)
        cost_one = trav.cost_one
        n_checks = [0]
        # the states the validity checker refused, per rule (cost_one counts them)
        rejected = dict.fromkeys(BODY_REJECTIONS, 0)

        def valid(state) -> bool:
            n_checks[0] += 1
            return cost_one(state.getX(), state.getY(), state.getYaw(), rejected) < math.inf

        ss.setStateValidityChecker(valid)
        si = ss.getSpaceInformation()
        si.setStateValidityCheckingResolution(
            min(1.0, cfg.check_resolution_m / space.getMaximumExtent())
        )
        objective = self._objective(ob, si, trav)
        ss.setOptimizationObjective(objective)
        s_state, g_state = space.allocState(), space.allocState()
        for st, pose in ((s_state, start), (g_state, goal)):
            st.setX(pose[0])
            st.setY(pose[1])
            st.setYaw(pose[2])
        ss.setStartAndGoalStates(s_state, g_state)
        ss.setPlanner(getattr(og, cfg.planner)(si))
        solved = ss.solve(cfg.time_limit_s)
        if not (solved and ss.haveExactSolutionPath()):
            rejected["budget"] += 1  # the time limit ran out without an exact solution
            raise StageFailure(
                "no_body_path",
                f"OMPL {cfg.planner} found no exact body path within time_limit_s="
                f"{cfg.time_limit_s} ({n_checks[0]} validity checks)",
                hl_search_s=time.perf_counter() - t0,
                hl_expansions=n_checks[0],
                body_rejections=dict(rejected),
            )
        if cfg.simplify:
            ss.simplifySolution(float(cfg.simplify_time_s))
        path = ss.getSolutionPath()
        poses = _interpolated(path, cfg.reference_step_m)
        poses[0], poses[-1] = start, goal  # exact (OMPL's states are the same up to rounding)
        poses[:, 2] = wrap_angle(poses[:, 2])
        cost = path_cost(trav, poses, cfg.w_g, cfg.step_weight, cfg.metric)
        if not math.isfinite(cost):
            # states between the checked ones can still fail: say so rather than hand on a bad
            # path (its untraversable states counted, by rule, with the checker's)
            trav.count_reasons(poses[:, 0], poses[:, 1], poses[:, 2], rejected)
            raise StageFailure(
                "no_body_path",
                "OMPL's interpolated path has an untraversable state; lower check_resolution_m",
                hl_search_s=time.perf_counter() - t0,
                hl_expansions=n_checks[0],
                body_rejections=dict(rejected),
            )
        # "expansions" of a sampling planner: its validity checks (its unit of search work)
        return BodyPath(poses, cost, n_checks[0], time.perf_counter() - t0, dict(rejected))

    def _objective(self, ob, si, trav: Traversability):
        cfg = self.cfg
        if cfg.objective == "path_length":
            return ob.PathLengthOptimizationObjective(si)
        per_m = cfg.w_g / cfg.reference_step_m
        w_g_step = cfg.w_g * cfg.step_weight
        cost_one = trav.cost_one

        class StateCost(ob.StateCostIntegralObjective):
            """The A*'s state cost per metre of path (integrated by OMPL)."""

            def __init__(self, si_) -> None:
                super().__init__(si_, True)

            def stateCost(self, state):  # noqa: N802 (OMPL's name)
                c = cost_one(state.getX(), state.getY(), state.getYaw())
                return ob.Cost(per_m * c + w_g_step if c < math.inf else math.inf)

        return StateCost(si)


def _seed(ou, seed: int) -> None:
    """Seed OMPL's sampling; silence its warning that sampling already started (the new
    seed still takes effect for the samplers created afterwards: a plan is reproducible)."""
    ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(int(seed) & 0xFFFFFFFF)
    finally:
        ou.setLogLevel(ou.LOG_WARN)  # OMPL's per-plan "Info:" lines are noise in a sweep


def _interpolated(path, step_m: float) -> np.ndarray:
    """The path's states as ``(n, 3)``, each segment cut into pieces of at most ``step_m``
    in x-y (linear in x, y; the shorter way round in yaw, as OMPL's SE(2) interpolates)."""
    states = np.array([[s.getX(), s.getY(), s.getYaw()] for s in path.getStates()])
    out = [states[:1]]
    for a, b in zip(states[:-1], states[1:], strict=True):
        n = max(1, int(math.ceil(math.hypot(*(b[:2] - a[:2])) / step_m - 1e-9)))
        t = (np.arange(1, n + 1) / n)[:, None]
        d = np.array([b[0] - a[0], b[1] - a[1], wrap_angle(b[2] - a[2])])
        out.append(a + t * d)
    return np.vstack(out)
