"""The report's step-sequence planner: A* over foothold indices (section 2.5, Algorithms 5-8).

A state is ``(i, j, k, l, leg_to_move)``: scatter-list indices of the four feet (limb order
1..4) and the limb that moves next. A successor moves that limb to a candidate foothold and
hands the turn to the next limb of the step order ([3, 2, 4, 1] by default).

What the search does, and where it departs from the report (each departure has a switch):

- **Successors** (Algorithm 5) are only the footholds within the moving limb's reach of the
  desired foothold, from the scatter list's KD-tree (not a scan of the whole list), and
  they are scored in one vectorised call. A candidate must pass State-Is-Kinematically-Valid
  (``validity.py``) and its height must be within ``max_height_diff_m`` of the terrain
  height under the desired foothold (a leg cannot reach further up or down; the cost map
  alone does not see a foothold on top of a wall next to the desired one).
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
- **Stability** (new; ``w_stability = 0`` reproduces the report): the report notes that its
  desired footholds ignore the other feet and the gait. A successor pays
  ``w_stability * max(0, stability_target_m - margin)``, where margin is the signed distance
  of the torso's planned position inside the triangle of the three feet that hold the
  robot while the next limb swings (``stance_margin``: the support triangle's centroid, where
  the crawl gait puts the torso, or the estimated torso). A hinge, not a reward: stances
  with a wide enough triangle cost nothing, so the search stays as greedy as the report's.
  The plan reports the minimum margin over the stances it swings a limb from.
- **Heuristic** (Algorithm 7's form on the estimated torso pose):
  ``w_h' sqrt(h_wx rem^2 + h_wyaw dyaw^2)`` with ``rem`` the body path left after the
  torso's closest point (``heuristic: path``, default; the report's straight distance to
  the goal, ``h_wx dx^2 + h_wy dy^2``, misleads the search wherever the path detours) and
  ``w_h' = w_h + typical step cost per metre`` with ``h_step_cost`` (default), so that on
  costly terrain f does not grow along every branch. With ``h_cost_to_go`` (default) that
  rate is local: the mean, over the body path still ahead of the torso's closest point, of
  the step cost per metre at each path point (for each base-state foot there, the cheapest
  successor cost, parabola plus foothold cost, or the median foothold cost if more, over
  dL), so a path whose last metres are
  costly (a cinder-block course: 0.31 against a whole-path median of 0.08), or whose
  footholds sit away from where the feet should go (block faces' keep-out bands), informs
  the search there instead of letting it spread wide.
- **Goal** (Algorithms 4, 8): the weighted error to the goal pose below
  ``goal_threshold``; with ``full_cycle_goal`` (default) only after whole cycles (the next
  limb is the first of the step order), so the robot ends standing square on its footholds.
- **Budgets**: ``max_expansions`` and ``max_time_s`` (CPU seconds, so a loaded machine gives
  the same answer) end the search with ``no_step_plan``.
"""

from __future__ import annotations

import heapq
import math
import time
from dataclasses import dataclass

import numpy as np

from quadnav.errors import ConfigError, StageFailure
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.body.base import BodyPath
from quadnav.planning.steps.base import FootstepPlan, StepPlanner
from quadnav.planning.steps.limb_clearance import LimbClearance
from quadnav.planning.steps.path_track import PathTrack
from quadnav.planning.steps.stability import centroid_margin_moved, support_margin
from quadnav.planning.steps.torso_estimate import (
    base_offset,
    base_state_feet,
    estimate_torso,
    wrap_angle,
)
from quadnav.planning.steps.validity import (
    move_is_valid,
    plane_offsets_moved,
    torso_can_shift,
)
from quadnav.robot.spec import Reach, RobotSpec
from quadnav.world.world import Pose2


@dataclass
class AStarStepPlannerConfig:
    """The parameters of ``conf/planner/steps/astar.yaml`` (see there for each one's meaning)."""

    dl: float | None = None  # None: the robot's step_length (robosimian: the report's 0.175)
    phase_correction: bool = True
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
    limb_clearance_m: float | None = 0.02
    max_start_snap_m: float = 0.2
    max_expansions: int = 20000
    max_time_s: float = 5.0


STABILITY_POINTS = ("support_centroid", "torso")
# why a candidate foothold was turned down: beyond max_height_diff_m of the terrain under the
# desired foothold; State-Is-Kinematically-Valid; no torso shift serves it; the limb standing
# there would touch the terrain; a move the closed loop banned
REJECTIONS = ("height", "kinematics", "torso_shift", "limb_clearance", "banned")
HEURISTICS = ("path", "report")


def stance_margin(
    feet_xy: np.ndarray,
    swing_leg: np.ndarray | int,
    point: str,
    base_state: np.ndarray | None = None,
) -> np.ndarray:
    """Support margin of stances ``(..., 4, 2)`` for the swing of ``swing_leg``.

    ``point`` is where the torso is taken to be during the swing: ``torso`` the estimated
    torso of the stance (mean of the four feet; 0 on the diagonal of a square stance, so a
    crawl that does not shift its torso has no margin), ``support_centroid`` the centroid of
    the three stance feet, where a crawl gait shifts the torso before it lifts a foot (the
    margin then measures how wide the support triangle is: about 0.3 m in robosimian's base
    state, less when a foot is staggered or far to the side). ``base_state`` places the
    estimated torso of a robot whose torso is not centred over its feet (``estimate_torso``).
    """
    f = np.asarray(feet_xy, dtype=np.float64)[..., :2]
    if point == "torso":
        p = estimate_torso(f, base_state)[..., :2]
    else:
        swing = np.broadcast_to(np.asarray(swing_leg) - 1, f.shape[:-2])
        p = (
            f.sum(axis=-2) - np.take_along_axis(f, swing[..., None, None], axis=-2)[..., 0, :]
        ) / 3.0
    return support_margin(f, swing_leg, p)


class AStarStepPlanner(StepPlanner):
    """A* over foothold indices; see the module docstring for the search."""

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
        need(
            "max_expansions",
            isinstance(c.max_expansions, int) and c.max_expansions > 0,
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
        if c.limb_clearance_m is not None:
            v = c.limb_clearance_m
            need("limb_clearance_m", number(v) and v >= 0, "must be >= 0 (metres) or null (off)")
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
        t0 = time.perf_counter()
        # the budget is CPU time: a sweep's jobs share the cores, and a wall-clock budget
        # made the same search succeed or fail with the machine's load
        cpu0 = time.process_time()
        c = self.cfg
        scatter = maps.scatter
        order = tuple(int(x) for x in robot.step_order)
        if sorted(order) != [1, 2, 3, 4]:
            raise ConfigError(
                f"robot.step_order={list(order)}: must be a permutation of 1, 2, 3, 4"
            )

        # how far along the body path the search got, and where: where a failed search
        # stalled is the first thing to look at
        furthest = [-1.0, math.nan, math.nan, 0]
        # candidate footholds turned down, by the rule that turned them down
        rejected = dict.fromkeys(REJECTIONS, 0)

        def fail(msg: str, expansions: int = 0) -> StageFailure:
            metrics = {
                "step_search_s": time.perf_counter() - t0,
                "step_expansions": expansions,
                "step_rejections": dict(rejected),
            }
            if furthest[0] >= 0:
                s_, x_, y_, far = furthest
                msg += (
                    f" (it got {s_:.2f} m along the body path's {track.length:.2f} m, "
                    f"torso at ({x_:.2f}, {y_:.2f}))"
                )
                metrics["step_progress_m"] = s_
                # the stance it stalled at, and whose turn it was there (for a look at why)
                metrics["step_stall"] = (scatter.xyz[list(keys[far][:4])], keys[far][4])
            return StageFailure("no_step_plan", msg, **metrics)

        if len(scatter) == 0:
            raise fail("the scatter list is empty: no foothold is cheap enough to stand on")
        base = robot.base_state
        base_l = base.tolist()
        # the torso origin relative to the feet's mean (0 for a centred base state), torso frame
        bcx, bcy = (-base.mean(axis=0)).tolist()
        dl = float(c.dl) if c.dl is not None else float(robot.step_length)
        target_m = (
            float(c.stability_target_m)
            if c.stability_target_m is not None
            else float(robot.stability_target)
        )
        pair = np.asarray(reach.pair_distance, dtype=np.float64)
        range_r = np.asarray(reach.range_radius, dtype=np.float64)
        base_c = (base - base.mean(axis=0)).tolist()  # the base state about its centre
        shift_margin = float(robot.support_margin)
        # 3-D reach in the shift check: circles shrunk by each foot's vertical offset
        # (the profile sampled from the model when the reach has one, else the ellipse)
        shift_vrange = (
            (reach.vertical if reach.vertical is not None else float(robot.vertical_range))
            if c.shift_3d
            else None
        )
        xyz = scatter.xyz
        radius = (
            [float(c.successor_radius)] * 4
            if c.successor_radius is not None
            else [float(r) for r in reach.foot_radius]
        )
        track = PathTrack(body_path.poses)
        clearance = (
            LimbClearance(maps.height, reach.underside, c.limb_clearance_m)
            if c.limb_clearance_m is not None and reach.underside is not None
            else None
        )
        xy, z, cost_c = scatter.xy, scatter.points[:, 2], scatter.cost
        tree = scatter.tree
        gx, gy, gyaw = (float(v) for v in goal)
        path_heuristic = c.heuristic == "path"
        w_h = c.w_h
        rate_to_go = None  # the local step-cost rate ahead, per dense path sample
        if c.h_step_cost and c.h_cost_to_go and path_heuristic:
            rate = self._step_cost_rate(scatter, track, base, radius, dl)
            rate_to_go = track.mean_rate_to_go(rate)
            dense_s = track.dense_s
        elif c.h_step_cost:
            w_h += self._expected_step_cost(scatter, track) * 4.0 / dl

        def goal_err(tx: float, ty: float, tyaw: float) -> float:
            dyaw = (tyaw - gyaw + math.pi) % (2.0 * math.pi) - math.pi
            return math.sqrt(c.h_wx * (tx - gx) ** 2 + c.h_wy * (ty - gy) ** 2 + c.h_wyaw * dyaw**2)

        def heuristic(
            tx: np.ndarray, ty: np.ndarray, tyaw: np.ndarray, near: tuple | None = None
        ) -> np.ndarray:
            """Algorithm 7 on torso poses; ``near``: (s, x, y, tangent) of a torso nearby."""
            dyaw = wrap_angle(tyaw - gyaw)
            if path_heuristic:  # remaining length of the body path from the torso's closest point
                if near is None:
                    s = track.project(np.column_stack([tx, ty]))
                else:  # a successor's torso moves a few cm: project along the parent's tangent
                    s0, x0_, y0_, (ux, uy) = near
                    s = np.minimum(
                        np.maximum(s0 + (tx - x0_) * ux + (ty - y0_) * uy, 0.0), track.length
                    )
                rem = track.length - s
                w = w_h if rate_to_go is None else w_h + np.interp(s, dense_s, rate_to_go)
                return w * np.sqrt(c.h_wx * rem**2 + c.h_wyaw * dyaw**2)
            return w_h * np.sqrt(
                c.h_wx * (tx - gx) ** 2 + c.h_wy * (ty - gy) ** 2 + c.h_wyaw * dyaw**2
            )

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
        # moves the walk found unclean: (stance indices..., leg, landing index)
        banned_keys = {tuple(b[:5]) for b in banned}
        pos_of = {leg: m for m, leg in enumerate(order)}
        # sign with which each foot enters v = (FL - BL) + (FR - BR) (the torso yaw's vector)
        yaw_sign = (1.0, 1.0, -1.0, -1.0)

        # search nodes live in parallel lists; the heap holds (f, h, node id)
        keys: list[tuple[int, ...]] = [(*map(int, idx0), first_leg)]
        parent: list[int] = [-1]
        g_of: list[float] = [0.0]
        best_g: dict[tuple[int, ...], float] = {keys[0]: 0.0}
        t_start = estimate_torso(xy[idx0], base)
        h0 = float(heuristic(t_start[None, 0], t_start[None, 1], t_start[None, 2])[0])
        heap: list[tuple[float, float, int]] = [(h0, h0, 0)]
        closed: set[tuple[int, ...]] = set()
        expansions = 0
        while heap:
            _, _, nid = heapq.heappop(heap)
            key = keys[nid]
            if key in closed:
                continue
            closed.add(key)
            leg = key[4]
            li = leg - 1
            m = pos_of[leg]
            feet_idx = list(key[:4])
            feet = xy[feet_idx]
            feet_l = feet.tolist()
            (x0, y0), (x1, y1), (x2, y2), (x3, y3) = feet_l
            sx, sy = x0 + x1 + x2 + x3, y0 + y1 + y2 + y3
            vx, vy = x0 - x3 + x1 - x2, y0 - y3 + y1 - y2
            tyaw = math.atan2(vy, vx)
            if c.w_shift > 0:  # the Kabsch sums of this stance (see the shift check below)
                k_sin = sum(
                    a * fy_ - b * fx_ for (a, b), (fx_, fy_) in zip(base_c, feet_l, strict=True)
                )
                k_cos = sum(
                    a * fx_ + b * fy_ for (a, b), (fx_, fy_) in zip(base_c, feet_l, strict=True)
                )
            cy_, sy_ = math.cos(tyaw), math.sin(tyaw)
            tx = 0.25 * sx + cy_ * bcx - sy_ * bcy
            ty = 0.25 * sy + sy_ * bcx + cy_ * bcy
            if (not c.full_cycle_goal or m == 0) and goal_err(tx, ty, tyaw) < c.goal_threshold:
                return self._result(
                    nid, keys, parent, g_of, xy, scatter.xyz, expansions, t0, base, rejected
                )
            if expansions >= c.max_expansions:
                raise fail(
                    f"step search spent max_expansions={c.max_expansions} "
                    "without reaching the goal",
                    expansions,
                )
            if time.process_time() - cpu0 > c.max_time_s:
                raise fail(
                    f"step search spent max_time_s={c.max_time_s} s of CPU time "
                    "without reaching the goal",
                    expansions,
                )
            expansions += 1

            # desired foothold (Algorithm 6): base-state foot with the torso shifted along the path
            shift = dl * (1.0 - m / 4.0) if c.phase_correction else dl
            s_t = track.project((tx, ty))
            if s_t > furthest[0]:
                furthest[:] = [s_t, tx, ty, nid]
            px, py, pyaw = track.pose_at(s_t + shift)
            bx, by = base_l[li]
            cs, sn = math.cos(pyaw), math.sin(pyaw)
            dx, dy = px + cs * bx - sn * by, py + sn * bx + cs * by
            cand = tree.query_ball_point((dx, dy), radius[li])
            if not cand:
                continue
            cand = np.asarray(cand, dtype=np.int64)
            # a leg reaches only so far up or down from the terrain under its desired foothold
            zd = _height_at(maps.height, dx, dy)
            if not math.isfinite(zd):
                zd = float(z[feet_idx[li]])
            n0 = len(cand)
            cand = cand[np.abs(z[cand] - zd) <= c.max_height_diff_m]
            rejected["height"] += n0 - len(cand)
            if len(cand) == 0:
                continue
            cxy = xy[cand]
            ok = move_is_valid(feet, leg, cxy, pair)
            n_ok = int(ok.sum())
            rejected["kinematics"] += len(cand) - n_ok
            if not n_ok:
                continue
            cand, cxy = cand[ok], cxy[ok]
            # the estimated torso yaw after the move, from the sums above (one foot changed)
            fx, fy = (x0, x1, x2, x3)[li], (y0, y1, y2, y3)[li]
            sg = yaw_sign[li]
            nyaw = np.arctan2(vy + sg * (cxy[:, 1] - fy), vx + sg * (cxy[:, 0] - fx))
            shift_penalty = None
            # each foot's height above the plane of the four and the landing (the torso
            # tilted towards it as far as the gait may): the 3-D reach and the limb
            # clearance's level both read it
            offsets = (
                plane_offsets_moved(xyz[feet_idx], xyz[cand], c.shift_max_tilt_rad)
                if shift_vrange is not None or clearance is not None
                else None
            )
            if c.w_shift > 0:
                # the heading the gait will use: the 2-D Kabsch fit of the base state to the
                # new stance (fit_torso_xy_yaw), linear in each foot, so one foot's update
                ax, ay = base_c[li]
                ddx, ddy = cxy[:, 0] - fx, cxy[:, 1] - fy
                kyaw = np.arctan2(k_sin + ax * ddy - ay * ddx, k_cos + ax * ddx + ay * ddy)
                ok = torso_can_shift(
                    xyz[feet_idx] if shift_vrange else feet,
                    leg,
                    xyz[cand] if shift_vrange else cxy,
                    kyaw,
                    base,
                    range_r,
                    shift_margin,
                    c.shift_reach_margin_m,
                    shift_vrange,
                    c.shift_max_tilt_rad,
                    offsets if shift_vrange is not None else None,
                )
                if math.isinf(c.w_shift):
                    n_ok = int(ok.sum())
                    rejected["torso_shift"] += len(cand) - n_ok
                    if not n_ok:
                        continue
                    cand, cxy, nyaw, kyaw = cand[ok], cxy[ok], nyaw[ok], kyaw[ok]
                    if offsets is not None:
                        offsets = offsets[ok]
                else:
                    shift_penalty = np.where(ok, 0.0, c.w_shift)
            if clearance is not None:
                # the limb standing there must clear the faces around it (its shin leans out)
                ok = clearance.ok(li, xyz[cand], kyaw if c.w_shift > 0 else nyaw, offsets[:, 4])
                n_ok = int(ok.sum())
                if n_ok < len(cand):
                    rejected["limb_clearance"] += len(cand) - n_ok
                    if not n_ok:
                        continue
                    cand, cxy, nyaw = cand[ok], cxy[ok], nyaw[ok]
                    if shift_penalty is not None:
                        shift_penalty = shift_penalty[ok]
            next_leg = order[(m + 1) % 4]
            # the parabola's X, Y are along and across the desired torso heading (the report's world
            # X, Y for a robot heading along +x): a sideways dodge can be cheaper than an overshoot
            wx, wy = cxy[:, 0] - dx, cxy[:, 1] - dy
            ex, ey = cs * wx + sn * wy, cs * wy - sn * wx
            step_cost = c.w_x * ex * ex + c.w_y * ey * ey + c.w_c * cost_c[cand]
            if shift_penalty is not None:
                step_cost = step_cost + shift_penalty
            if c.w_stability > 0:
                if c.stability_point == "support_centroid":
                    margin = centroid_margin_moved(feet, leg, next_leg, cxy)
                else:
                    new_feet = np.repeat(feet[None], len(cand), axis=0)
                    new_feet[:, li] = cxy
                    margin = stance_margin(new_feet, next_leg, "torso", base)
                step_cost = step_cost + c.w_stability * np.maximum(0.0, target_m - margin)
            # the estimated torso position after the move
            ntx = 0.25 * (sx - fx + cxy[:, 0])
            nty = 0.25 * (sy - fy + cxy[:, 1])
            if bcx or bcy:  # an off-centre torso: the rotated base-state mean taken off
                off = base_offset(base, nyaw)
                ntx, nty = ntx - off[:, 0], nty - off[:, 1]
            g_new = g_of[nid] + step_cost
            h_new = heuristic(ntx, nty, nyaw, (s_t, tx, ty, track.tangent_at(s_t)))
            f_new = g_new + h_new
            base_key = list(key)
            base_key[4] = next_leg
            skip = banned_keys and key in banned_keys
            for ci, gi, hi, fi in zip(
                cand.tolist(), g_new.tolist(), h_new.tolist(), f_new.tolist(), strict=True
            ):
                if skip and (*key, ci) in banned:
                    rejected["banned"] += 1
                    continue
                base_key[li] = ci
                k2 = tuple(base_key)
                if k2 in closed or gi >= best_g.get(k2, math.inf):
                    continue
                best_g[k2] = gi
                keys.append(k2)
                parent.append(nid)
                g_of.append(gi)
                heapq.heappush(heap, (fi, hi, len(keys) - 1))
        raise fail(
            f"step search ran out of states after {expansions} expansions: "
            "the goal cannot be reached",
            expansions,
        )

    def _step_cost_rate(
        self, scatter, track: PathTrack, base: np.ndarray, radius: list[float], dl: float
    ) -> np.ndarray:
        """The typical step cost per metre of travel at each body-path vertex: a cycle of
        four steps advances dL, and limb i's step there pays about the larger of (a) the
        cheapest successor cost of a step whose desired foothold is its base-state foot at
        that pose: the parabola ``w_x ex^2 + w_y ey^2`` (along and across the heading) plus
        ``w_c`` times the foothold's cost, over the footholds within its successor radius
        (where faces, keep-out bands or blocked ground push the footholds away from where
        the feet should go, what the search pays there), and (b) ``w_c`` times the median
        cost of those footholds plus the parabola's mean over the grid's rounding (costly
        ground all round). A foot with no foothold in reach counts the dearest of the
        others."""
        c = self.cfg
        poses = np.column_stack([track.xy, track.yaw])
        feet = base_state_feet(base, poses)  # (n, 4, 2)
        cs, sn = np.cos(track.yaw), np.sin(track.yaw)
        xy, cost = scatter.xy, scatter.cost
        rounding = (c.w_x + c.w_y) * scatter.granularity**2 / 12.0  # parabola's grid mean
        best = np.full(feet.shape[:2], np.nan)
        for li in range(4):
            near = scatter.tree.query_ball_point(feet[:, li], radius[li])
            counts = np.fromiter((len(n) for n in near), dtype=np.int64, count=len(near))
            if counts.sum() == 0:
                continue
            idx = np.fromiter((j for n in near for j in n), dtype=np.int64, count=counts.sum())
            row = np.repeat(np.arange(len(near)), counts)
            wx, wy = xy[idx, 0] - feet[row, li, 0], xy[idx, 1] - feet[row, li, 1]
            ex, ey = cs[row] * wx + sn[row] * wy, cs[row] * wy - sn[row] * wx
            step = c.w_x * ex * ex + c.w_y * ey * ey + c.w_c * cost[idx]
            has = counts > 0
            starts = np.concatenate([[0], np.cumsum(counts)[:-1]])[has]
            cheapest = np.minimum.reduceat(step, starts)
            # ... or the median foothold cost plus the grid's mean rounding, if more: the
            # cheapest step undersells ground where most footholds in reach are costly
            median = np.array([np.median(cost[n]) for n in near if n])
            best[has, li] = np.maximum(cheapest, c.w_c * median + rounding)
        worst = np.nanmax(best) if np.isfinite(best).any() else 0.0
        return np.where(np.isnan(best), worst, best).sum(axis=1) / dl

    def _expected_step_cost(self, scatter, track: PathTrack) -> float:
        """What a step typically pays: w_c times the median foothold cost within 1 m of the
        body path, plus the parabola's mean over the foothold grid's rounding error
        (granularity^2 / 12 per axis)."""
        near = scatter.tree.query_ball_point(track.xy, 1.0)
        idx = np.unique(np.concatenate([np.asarray(n, dtype=np.int64) for n in near]))
        median_c = float(np.median(scatter.cost[idx])) if len(idx) else 0.0
        g2 = scatter.granularity**2 / 12.0
        return self.cfg.w_c * median_c + (self.cfg.w_x + self.cfg.w_y) * g2

    # ---- result -----------------------------------------------------------------------------
    def _result(
        self, nid, keys, parent, g_of, xy, xyz, expansions, t0, base, rejected
    ) -> FootstepPlan:
        total_cost = g_of[nid]
        chain = []
        while nid >= 0:
            chain.append(keys[nid])
            nid = parent[nid]
        chain.reverse()
        indices = np.array([k[:4] for k in chain], dtype=np.int64)  # (s + 1, 4)
        legs = np.array([k[4] for k in chain[:-1]], dtype=np.int64)  # the limb each step moved
        stances = xyz[indices]  # (s + 1, 4, 3)
        # the margin of each stance the robot swings a limb from (the final stance swings none)
        stand = xy[indices[:-1]]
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
            cost=float(total_cost),
            expansions=expansions,
            search_s=time.perf_counter() - t0,
            min_stability_margin_m=float(np.min(margin)),
            rejections=dict(rejected),
        )


def _height_at(height, x: float, y: float) -> float:
    """Height of the cell nearest to (x, y) (NaN outside the map or where unknown)."""
    ix = round((x - height.origin[0]) / height.resolution)
    iy = round((y - height.origin[1]) / height.resolution)
    ny, nx = height.shape
    if 0 <= ix < nx and 0 <= iy < ny:
        return float(height.data[iy, ix])
    return math.nan
