"""The step search's model: what a state's successors are, what each costs, which are valid.

A state is ``(i, j, k, l, leg_to_move)``: scatter-list indices of the four feet (limb order
1..4) and the limb that moves next. ``StepModel.expand`` takes a batch of states and
returns every successor of every one of them as flat arrays, scored in one vectorised pass
(a search expands ~20 candidates per state, and numpy's per-call overhead, not the
arithmetic, was the cost of scoring one state at a time). For each state:

1. the desired foothold (Algorithm 6): the moving limb's base-state foot with the torso
   shifted along the body path from the point closest to the estimated torso (by dL, or
   ``dL (1 - m/4)`` for the m-th limb of a cycle with ``phase_correction``);
2. the candidates: the scatter list's footholds within the limb's successor radius of it (wider
   by ``stall_radius_scale`` while the search has stalled),
   within ``max_height_diff_m`` of the terrain under it;
3. the rules, in order, each counting what it refuses (``REJECTIONS``):
   State-Is-Kinematically-Valid (``validity.move_is_valid``); the limb clearance
   (``limb_clearance.LimbClearance``); the torso shift (``validity.torso_can_shift``: some
   point of the staying feet's triangle, shrunk by the robot's support margin, in all five
   range circles at the heading the gait will take, with 3-D reach); the torso pose
   (``pose_check.PoseCheck``: some torso height over the shift region's centre serves the
   step's limbs and clears the body; where the 3-D circles refused, the flat circles'
   centre is tried); the closed loop's banned moves (the planner's loop checks those);
4. the step cost (Algorithm 6's hybrid parabola along and across the desired heading, the
   foothold cost, the stability hinge on the next swing's support triangle) and the
   heuristic of the estimated torso after the move.

The costly rules of 3 (limb clearance, torso shift, torso pose) need neither the cost nor
the heuristic, so with ``lazy`` (``lazy_checks``) ``expand(..., judge=False)`` leaves them
out and the search calls ``check`` on the moves it pops: the same rules, on any set of
(state, landing) moves.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.steps.heuristic import StepHeuristic
from quadnav.planning.steps.limb_clearance import LimbClearance
from quadnav.planning.steps.path_track import PathTrack
from quadnav.planning.steps.pose_check import PoseCheck, serve_slack
from quadnav.planning.steps.stability import centroid_margin_moved, stance_margin
from quadnav.planning.steps.torso_estimate import base_offset
from quadnav.planning.steps.validity import (
    STAYING,
    move_is_valid,
    plane_fit_moved,
    torso_can_shift,
    triangle_grid,
)
from quadnav.robot.spec import Reach, RobotSpec

# why a candidate foothold was turned down: beyond max_height_diff_m of the terrain under the
# desired foothold; State-Is-Kinematically-Valid; the limb standing there would touch the
# terrain; no torso shift serves it; no torso height serves the step (pose_check); a move the
# closed loop banned (in the order the rules run); and, as the body planner counts it, 1 when
# the search ended on its expansion or CPU-time budget (0 when it ran out of moves)
REJECTIONS = (
    "height",
    "kinematics",
    "limb_clearance",
    "torso_shift",
    "torso_pose",
    "banned",
    "budget",
)
# sign with which each foot enters v = (FL - BL) + (FR - BR) (the torso yaw's vector)
_YAW_SIGN = np.array([1.0, 1.0, -1.0, -1.0])


@dataclass(frozen=True)
class Torso:
    """The estimated torso of a state and the sums its successors update (one foot moves).

    ``x, y, yaw``: Get-Estimated-Torso-XY-Yaw; ``sx, sy``: the sums of the feet;
    ``vx, vy``: the yaw's vector; ``k_sin, k_cos``: the 2-D Kabsch fit's sums of the base
    state against the feet (the heading the gait will use)."""

    x: float
    y: float
    yaw: float
    sx: float
    sy: float
    vx: float
    vy: float
    k_sin: float
    k_cos: float


@dataclass(frozen=True)
class Successors:
    """Every successor of a batch of states, flat: successor ``r`` comes from the batch's
    state ``parent[r]``, lands its moving foot on foothold ``landing[r]``, costs
    ``step_cost[r]`` and has heuristic ``h[r]``; ``progress[b]`` is state b's arc length
    along the body path."""

    parent: np.ndarray
    landing: np.ndarray
    step_cost: np.ndarray
    h: np.ndarray
    progress: list[float]


class StepModel:
    """The search model of one plan: tables built once, ``expand`` per batch of states.

    ``c``: the planner's config; ``dl``, ``target_m``: the step length and stability target
    resolved against the robot; ``order``: the step order."""

    def __init__(
        self,
        c,
        maps: TerrainMaps,
        track: PathTrack,
        robot: RobotSpec,
        reach: Reach,
        heuristic: StepHeuristic,
        dl: float,
        target_m: float,
        order: tuple[int, ...],
    ) -> None:
        self.c = c
        self.maps = maps
        self.track = track
        self.heuristic = heuristic
        self.dl, self.target_m, self.order = dl, target_m, order
        self.pos_of = {leg: m for m, leg in enumerate(order)}
        scatter = maps.scatter
        self.xy, self.xyz, self.z = scatter.xy, scatter.xyz, scatter.points[:, 2]
        self.xy_l = self.xy.tolist()
        self.cost = scatter.cost
        self.tree = scatter.tree
        self.base = robot.base_state
        self.base_l = self.base.tolist()
        # the torso origin relative to the feet's mean (0 for a centred base state), torso frame
        self.bc = (-self.base.mean(axis=0)).tolist()
        self.base_c = self.base - self.base.mean(axis=0)  # the base state about its centre
        self.base_c_l = self.base_c.tolist()
        # a step turns the torso by at most the angle that moves the farthest base-state
        # foot by dL (robosimian: 0.175 m at 0.91 m, 11 degrees)
        self.max_turn = dl / max(float(np.hypot(*self.base_c.T).max()), 1e-9)
        self.pair = np.asarray(reach.pair_distance, dtype=np.float64)
        self.range_r = np.asarray(reach.range_radius, dtype=np.float64)
        self.shift_margin = float(robot.support_margin)
        # 3-D reach in the shift check: circles shrunk by each foot's vertical offset
        # (the profile sampled from the model when the reach has one, else the ellipse)
        self.vrange = (
            (reach.vertical if reach.vertical is not None else float(robot.vertical_range))
            if c.shift_3d
            else None
        )
        self.radius = np.array(successor_radius(c, reach))
        self._samples: dict[tuple[int, int, int], tuple[np.ndarray, np.ndarray]] = {}
        margin = c.limb_clearance_m  # false: off; null: the robot's
        self.clearance = (
            LimbClearance(
                maps.height,
                reach.underside,
                float(robot.limb_clearance if margin is None else margin),
            )
            if margin is not False and reach.underside is not None
            else None
        )
        # the gait's own question of a kept step: does some torso height serve it? (needs the
        # torso shift's region, whose centre the torso goes to, and the robot's bands)
        self.pose = (
            PoseCheck(reach.torso, maps.height, robot.nominal_height, robot.step_height)
            if c.pose_check and reach.torso is not None and c.w_shift > 0
            else None
        )
        self.pose_slack = (
            float(c.pose_slack_m)
            if c.pose_slack_m is not None
            else serve_slack(robot.nominal_height)
        )
        # the costly rules wait until the search pops a successor (``check``), unless a
        # finite w_shift makes the shift check part of the step's cost
        self.lazy = bool(c.lazy_checks) and (c.w_shift == 0 or math.isinf(c.w_shift))

    def _triangle_samples(self, feet_idx: np.ndarray, moving: np.ndarray):
        """``validity.triangle_grid`` of each state's staying triangle, kept per triple of
        footholds: successive states share most of their feet, so most triples recur."""
        cache = self._samples
        stay = np.sort(feet_idx[np.arange(len(feet_idx))[:, None], STAYING[moving]], axis=1)
        keys = [tuple(t) for t in stay.tolist()]
        todo = [k for k in dict.fromkeys(keys) if k not in cache]
        if todo:
            grid, usable = triangle_grid(self.xy[np.array(todo)], self.shift_margin)
            for k, g, u in zip(todo, grid, usable, strict=True):
                cache[k] = (g, u)
        got = [cache[k] for k in keys]
        return np.stack([g for g, _ in got]), np.stack([u for _, u in got])

    # ---- one state -------------------------------------------------------------------------
    def torso(self, key: tuple[int, ...]) -> Torso:
        """The estimated torso of state ``key`` (scalar arithmetic: one call per pop)."""
        (x0, y0), (x1, y1), (x2, y2), (x3, y3) = (self.xy_l[k] for k in key[:4])
        sx, sy = x0 + x1 + x2 + x3, y0 + y1 + y2 + y3
        vx, vy = x0 - x3 + x1 - x2, y0 - y3 + y1 - y2
        yaw = math.atan2(vy, vx)
        k_sin = k_cos = 0.0
        if self.c.w_shift > 0:  # the Kabsch sums of this stance (see the shift check)
            for (a, b), (fx, fy) in zip(
                self.base_c_l, ((x0, y0), (x1, y1), (x2, y2), (x3, y3)), strict=True
            ):
                k_sin += a * fy - b * fx
                k_cos += a * fx + b * fy
        bcx, bcy = self.bc
        cs, sn = math.cos(yaw), math.sin(yaw)
        x = 0.25 * sx + cs * bcx - sn * bcy
        y = 0.25 * sy + sn * bcx + cs * bcy
        return Torso(x, y, yaw, sx, sy, vx, vy, k_sin, k_cos)

    def is_goal_turn(self, key: tuple[int, ...]) -> bool:
        """Whether the goal may be taken at this state (only after whole cycles, with
        ``full_cycle_goal``: the robot ends standing square)."""
        return not self.c.full_cycle_goal or self.pos_of[key[4]] == 0

    def next_leg(self, key: tuple[int, ...]) -> int:
        return self.order[(self.pos_of[key[4]] + 1) % 4]

    def _pose_ok(self, r: _Rows, feet_xyz: np.ndarray, shift: _Shift) -> np.ndarray:
        """``(n,)``: whether some torso height serves each candidate (``PoseCheck``), the
        torso over the centre of the 3-D circles' region, or, where that fails, of the flat
        circles' (found here for the rows that had a 3-D region). Rows with no region at
        all (a finite ``w_shift`` prices them) are not tested."""

        def serves(rows: np.ndarray, xy: np.ndarray) -> np.ndarray:
            return self.pose.serves(
                feet_xyz[r.row[rows]],
                r.li[rows],
                self.xyz[r.cand[rows]],
                xy,
                r.yaw[rows],
                r.gradient[rows],
                self.pose_slack,
            )

        ok = ~r.shifts
        three = np.flatnonzero(r.three_d)
        ok[three] = serves(three, r.centre[three])
        retry = three[~ok[three]]
        if len(retry):
            got, xy = shift.region(r, retry, False)
            r.flat[retry] = np.where(got[:, None], xy, np.nan)
        flat = np.flatnonzero(~ok & np.isfinite(r.flat[:, 0]))
        ok[flat] = serves(flat, r.flat[flat])
        return ok

    def _rows(self, cand, row, legs, feet_xy, torsos) -> _Rows:
        """The candidate rows (state ``row[r]``, landing ``cand[r]``) with what every later
        rule and the cost read: the landing, the moving foot, the estimated yaw after it."""
        r = _Rows(cand=cand, row=row, li=legs[row] - 1)
        r.cxy = self.xy[cand]
        r.moving = feet_xy[row, r.li]  # (n, 2): where the moving foot stands now
        vx = np.array([t.vx for t in torsos])[row]
        vy = np.array([t.vy for t in torsos])[row]
        sg = _YAW_SIGN[r.li]
        # the estimated torso yaw after the move, from the sums (one foot changed)
        r.nyaw = np.arctan2(
            vy + sg * (r.cxy[:, 1] - r.moving[:, 1]), vx + sg * (r.cxy[:, 0] - r.moving[:, 0])
        )
        r.yaw = r.nyaw
        return r

    def _rules(self, r: _Rows, feet_idx, legs, torsos, rejected: dict[str, int]) -> None:
        """The costly rules (limb clearance, torso shift, torso pose), in that order, on the
        rows ``r`` (filtered in place; with a finite ``w_shift`` the shift prices a row in
        ``r.penalty`` instead)."""
        c = self.c
        feet_xy = self.xy[feet_idx]  # (b, 4, 2)
        feet_xyz = self.xyz[feet_idx]  # (b, 4, 3)
        if self.vrange is not None or self.clearance is not None or self.pose is not None:
            # each foot's height above the plane of the four and the landing (the torso
            # tilted towards it as far as the gait may), and that plane: the 3-D reach, the
            # limb clearance's level and the torso pose check read them
            r.offsets, r.gradient = plane_fit_moved(
                feet_xyz[r.row], self.xyz[r.cand], c.shift_max_tilt_rad
            )
        if c.w_shift > 0:
            # the heading the gait will use: the 2-D Kabsch fit of the base state to the
            # new stance (fit_torso_xy_yaw), linear in each foot, so one foot's update
            ax, ay = self.base_c[r.li, 0], self.base_c[r.li, 1]
            ddx, ddy = r.cxy[:, 0] - r.moving[:, 0], r.cxy[:, 1] - r.moving[:, 1]
            k_sin = np.array([t.k_sin for t in torsos])[r.row]
            k_cos = np.array([t.k_cos for t in torsos])[r.row]
            r.yaw = np.arctan2(k_sin + ax * ddy - ay * ddx, k_cos + ax * ddx + ay * ddy)
        if self.clearance is not None:
            # the limb standing there must clear the faces around it (its shin leans out),
            # with the torso pitched along the clipped plane of the feet's slope. Before the
            # torso shift: it is the cheaper test of the two, and turns down as many
            slope = r.gradient[:, 0] * np.cos(r.yaw) + r.gradient[:, 1] * np.sin(r.yaw)
            ok = self.clearance.ok(r.li, self.xyz[r.cand], r.yaw, r.offsets[:, 4], np.arctan(slope))
            rejected["limb_clearance"] += len(r) - int(ok.sum())
            r.keep(ok)
            if not len(r):
                return
        if c.w_shift > 0:
            shift = _Shift(
                self, feet_xy, feet_xyz, legs, self._triangle_samples(feet_idx, legs - 1)
            )
            ok, r.centre = shift.region(r, np.arange(len(r)), self.vrange is not None)
            if self.pose is not None:
                # the 3-D circles assume the torso at its nominal height over the plane of
                # the feet; where they refuse, the pose check at the flat circles' centre
                # decides (a torso raised over a terrace's edge serves a foot below it)
                r.three_d = ok
                r.flat = np.full((len(r), 2), np.nan)
                todo = np.flatnonzero(~ok)
                if len(todo):
                    ok2, r.flat[todo] = shift.region(r, todo, False)
                    ok = ok | np.isin(np.arange(len(r)), todo[ok2])
            r.shifts = ok
            if math.isinf(c.w_shift):
                rejected["torso_shift"] += len(r) - int(ok.sum())
                r.keep(ok)
            else:
                r.penalty = np.where(ok, 0.0, c.w_shift)
        if self.pose is not None and len(r):
            ok = self._pose_ok(r, feet_xyz, shift)
            rejected["torso_pose"] += len(r) - int(ok.sum())
            r.keep(ok)

    def check(
        self, keys: list[tuple[int, ...]], torsos: list[Torso], landings, rejected
    ) -> np.ndarray:
        """``(n,)`` bool: whether the costly rules keep each move (state ``keys[m]``, with
        its ``torsos[m]``, landing its moving foot on foothold ``landings[m]``), counting in
        ``rejected`` what each turns down. With ``lazy`` the search calls this on the
        successors it pops, not on every one ``expand`` scored."""
        n = len(keys)
        legs = np.array([k[4] for k in keys], dtype=np.int64)
        feet_idx = np.array([k[:4] for k in keys], dtype=np.int64)
        r = self._rows(
            np.asarray(landings, dtype=np.int64), np.arange(n), legs, self.xy[feet_idx], torsos
        )
        r.move = np.arange(n)
        self._rules(r, feet_idx, legs, torsos, rejected)
        ok = np.zeros(n, dtype=bool)
        ok[r.move] = True
        return ok

    # ---- a batch of states -----------------------------------------------------------------
    def expand(
        self,
        keys: list[tuple[int, ...]],
        torsos: list[Torso],
        rejected: dict[str, int],
        judge: bool = True,
        wide: bool = False,
    ) -> Successors:
        """Every successor of the states ``keys`` (with their ``torsos``) the rules keep,
        scored; ``rejected`` counts the candidates each rule turned down. ``judge=False``
        leaves the costly rules to ``check`` (only with ``lazy``); ``wide``: candidates from
        ``stall_radius_scale`` times the successor radius (the search has stalled)."""
        c, track = self.c, self.track
        b = len(keys)
        legs = np.array([k[4] for k in keys], dtype=np.int64)
        li_l = (legs - 1).tolist()
        feet_idx = np.array([k[:4] for k in keys], dtype=np.int64)  # (b, 4)
        t_xy = np.array([(t.x, t.y) for t in torsos])
        s_t = np.atleast_1d(track.project(t_xy)).tolist()
        # desired footholds (Algorithm 6): base-state foot with the torso shifted along the path
        desired, frame, tangent, zd = [], [], [], []
        for key, torso, s, li in zip(keys, torsos, s_t, li_l, strict=True):
            m = self.pos_of[key[4]]
            shift = self.dl * (1.0 - m / 4.0) if c.phase_correction else self.dl
            px, py, pyaw = track.pose_at(s + shift)
            # the desired heading turns at most max_turn from the torso's: where the body
            # path turns faster than a crawl can (a lattice turn of 22.5 deg per 0.1 m, a
            # turn on the spot), footholds at the path's heading would ask one step for the
            # whole turn, which no torso shift serves
            turn = (pyaw - torso.yaw + math.pi) % (2.0 * math.pi) - math.pi
            if c.turn_limit and abs(turn) > self.max_turn:
                pyaw = torso.yaw + math.copysign(self.max_turn, turn)
            bx, by = self.base_l[li]
            cs, sn = math.cos(pyaw), math.sin(pyaw)
            dx, dy = px + cs * bx - sn * by, py + sn * bx + cs * by
            desired.append((dx, dy))
            frame.append((dx, dy, cs, sn))
            tangent.append(track.tangent_at(s))
            # a leg reaches only so far up or down from the terrain under its desired foothold
            h = _height_at(self.maps.height, dx, dy)
            zd.append(h if math.isfinite(h) else float(self.z[key[li]]))
        radius = self.radius[legs - 1] * (c.stall_radius_scale if wide else 1.0)
        near = self.tree.query_ball_point(np.array(desired), radius)
        counts = [len(n) for n in near]
        n_all = sum(counts)
        out = Successors(
            np.zeros(0, np.int64), np.zeros(0, np.int64), np.zeros(0), np.zeros(0), s_t
        )
        if n_all == 0:
            return out
        cand = np.fromiter((j for n in near for j in n), dtype=np.int64, count=n_all)
        row = np.repeat(np.arange(b), counts)
        keep = np.abs(self.z[cand] - np.asarray(zd)[row]) <= c.max_height_diff_m
        rejected["height"] += n_all - int(keep.sum())
        cand, row = cand[keep], row[keep]
        if not len(cand):
            return out
        feet_xy = self.xy[feet_idx]  # (b, 4, 2)
        ok = move_is_valid(feet_xy[row], legs[row], self.xy[cand], self.pair)
        rejected["kinematics"] += len(cand) - int(ok.sum())
        cand, row = cand[ok], row[ok]
        if not len(cand):
            return out
        r = self._rows(cand, row, legs, feet_xy, torsos)
        if judge or not self.lazy:
            self._rules(r, feet_idx, legs, torsos, rejected)
            if not len(r):
                return out
        cand, row, li, cxy, moving, nyaw = r.cand, r.row, r.li, r.cxy, r.moving, r.nyaw
        penalty = r.penalty
        # the parabola's X, Y are along and across the desired torso heading (the report's
        # world X, Y for a robot heading along +x): a sideways dodge can be cheaper than an
        # overshoot
        dx, dy, cs, sn = np.array(frame)[row].T
        wx, wy = cxy[:, 0] - dx, cxy[:, 1] - dy
        ex, ey = cs * wx + sn * wy, cs * wy - sn * wx
        step_cost = c.w_x * ex * ex + c.w_y * ey * ey + c.w_c * self.cost[cand]
        if penalty is not None:
            step_cost = step_cost + penalty
        if c.w_stability > 0:
            next_legs = np.array([self.next_leg(k) for k in keys])[row]
            if c.stability_point == "support_centroid":
                margin = centroid_margin_moved(feet_xy[row], li + 1, next_legs, cxy)
            else:
                new_feet = feet_xy[row].copy()
                new_feet[np.arange(len(cand)), li] = cxy
                margin = stance_margin(new_feet, next_legs, "torso", self.base)
            step_cost = step_cost + c.w_stability * np.maximum(0.0, self.target_m - margin)
        # the estimated torso position after the move
        sums = np.array([(t.sx, t.sy) for t in torsos])[row]
        ntx = 0.25 * (sums[:, 0] - moving[:, 0] + cxy[:, 0])
        nty = 0.25 * (sums[:, 1] - moving[:, 1] + cxy[:, 1])
        if self.bc[0] or self.bc[1]:  # an off-centre torso: the rotated base-state mean taken off
            off = base_offset(self.base, nyaw)
            ntx, nty = ntx - off[:, 0], nty - off[:, 1]
        parent_near = np.column_stack([s_t, t_xy, tangent])[row]  # (n, 5): s, x, y, ux, uy
        h = self.heuristic(ntx, nty, nyaw, tuple(parent_near.T))
        return Successors(row, cand, step_cost, h, s_t)


class _Rows:
    """The candidates of a batch, one array per attribute, each row a (state, landing):
    the rules filter them all at once (``keep``)."""

    def __init__(self, **arrays: np.ndarray) -> None:
        self.__dict__.update(arrays)
        self.penalty: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self.cand)

    def keep(self, mask: np.ndarray) -> None:
        for name, value in vars(self).items():
            if value is not None:
                setattr(self, name, value[mask])


class _Shift:
    """The torso-shift check of one batch (``validity.torso_can_shift``), for any subset
    of its candidate rows, with the 3-D circles or the flat ones."""

    def __init__(self, model: StepModel, feet_xy, feet_xyz, legs, samples) -> None:
        self.m, self.feet_xy, self.feet_xyz, self.legs, self.samples = (
            model,
            feet_xy,
            feet_xyz,
            legs,
            samples,
        )

    def region(self, r: _Rows, rows: np.ndarray, three_d: bool):
        """``(ok, centre)`` of candidate rows ``rows`` of ``r`` (centre: the mean of the
        passing grid points, NaN where none passes; None without the pose check)."""
        m, c = self.m, self.m.c
        ok = torso_can_shift(
            self.feet_xyz if three_d else self.feet_xy,
            self.legs,
            m.xyz[r.cand[rows]] if three_d else r.cxy[rows],
            r.yaw[rows],
            m.base,
            m.range_r,
            m.shift_margin,
            c.shift_reach_margin_m,
            m.vrange if three_d else None,
            c.shift_max_tilt_rad,
            r.offsets[rows] if three_d else None,
            r.row[rows],
            self.samples,
            centroid=m.pose is not None,
        )
        return ok if m.pose is not None else (ok, None)


def successor_radius(c, reach: Reach) -> list[float]:
    """Each limb's successor radius: ``c.successor_radius``, or the limb's reach."""
    if c.successor_radius is not None:
        return [float(c.successor_radius)] * 4
    return [float(r) for r in reach.foot_radius]


def _height_at(height, x: float, y: float) -> float:
    """Height of the cell nearest to (x, y) (NaN outside the map or where unknown)."""
    ix = round((x - height.origin[0]) / height.resolution)
    iy = round((y - height.origin[1]) / height.resolution)
    ny, nx = height.shape
    if 0 <= ix < nx and 0 <= iy < ny:
        return float(height.data[iy, ix])
    return math.nan
