"""The report's step-sequence planner: A* over foothold indices (section 2.5, Algorithms 5-8).

A state is ``(i, j, k, l, leg_to_move)``: scatter-list indices of the four feet (limb order
1..4) and the limb that moves next. A successor moves that limb to a candidate foothold and
hands the turn to the next limb of the step order ([3, 2, 4, 1] by default).

The pieces, each in its own module:

- ``successors.StepModel``: the successors of a state, their validity and their cost
  (Algorithms 5, 6 and the rules added to them), scored for a whole batch of states in
  one vectorised pass;
- ``heuristic.StepHeuristic``: Algorithm 7's heuristic on the estimated torso, and the goal
  metric;
- ``search_loop.StepSearch``: the A* loop (pops, lazy judging, batches, inflation, budgets,
  and where a failed search stalled);
- this module: the planner's parameters, the start state and the plan it returns.

Where the search departs from the report (each departure has a switch):

- **Successors** (Algorithm 5) are only the footholds within the moving limb's reach of the
  desired foothold, from the scatter list's KD-tree (not a scan of the whole list). A
  candidate must pass State-Is-Kinematically-Valid (``validity.py``) and its height must be
  within ``max_height_diff_m`` of the terrain height under the desired foothold (a leg
  cannot reach further up or down; the cost map alone does not see a foothold on top of a
  wall next to the desired one).
- **Torso shift** (new; ``w_shift: 0`` reproduces the report): a move is kept only when
  the crawl gait can shift the torso for it, i.e. some point of the staying feet's
  triangle, shrunk by the robot's ``support_margin``, lies in all five range circles at
  the heading the gait will take (``validity.torso_can_shift``; the region
  ``gait.support_region.torso_target`` takes the centroid of), with each circle shrunk by
  its foot's vertical offset from the plane of the feet (``shift_3d``, the same 3-D reach
  as the gait's: ``reach_model.effective_range_radius``). Without it the search can
  pick a landing no torso position serves, the gait falls back to a target out of some
  limb's range, and the IK fails for a step or two (373 IK failures on
  ``world=fractal seed=1``, 0 with it). A finite ``w_shift`` makes such a move cost that
  much instead of forbidding it.
- **Limb clearance** (new; ``limb_clearance_m: false`` turns it off; null, the default,
  takes the robot's margin: 0.02 m for robosimian, scaled by nominal height for the
  others): the limb standing on a foothold must clear the terrain around it
  (``limb_clearance.py``), at the torso height and pitch the plane of the step's feet
  gives it (a rear knee drops over its foot as the torso pitches up a terrace). It runs
  before the torso shift: the cheaper test, it turns down as many candidates (the plan is
  the same in either order).
- **Torso pose** (new; ``pose_check: false`` turns it off): some torso height must serve
  the step the way the gait will ask (``pose_check.PoseCheck``): over the centre of the
  shift region, tilted to the plane of the feet, every limb of the step's waypoint inside
  its reach band by ``pose_slack_m`` and the torso and shoulders clear of the terrain.
  The circles above are sampled at the nominal height: on terraces a stance across three
  treads passed them and the walk failed its IK (issue 15). Where the 3-D circles refuse
  a step (they assume the torso at its nominal height over the plane of the feet), the
  centre of the flat circles' region may serve it instead: a torso raised over a tread's
  edge serves a foot below it, and the gait then takes that centre too.
- **Cost** (Algorithm 6): the hybrid cost parabola
  ``w_x (X_d - X)^2 + w_y (Y_d - Y)^2 + w_c C(X, Y)`` around the desired foothold
  ``(X_d, Y_d)``: the base-state foot when the torso is shifted along the body path from
  the path point closest to the estimated torso (``torso_estimate.py``). X is along and Y
  across the desired torso heading (the report's world axes when the robot heads along
  +x); a lower ``w_y`` makes a sideways dodge round a blocked foothold cheaper than an
  overshoot, which keeps the search narrow. The report shifts by dL. Then, as every limb's
  target is dL ahead of the *mean* of the feet, a crawl settles to steps of 8/5 dL, not
  the "end effector step distance" dL the report means. With ``phase_correction``
  (default) the shift is ``dL (1 - m/4)`` for the m-th limb of the cycle (m = 0..3), which
  takes out the advance of the mean the cycle's earlier steps made: every step is dL and
  the stance is square again after each cycle.
- **Turn limit** (new; ``turn_limit: false`` reproduces the report): the desired heading
  turns at most the angle that moves the farthest base-state foot by dL from the torso's
  current heading. A lattice body path turns 22.5 degrees per 0.1 m, and a turned start
  turns on the spot: desired footholds at the path's heading asked one step for the whole
  turn, no torso shift served it, and the search dead-ended (2 of the terrain suite's 10
  flat starts) or ran out of time.
- **Stability** (new; ``w_stability = 0`` reproduces the report): the report notes that its
  desired footholds ignore the other feet and the gait. A successor pays
  ``w_stability * max(0, stability_target_m - margin)``, where margin is the signed distance
  of the torso's planned position inside the triangle of the three feet that hold the
  robot while the next limb swings (``stability.stance_margin``: the support triangle's
  centroid, where the crawl gait puts the torso, or the estimated torso). A hinge, not a
  reward: stances with a wide enough triangle cost nothing, so the search stays as greedy
  as the report's. The plan reports the minimum margin over the stances it swings a limb
  from.
- **Heuristic** (Algorithm 7's form on the estimated torso pose; ``heuristic.py``): the
  body path left, not the straight distance to the goal, weighted by the step cost per
  metre still ahead.
- **Goal** (Algorithms 4, 8): the weighted error to the goal pose below
  ``goal_threshold``; with ``full_cycle_goal`` (default) only after whole cycles (the next
  limb is the first of the step order), so the robot ends standing square on its footholds.
- **Batches** (new; ``expand_batch: 1`` is plain A*): once the search stalls (a plateau of
  f: a tight passage, a dead end to back out of), the loop pops up to ``expand_batch``
  states of lowest f and expands them together, so the array work of scoring their
  successors is done in one pass instead of one per state (~2.5x less per state at 8).
- **Lazy checks** (new; ``lazy_checks: false`` judges every successor as it is scored): the
  costly rules (limb clearance, torso shift, torso pose: most of a successor's price) judge
  a successor only when the search pops it, with the next ``check_ahead`` open ones in the
  same pass. While the search makes progress it pops about one successor per expansion
  of the ~20 it scored; once it stalls, or where the rules turn most popped ones down (a
  terrace's riser), it judges whole expansions at once again, the cheaper way there. The
  plan is the same either way (a test pins it); the step search takes 10-40 % less CPU
  on the terrain suite's worlds (``benchmarks/bench_steps.py``). The rejection counts then
  count what the rules judged, not every candidate scored.
- **Inflation** (new; ``inflate_after: 0`` is plain A*): once the search has stalled for
  ``inflate_after`` expansions, the heuristic's weight grows by ``inflate_factor`` (and again
  after as many more, up to ``max_inflation``), and the open list is re-keyed. A descent
  from a terrace or a gap between blocks is a plateau of f that plain A* fills state by
  state: on the terrain suite's terraces it spent the 5 s budget at 5 of 10 seeds, and
  found a plan at all 10 with the weight grown (9 once the limb clearance learnt the
  torso's pitch, which turns more footholds down there). A greedier search buys that with plan
  cost: on the stalled searches of the terrain suite and the random trials, 0-32 % more
  than plain A*'s plan where that one was found; wherever the search never stalls that
  long, the plan is the same.
- **Commit** (new; ``commit_m: 0`` keeps the grown weight for the rest of the plan): once
  the grown weight has got the search ``commit_m`` past where it stalled, the weight
  returns to 1 and the open states whose parent had got no further than the stall are set
  aside in a reserve, drawn on (re-keyed) only if the states ahead run out. Lowering the
  weight without setting them aside pulls the search back into the plateau it left; keeping
  it grown searches every later stretch greedily. A stall after a commit goes straight
  back to the weight that got the search through the last one. On 30 terraces seeds the
  suite never used (10-39), with the weight's growth twice as fast and to 8x
  (``inflate_after: 128``, ``max_inflation: 8``), this planned 27 within 20,000
  expansions against 25 (inflation as before, no commit); on the 25 both planned, in
  52,000 expansions against 82,000, with plans 14 % cheaper (12 % at the suite's 10
  seeds). The faster growth alone (no commit) planned 28, with plans 18 % dearer. The
  reserve keeps the search complete: a trap past the plateau that dead-ends sends it back.
- **Wider steps once stalled** (new; ``stall_radius_scale: 1`` never widens): while the
  search has stalled (no progress for 32 expansions), the states it expands draw their
  successors from ``stall_radius_scale`` times the successor radius. A rear foot below a
  riser whose desired foothold falls in the riser's keep-out band could only land on the
  tread's first footholds within its normal radius, and the limb clearance refuses those
  (the shin over the edge); the wider set holds footholds further up the tread. While the
  search makes progress nothing changes (flat, obstacle, fractal and cinder blocks plan
  the same steps), and the wider set costs more only where it is used (57 candidates
  against 21). On the terraces seeds 10-39 it planned all 30 within 20,000 expansions (27
  without); the terrain suite's terraces took 9,662 expansions against 11,796, with plans
  5 % cheaper.
- **Budgets**: ``max_expansions`` and ``max_time_s`` (CPU seconds of the search's thread,
  so a loaded machine gives about the same answer) end the search with ``no_step_plan``.
  15 s by default: a search on level ground or blocks takes 0.2-1 s, but where a terrace
  is shorter than the robot (its front feet step down before its rear feet have stepped
  up) it took up to 7,900 expansions, 9.7 s here, and 3 of the terrain suite's 10 terraces
  came within 1-2x of the 5 s budget this once was: a slower machine, or one whose two
  cores share a physical core, failed them.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from quadnav.errors import ConfigError, StageFailure
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.body.base import BodyPath
from quadnav.planning.steps.base import FootstepPlan, StepPlanner
from quadnav.planning.steps.heuristic import StepHeuristic
from quadnav.planning.steps.path_track import PathTrack
from quadnav.planning.steps.search_loop import StepSearch
from quadnav.planning.steps.stability import stance_margin
from quadnav.planning.steps.successors import REJECTIONS, StepModel, successor_radius
from quadnav.planning.steps.torso_estimate import base_state_feet
from quadnav.robot.spec import Reach, RobotSpec
from quadnav.world.world import Pose2


@dataclass
class AStarStepPlannerConfig:
    """The parameters of ``conf/planner/steps/astar.yaml`` (see there for each one's meaning)."""

    dl: float | None = None  # None: the robot's step_length (robosimian: the report's 0.175)
    phase_correction: bool = True
    turn_limit: bool = True
    successor_radius: float | None = None
    w_x: float = 20.0
    w_y: float = 5.0
    w_c: float = 1.0
    w_stability: float = 10.0
    stability_target_m: float | None = None  # None: the robot's stability_target (robosimian 0.25)
    stability_point: str = "support_centroid"
    w_h: float = 2.0
    heuristic: str = "path"
    h_step_cost: bool = True
    h_cost_to_go: bool = True
    h_wx: float = 1.0
    h_wy: float = 1.0
    h_wyaw: float = 1.0
    goal_threshold: float = 0.1
    full_cycle_goal: bool = True
    max_height_diff_m: float = 0.45
    w_shift: float = math.inf
    shift_reach_margin_m: float = 0.03
    shift_3d: bool = True
    shift_max_tilt_rad: float = 0.35
    limb_clearance_m: float | bool | None = None  # None: the robot's; false: off
    pose_check: bool = True
    pose_slack_m: float | None = None  # None: pose_check.SERVE_SLACK, scaled to the robot
    max_start_snap_m: float = 0.2
    max_expansions: int = 20000
    max_time_s: float = 15.0
    expand_batch: int = 8
    lazy_checks: bool = True
    check_ahead: int = 2
    inflate_after: int = 128
    inflate_factor: float = 1.5
    max_inflation: float = 8.0
    commit_m: float = 0.5
    stall_radius_scale: float = 1.5


STABILITY_POINTS = ("support_centroid", "torso")
HEURISTICS = ("path", "report")


class AStarStepPlanner(StepPlanner):
    """A* over foothold indices; see the module docstring for the search.

    ``model`` is the search model's class: a subclass of ``StepModel`` changes what a
    state's successors are or cost, and keeps the loop (benchmarks/reference_steps.py
    scores them one candidate at a time, in plain Python, as a reference)."""

    model: type[StepModel] = StepModel

    def __init__(self, **params) -> None:
        unknown = set(params) - set(AStarStepPlannerConfig.__dataclass_fields__)
        if unknown:
            raise ConfigError(f"planner.steps: unknown parameter(s) {sorted(unknown)}")
        self.cfg = AStarStepPlannerConfig(**params)
        self._validate(self.cfg)

    @staticmethod
    def _validate(c: AStarStepPlannerConfig) -> None:
        def need(key: str, ok: bool, what: str) -> None:
            if not ok:
                raise ConfigError(f"planner.steps.{key}={getattr(c, key)}: {what}")

        positive = (
            "goal_threshold",
            "max_height_diff_m",
            "max_start_snap_m",
            "max_time_s",
            "w_h",
        )
        for key in positive:
            v = getattr(c, key)
            need(key, isinstance(v, int | float) and math.isfinite(v) and v > 0, "must be > 0")
        for key in (
            "w_x",
            "w_y",
            "w_c",
            "w_stability",
            "h_wx",
            "h_wy",
            "h_wyaw",
        ):
            v = getattr(c, key)
            need(key, isinstance(v, int | float) and math.isfinite(v) and v >= 0, "must be >= 0")
        t = c.shift_max_tilt_rad
        need(
            "shift_max_tilt_rad",
            isinstance(t, int | float) and 0 <= t < math.pi / 2,
            "must be in [0, pi/2) (radians; the gait's rotation.max_tilt_rad)",
        )
        w = c.w_shift
        need(
            "w_shift",
            isinstance(w, int | float) and not math.isnan(w) and w >= 0,
            "must be >= 0 (.inf forbids a move the crawl cannot shift the torso for, 0 allows it)",
        )

        def finite(v) -> bool:  # a real number (not a bool, not inf or nan)
            return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)

        need("inflate_factor", finite(c.inflate_factor) and c.inflate_factor > 1, "must be > 1")
        need(
            "max_inflation",
            finite(c.max_inflation) and c.max_inflation >= 1,
            "must be >= 1 (1: the heuristic's weight never grows)",
        )
        need(
            "inflate_after",
            isinstance(c.inflate_after, int)
            and not isinstance(c.inflate_after, bool)
            and c.inflate_after >= 0,
            "must be an integer >= 0 (0: never grow the heuristic's weight)",
        )
        need(
            "commit_m",
            finite(c.commit_m) and c.commit_m >= 0,
            "must be a distance >= 0 (metres; 0: the grown weight stays for the rest of the plan)",
        )
        need(
            "stall_radius_scale",
            finite(c.stall_radius_scale) and c.stall_radius_scale >= 1,
            "must be >= 1 (1: the successor radius never widens)",
        )
        need("lazy_checks", isinstance(c.lazy_checks, bool), "must be true or false")
        for key in ("max_expansions", "expand_batch", "check_ahead"):
            v = getattr(c, key)
            need(
                key,
                isinstance(v, int) and not isinstance(v, bool) and v > 0,
                "must be an integer > 0",
            )
        need("heuristic", c.heuristic in HEURISTICS, f"must be one of {', '.join(HEURISTICS)}")
        need(
            "stability_point",
            c.stability_point in STABILITY_POINTS,
            f"must be one of {', '.join(STABILITY_POINTS)}",
        )

        # robot-scaled lengths: null takes the robot's value (RobotSpec.step_length, ...)
        def number(v) -> bool:
            return isinstance(v, int | float) and math.isfinite(v)

        if c.dl is not None:
            need("dl", number(c.dl) and c.dl > 0, "must be > 0 (metres) or null for the robot's")
        if c.stability_target_m is not None:
            t = c.stability_target_m
            need("stability_target_m", number(t) and t >= 0, "must be >= 0 (metres) or null")
        v = c.limb_clearance_m
        if v is not None and v is not False:
            need(
                "limb_clearance_m",
                number(v) and not isinstance(v, bool) and v >= 0,
                "must be >= 0 (metres), null for the robot's, or false (off)",
            )
        if c.pose_slack_m is not None:
            need(
                "pose_slack_m",
                number(c.pose_slack_m),
                "must be a number (metres) or null for the robot's",
            )
        if c.successor_radius is not None:
            r = c.successor_radius
            need(
                "successor_radius",
                math.isfinite(r) and r > 0,
                "must be > 0 (metres) or null for the robot's reach",
            )

    # ---- the stage ------------------------------------------------------------------------
    def plan(
        self,
        maps: TerrainMaps,
        body_path: BodyPath,
        robot: RobotSpec,
        reach: Reach,
        start: Pose2,
        goal: Pose2,
    ) -> FootstepPlan:
        """Plan the footstep sequence along ``body_path`` from ``start`` to ``goal``.

        Returns a FootstepPlan whose final stance puts the estimated torso within
        ``goal_threshold`` of ``goal``; raises ``StageFailure("no_step_plan", ...)`` with
        ``step_search_s`` and ``step_expansions`` when the start cannot be stood on, the
        search space runs out or a budget is spent.
        """
        return self._plan(maps, body_path, robot, reach, goal, start=start)

    def replan(
        self,
        maps: TerrainMaps,
        body_path: BodyPath,
        robot: RobotSpec,
        reach: Reach,
        goal: Pose2,
        stance: np.ndarray,
        next_leg: int,
        banned: frozenset = frozenset(),
    ) -> FootstepPlan:
        """The same search from a stance mid-walk (``StepPlanner.replan``)."""
        return self._plan(
            maps, body_path, robot, reach, goal, stance=(stance, next_leg), banned=banned
        )

    def _plan(
        self,
        maps: TerrainMaps,
        body_path: BodyPath,
        robot: RobotSpec,
        reach: Reach,
        goal: Pose2,
        start: Pose2 | None = None,
        stance: tuple[np.ndarray, int] | None = None,
        banned: frozenset = frozenset(),
    ) -> FootstepPlan:
        t0, cpu0 = time.perf_counter(), time.thread_time()  # (StepSearch's clock)
        c = self.cfg
        scatter = maps.scatter
        order = tuple(int(x) for x in robot.step_order)
        if sorted(order) != [1, 2, 3, 4]:
            raise ConfigError(
                f"robot.step_order={list(order)}: must be a permutation of 1, 2, 3, 4"
            )

        def fail(msg: str) -> StageFailure:  # before the search starts
            rejections = dict.fromkeys(REJECTIONS, 0)
            return StageFailure(
                "no_step_plan",
                msg,
                step_search_s=time.perf_counter() - t0,
                step_expansions=0,
                step_rejections=rejections,
            )

        if len(scatter) == 0:
            raise fail("the scatter list is empty: no foothold is cheap enough to stand on")
        track = PathTrack(body_path.poses)
        dl = float(c.dl) if c.dl is not None else float(robot.step_length)
        target_m = (
            float(c.stability_target_m)
            if c.stability_target_m is not None
            else float(robot.stability_target)
        )
        base = robot.base_state
        radius = successor_radius(c, reach)
        heuristic = StepHeuristic(c, scatter, track, base, radius, dl, goal)
        model = self.model(c, maps, track, robot, reach, heuristic, dl, target_m, order)

        if stance is None:
            # initial footholds: the scatter points nearest the base-state feet at the start
            start_feet = base_state_feet(base, np.asarray(start, dtype=np.float64))
            dist, idx0 = scatter.nearest(start_feet)
            if np.any(dist > c.max_start_snap_m):
                bad = int(np.argmax(dist)) + 1
                raise fail(
                    f"no foothold within max_start_snap_m={c.max_start_snap_m} m of limb {bad}'s "
                    f"start position {np.round(start_feet[bad - 1], 3).tolist()} "
                    f"(nearest {dist[bad - 1]:.3f} m)"
                )
            first_leg = order[0]
        else:  # a re-plan mid-walk: the feet stand where they stand, the turn is whose it is
            idx0, first_leg = np.asarray(stance[0], dtype=np.int64), int(stance[1])
        key = (*map(int, idx0), first_leg)
        search = StepSearch(c, model, heuristic, track, scatter.xyz, key, banned, (t0, cpu0))
        goal_node = search.run()
        return self._result(search, goal_node, scatter, base, t0)

    # ---- result -----------------------------------------------------------------------------
    def _result(self, search: StepSearch, nid: int, scatter, base, t0: float) -> FootstepPlan:
        chain = search.chain(nid)
        indices = np.array([k[:4] for k in chain], dtype=np.int64)  # (s + 1, 4)
        legs = np.array([k[4] for k in chain[:-1]], dtype=np.int64)  # the limb each step moved
        stances = scatter.xyz[indices]  # (s + 1, 4, 3)
        # the margin of each stance the robot swings a limb from (the final stance swings none)
        stand = scatter.xy[indices[:-1]]
        margin = (
            stance_margin(stand, legs, self.cfg.stability_point, base)
            if len(legs)
            else np.array([np.nan])
        )
        return FootstepPlan(
            initial=stances[0],
            legs=legs,
            stances=stances[1:],
            indices=indices,
            cost=float(search.g[nid]),
            expansions=search.expansions,
            search_s=time.perf_counter() - t0,
            min_stability_margin_m=float(np.min(margin)),
            rejections=dict(search.rejected),
            inflation=search.peak_inflation,
        )
