"""The report's statically stable crawl (section 2.6): torso shift, then swing, per step.

For every step of the FootstepPlan:

1. **Torso shift** to the centroid of the support triangle (the three feet that stay, shrunk
   by ``support_margin``) ∩ the five range circles (``support_region.torso_target``), at
   the terrain height under it plus the nominal height, with the rotation chosen by
   ``torso_rotation`` (``optimise`` or the report's ``fixed``). An empty region is a flag
   in ``Motion.flags`` and the torso goes to the fallback target.
2. **Swing** of the moving foot on the report's arc, its orientation slerped from the
   ground normal where it lifts to the ground normal where it lands.

Every tick is solved with full-body IK seeded from the previous tick (a failed tick counts
as an IK failure and keeps the previous joints) and checked by the collision backend with
the stance feet excused. When a segment's straight interpolation collides and its end
configurations do not, ``cspace_planner=ompl`` replaces it with an OMPL path (the moving
limb's joint space for a swing, the torso pose for a shift). A final shift settles the
torso over the last stance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from quadnav.collision.base import CollisionChecker
from quadnav.errors import ConfigError
from quadnav.gait.base import Gait, Motion
from quadnav.gait.cspace import JointSpacePlanner
from quadnav.gait.orientation import foot_rotations, slerp
from quadnav.gait.support_region import (
    TorsoTarget,
    fit_torso_xy_yaw,
    polygon_of,
    stability_margins,
    torso_target,
)
from quadnav.gait.swing import clearance_height, smooth_profile, swing_arc
from quadnav.gait.torso_rotation import TorsoRotation
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.steps.base import FootstepPlan

CSPACE_CHOICES = ("ompl", "none")
COM_CHOICES = ("torso", "links")


@dataclass
class Segment:
    """The commanded ticks of one shift or swing, before IK."""

    torso: np.ndarray  # (n, 7)
    feet: np.ndarray  # (n, 4, 3)
    quats: np.ndarray  # (n, 4, 4)
    stance: np.ndarray  # (n, 4)
    support: np.ndarray  # (k, 2) feet spanning the support polygon
    step: int
    kind: str  # "shift" | "swing"
    leg: int = 0


@dataclass(frozen=True)
class Waypoint:
    """Where the torso goes before step ``step`` (``leg`` 0: the start or the final settle)."""

    step: int
    leg: int
    centre: np.ndarray  # (3,) x, y, z
    rpy: np.ndarray  # (3,) roll, pitch, yaw
    target: TorsoTarget | None  # the support-region construction behind it


@dataclass
class Track:
    """Everything the loop records, one entry per tick."""

    torso: list = field(default_factory=list)
    joints: list = field(default_factory=list)
    feet: list = field(default_factory=list)
    stance: list = field(default_factory=list)
    ik_ok: list = field(default_factory=list)
    residual: list = field(default_factory=list)
    self_col: list = field(default_factory=list)
    env_col: list = field(default_factory=list)
    margin: list = field(default_factory=list)
    step: list = field(default_factory=list)
    phase: list = field(default_factory=list)


class CrawlGait(Gait):
    """The crawl gait; parameters default to the report's (see conf/gait/crawl.yaml)."""

    def __init__(
        self,
        rate_hz: float = 100.0,
        step_height: float | None = None,
        swing_duration_s: float = 1.0,
        shift_speed: float = 0.25,
        shift_min_duration_s: float = 0.4,
        max_rotation_rate: float = 0.5,
        support_margin: float | None = None,
        swing_clearance: float = 0.05,
        max_step_height: float = 0.3,
        height_window: float = 0.2,
        contact_height: float = 0.01,
        torso_rotation: str = "optimise",
        rotation: dict | None = None,
        cspace_planner: str = "ompl",
        cspace: dict | None = None,
        check_collisions: bool = True,
        com: str = "torso",
        settle: bool = True,
    ) -> None:
        positive = {
            "rate_hz": rate_hz,
            "swing_duration_s": swing_duration_s,
            "shift_speed": shift_speed,
            "shift_min_duration_s": shift_min_duration_s,
            "max_rotation_rate": max_rotation_rate,
        }
        for key, value in positive.items():
            if not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise ConfigError(f"gait.{key}={value}: must be a number > 0")
        nonneg = {
            "step_height": 0.0 if step_height is None else step_height,  # None: the robot's
            "support_margin": 0.0 if support_margin is None else support_margin,
            "swing_clearance": swing_clearance,
            "max_step_height": max_step_height,
            "height_window": height_window,
            "contact_height": contact_height,
        }
        for key, value in nonneg.items():
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ConfigError(f"gait.{key}={value}: must be a number >= 0 (metres)")
        if cspace_planner not in CSPACE_CHOICES:
            raise ConfigError(
                f"gait.cspace_planner={cspace_planner}: must be one of {', '.join(CSPACE_CHOICES)}"
            )
        if com not in COM_CHOICES:
            raise ConfigError(f"gait.com={com}: must be one of {', '.join(COM_CHOICES)}")
        self.dt = 1.0 / float(rate_hz)
        # None: the robot's RobotSpec.step_height (robosimian: the report's 0.12 m)
        self.step_height = None if step_height is None else float(step_height)
        self.swing_duration_s = float(swing_duration_s)
        self.shift_speed = float(shift_speed)
        self.shift_min_duration_s = float(shift_min_duration_s)
        self.max_rotation_rate = float(max_rotation_rate)
        # None: the robot's RobotSpec.support_margin (robosimian: 0.05 m)
        self.support_margin = None if support_margin is None else float(support_margin)
        self.swing_clearance = float(swing_clearance)
        self.max_step_height = float(max_step_height)
        self.height_window = float(height_window)
        self.contact_height = float(contact_height)
        self.rotation = TorsoRotation(torso_rotation, **(rotation or {}))
        self.cspace_planner = cspace_planner
        self.cspace_cfg = dict(cspace or {})
        self.planner = JointSpacePlanner(**self.cspace_cfg) if cspace_planner == "ompl" else None
        self.check_collisions = bool(check_collisions)
        self.com = com
        self.settle = bool(settle)

    # ---- terrain queries ------------------------------------------------------------------
    def _ground(self, maps: TerrainMaps, xy: np.ndarray, fallback: float) -> np.ndarray:
        """Terrain height under each point ``(n, 2)``, averaged over a small disc (torso height)."""
        xy = np.atleast_2d(xy)
        r = self.height_window
        ring = (
            np.array([[0.0, 0.0], [r, 0.0], [-r, 0.0], [0.0, r], [0.0, -r]])
            if r > 0
            else np.zeros((1, 2))
        )
        pts = xy[:, None, :] + ring[None]
        h = maps.height.value_at(pts[..., 0], pts[..., 1], outside=np.nan)
        with np.errstate(all="ignore"):
            mean = np.nanmean(np.where(np.isfinite(h), h, np.nan), axis=1)
        return np.where(np.isfinite(mean), mean, fallback)

    def _foot_quat(
        self, maps: TerrainMaps, p: np.ndarray, yaw: float, upright: np.ndarray
    ) -> np.ndarray:
        gx = maps.gradient.value_at(p[0], p[1], layer="x", outside=0.0)
        gy = maps.gradient.value_at(p[0], p[1], layer="y", outside=0.0)
        gx, gy = np.nan_to_num(gx), np.nan_to_num(gy)
        return foot_rotations(gx, gy, yaw, upright).as_quat()[0]

    # ---- the loop -------------------------------------------------------------------------
    def waypoints(self, plan: FootstepPlan, maps: TerrainMaps, spec, reach) -> list[Waypoint]:
        """The torso waypoint of every step (and the final settle), before any IK.

        Pure geometry: the support-region centroid, the terrain height and the rotation
        chosen for each step, in order (each rotation is bounded by the previous one).
        The first entry is the starting pose.
        """
        base = spec.base_state
        nominal_h = float(spec.nominal_height)
        radii = np.asarray(reach.range_radius, dtype=np.float64)
        shrink = self.support_margin if self.support_margin is not None else spec.support_margin
        feet = np.asarray(plan.initial, dtype=np.float64)
        xy, yaw = fit_torso_xy_yaw(feet[:, :2], base)
        z = float(self._ground(maps, xy, float(feet[:, 2].mean()))[0]) + nominal_h
        rpy = np.array([0.0, 0.0, yaw])
        out = [Waypoint(-1, 0, np.array([*xy, z]), rpy, None)]
        for k in range(plan.n_steps):
            leg, before, after = int(plan.legs[k]), plan.before(k), plan.stances[k]
            _, heading = fit_torso_xy_yaw(after[:, :2], base)
            heading = yaw + np.angle(np.exp(1j * (heading - yaw)))  # continuous heading
            target = torso_target(before, after, leg, heading, base, radii, shrink)
            z = float(self._ground(maps, target.xy, float(before[:, 2].mean()))[0]) + nominal_h
            centre = np.array([*target.xy, z])
            serve = np.vstack([before, after[leg - 1]])
            limbs = np.array([1, 2, 3, 4, leg])
            rpy = self.rotation.choose(
                centre, heading, rpy, serve, limbs, base, nominal_h, radii, spec.vertical_range
            )
            yaw = float(rpy[2])
            out.append(Waypoint(k, leg, centre, rpy, target))
        if self.settle:
            last = plan.stances[-1] if plan.n_steps else feet
            xy, heading = fit_torso_xy_yaw(last[:, :2], base)
            heading = yaw + np.angle(np.exp(1j * (heading - yaw)))
            z = float(self._ground(maps, xy, float(last[:, 2].mean()))[0]) + nominal_h
            centre = np.array([*xy, z])
            limbs = np.arange(1, 5)
            rpy = self.rotation.choose(
                centre, heading, rpy, last, limbs, base, nominal_h, radii, spec.vertical_range
            )
            out.append(Waypoint(max(plan.n_steps - 1, 0), 0, centre, rpy, None))
        return out

    def run(
        self, plan: FootstepPlan, maps: TerrainMaps, robot, collision: CollisionChecker
    ) -> Motion:
        """Shift, then swing, per step of ``plan``; returns the checked Motion.

        Infeasible ticks are counted (``ik_ok`` False, collision flags) and empty support
        regions flagged, never raised.
        """
        spec = robot.spec
        nominal_h = float(spec.nominal_height)
        apex = self.step_height if self.step_height is not None else float(spec.step_height)
        q_nominal = np.asarray(robot.nominal_q(), dtype=np.float64)
        uprights = self._uprights(robot, q_nominal)
        flags: list[str] = []
        track = Track()
        cspace_log: list[str] = []
        points = self.waypoints(plan, maps, spec, robot.reach)

        feet = np.asarray(plan.initial, dtype=np.float64)
        init = points[0]
        yaw = float(init.rpy[2])
        torso = np.concatenate([init.centre, Rotation.from_euler("xyz", init.rpy).as_quat()])
        quats = np.array([self._foot_quat(maps, feet[i], yaw, uprights[i]) for i in range(4)])
        state = {"q": q_nominal.copy(), "torso": torso}
        # the starting pose gets its own solve, so the first tick is a real configuration
        first = robot.ik(torso, feet, quats if spec.foot_orientation else None, seed=q_nominal)
        if first.ok:
            state["q"] = np.asarray(first.q, dtype=np.float64)
        else:
            flags.append(f"start: no IK solution for the initial stance ({first.residual:.3f} m)")

        for point in points[1:]:
            k, leg = point.step, point.leg
            last = plan.stances[-1] if plan.n_steps else feet
            before = plan.before(k) if leg else last
            if point.target is not None and point.target.empty:
                flags.append(f"step {k}: empty support region (leg {leg}); fallback target used")
            shift = self._shift(
                state["torso"], point.centre, point.rpy, before, quats, k, maps, nominal_h
            )
            self._execute(shift, robot, collision, spec, state, track, cspace_log)
            if not leg:  # the final settle
                continue
            after = plan.stances[k]
            land = self._foot_quat(maps, after[leg - 1], float(point.rpy[2]), uprights[leg - 1])
            swing = self._swing(state["torso"], before, after, leg, quats, land, k, maps, apex)
            self._execute(swing, robot, collision, spec, state, track, cspace_log)
            quats = quats.copy()
            quats[leg - 1] = land
        if not track.torso:  # an empty plan without settle: one tick standing still
            hold = self._shift(torso, init.centre, init.rpy, feet, quats, 0, maps, nominal_h)
            self._execute(hold, robot, collision, spec, state, track, cspace_log)
        return self._motion(track, robot, flags, cspace_log)

    def _uprights(self, robot, q_nominal: np.ndarray) -> np.ndarray:
        """Each foot's rotation relative to the torso on flat ground (the report's U, per robot)."""
        torso = np.asarray(robot.nominal_torso(0.0, 0.0, 0.0), dtype=np.float64)
        quats = np.asarray(robot.foot_orientations(torso, q_nominal), dtype=np.float64)
        return Rotation.from_quat(quats).as_matrix()

    # ---- segments -----------------------------------------------------------------------------
    def _shift(self, start, centre, rpy, feet, quats, step, maps, nominal_h) -> Segment:
        r0 = Rotation.from_quat(start[3:])
        r1 = Rotation.from_euler("xyz", rpy)
        angle = float((r1 * r0.inv()).magnitude())
        dist = float(np.linalg.norm(centre - start[:3]))
        # min-jerk profile: peak speed is 1.875x the mean, so the rate bound holds per tick
        duration = max(
            self.shift_min_duration_s,
            1.875 * dist / self.shift_speed,
            1.875 * angle / self.max_rotation_rate,
        )
        n = max(2, int(math.ceil(duration / self.dt)) + 1)
        # the first tick of the profile is the previous segment's last one: left out
        s = smooth_profile(np.linspace(0.0, 1.0, n))[1:]
        xy = start[:2] + s[:, None] * (centre[:2] - start[:2])
        # the height follows the (smoothed) terrain under the torso; the offsets at both ends
        # are blended in so the path starts where the torso is and ends at the target
        ends = (
            self._ground(maps, np.vstack([start[:2], centre[:2]]), centre[2] - nominal_h)
            + nominal_h
        )
        ground = self._ground(maps, xy, centre[2] - nominal_h) + nominal_h
        zs = ground + (1.0 - s) * (start[2] - ends[0]) + s * (centre[2] - ends[1])
        q = slerp(start[3:], r1.as_quat(), s)
        torso = np.column_stack([xy, zs, q])
        m = len(s)
        return Segment(
            torso=torso,
            feet=np.broadcast_to(feet, (m, 4, 3)).copy(),
            quats=np.broadcast_to(quats, (m, 4, 4)).copy(),
            stance=np.ones((m, 4), dtype=bool),
            support=feet[:, :2],
            step=step,
            kind="shift",
        )

    def _swing(self, torso, before, after, leg, quats, land, step, maps, apex) -> Segment:
        n = max(2, int(math.ceil(self.swing_duration_s / self.dt)) + 1)
        t = smooth_profile(np.linspace(0.0, 1.0, n))[1:]
        p0, pf = before[leg - 1], after[leg - 1]
        chord = p0[None, :2] + t[:, None] * (pf[:2] - p0[:2])[None]
        ground = maps.height.value_at(chord[:, 0], chord[:, 1], outside=np.nan)
        ground = np.where(np.isfinite(ground), ground, -np.inf)
        h = clearance_height(p0, pf, apex, ground, t, self.swing_clearance, self.max_step_height)
        arc = swing_arc(p0, pf, h, t)
        m = len(t)
        feet = np.broadcast_to(before, (m, 4, 3)).copy()
        feet[:, leg - 1] = arc
        qs = np.broadcast_to(quats, (m, 4, 4)).copy()
        qs[:, leg - 1] = slerp(quats[leg - 1], land, t)
        stance = np.ones((m, 4), dtype=bool)
        stance[:, leg - 1] = self._contact(maps, arc)
        stay = [i for i in range(4) if i != leg - 1]
        return Segment(
            torso=np.broadcast_to(torso, (m, 7)).copy(),
            feet=feet,
            quats=qs,
            stance=stance,
            support=before[stay, :2],
            step=step,
            kind="swing",
            leg=leg,
        )

    def _contact(self, maps: TerrainMaps, arc: np.ndarray) -> np.ndarray:
        """Which ticks of a swing still (or already) touch the ground: the runs at both ends
        where the foot is less than ``contact_height`` above the terrain. Mid-swing ticks are
        never excused, so a foot scraping the ground there is an environment collision."""
        ground = maps.height.value_at(arc[:, 0], arc[:, 1], outside=np.nan)
        low = ~((arc[:, 2] - np.nan_to_num(ground, nan=-np.inf)) >= self.contact_height)
        contact = np.zeros(len(arc), dtype=bool)
        lead = int(np.argmin(low)) if not low.all() else len(arc)
        trail = int(np.argmin(low[::-1])) if not low.all() else len(arc)
        quarter = len(arc) // 4  # never more than a quarter of the swing at each end
        contact[: min(lead, quarter)] = True
        contact[len(arc) - min(trail, quarter) :] = True
        contact[-1] = True  # the last tick has landed
        return contact

    # ---- solving and checking -----------------------------------------------------------------
    def _execute(
        self, seg: Segment, robot, collision, spec, state, track: Track, cspace_log: list
    ) -> None:
        """IK and collision for every tick of ``seg``; OMPL replaces a colliding transition."""
        use_quats = bool(spec.foot_orientation)
        n = len(seg.torso)
        q_prev = state["q"]
        q_start = q_prev
        # the whole segment's targets are known up front: one batched solve (ik_batch), then
        # a failed tick keeps the previous configuration, as a tick-by-tick loop would
        qs, ok, residual = _solve_segment(robot, seg, use_quats, q_prev)
        joints = np.empty((n, len(q_prev)))
        for i in range(n):
            if ok[i]:
                q_prev = qs[i]
            joints[i] = q_prev
        self_col, env_col = self._check(collision, seg.torso, joints, seg.stance)
        feet = seg.feet
        if self.planner is not None and np.any(self_col | env_col) and ok[-1]:
            planned = self._replan(seg, robot, collision, q_start, joints, ok, cspace_log)
            # a planned transition is kept only when it is better than the straight one
            if planned is not None and not _not_better(planned[2:], (ok, self_col, env_col)):
                torso, joints, ok, self_col, env_col = planned
                seg.torso = torso
                feet = np.asarray(
                    [robot.foot_positions(t, q) for t, q in zip(torso, joints, strict=True)]
                )
            elif planned is not None:
                cspace_log.append(f"step {seg.step} {seg.kind}: planned path not better, dropped")
        state["q"] = joints[-1].copy()
        state["torso"] = seg.torso[-1].copy()
        com = seg.torso[:, :2] if self.com == "torso" else self._com(robot, seg.torso, joints)
        margin = stability_margins(com, polygon_of(seg.support))
        track.torso.append(seg.torso)
        track.joints.append(joints)
        track.feet.append(feet)
        track.stance.append(seg.stance)
        track.ik_ok.append(ok)
        track.residual.append(residual)
        track.self_col.append(self_col)
        track.env_col.append(env_col)
        track.margin.append(margin)
        track.step.append(np.full(n, seg.step))
        track.phase.append(np.full(n, 0 if seg.kind == "shift" else 1, dtype=np.int8))

    def _check(self, collision, torso, joints, stance) -> tuple[np.ndarray, np.ndarray]:
        n = len(torso)
        self_col = np.zeros(n, dtype=bool)
        env_col = np.zeros(n, dtype=bool)
        if not self.check_collisions:
            return self_col, env_col
        if hasattr(collision, "check_batch"):  # one batched broad phase for the segment
            self_col, env_col = collision.check_batch(torso, joints, stance)
            return np.asarray(self_col, dtype=bool), np.asarray(env_col, dtype=bool)
        for i in range(n):
            report = collision.check(torso[i], joints[i], stance[i])
            self_col[i] = report.self_collision
            env_col[i] = report.env_collision
        return self_col, env_col

    def _free(self, collision, torso, q, stance) -> bool:
        report = collision.check(torso, q, stance)
        return not (report.self_collision or report.env_collision)

    def _replan(self, seg: Segment, robot, collision, q0, joints, ok, cspace_log):
        """An OMPL transition for a colliding segment whose end configurations are free.

        Returns ``(torso, joints, ok, self_col, env_col)`` for the whole segment, or None.
        """
        if seg.kind != "swing":
            q1 = joints[-1]
            free0 = self._free(collision, seg.torso[0], q0, seg.stance[0])
            if not (free0 and self._free(collision, seg.torso[-1], q1, seg.stance[-1])):
                cspace_log.append(f"step {seg.step} shift: end configuration in collision")
                return None
            return self._replan_shift(seg, robot, collision, q0, cspace_log)
        # a swing: plan between the first and last ticks where the foot is off the ground
        # (the lift-off and touch-down ticks stay on the arc), foot not excused in between
        leg = seg.leg
        air = np.flatnonzero(~seg.stance[:, leg - 1])
        if len(air) < 2 or not (ok[air[0]] and ok[air[-1]]):
            cspace_log.append(f"step {seg.step} swing: no free lift-off/touch-down to plan between")
            return None
        i0, i1 = int(air[0]), int(air[-1])
        stance, torso = seg.stance[i0], seg.torso[i0]
        qa, qb = joints[i0], joints[i1]
        if not (
            self._free(collision, torso, qa, stance) and self._free(collision, torso, qb, stance)
        ):
            cspace_log.append(f"step {seg.step} swing: lift-off or touch-down in collision")
            return None
        idx = np.asarray(robot.limb_joints(leg))
        base_q = qb.copy()

        def valid(x: np.ndarray) -> bool:
            q = base_q.copy()
            q[idx] = x
            return self._free(collision, torso, q, stance)

        path = self.planner.plan(
            qa[idx], qb[idx], robot.lower[idx], robot.upper[idx], valid, i1 - i0 + 1
        )
        if path is None:
            cspace_log.append(f"step {seg.step} swing: no joint-space path found")
            return None
        out = joints.copy()
        out[i0 : i1 + 1] = qb
        out[i0 : i1 + 1, idx] = path
        self_col, env_col = self._check(collision, seg.torso, out, seg.stance)
        cspace_log.append(f"step {seg.step} swing: planned in limb {leg}'s joint space")
        return seg.torso, out, ok.copy(), self_col, env_col

    def _replan_shift(self, seg: Segment, robot, collision, q0, cspace_log):
        """A torso path (x, y, z, roll, pitch, yaw) whose IK configurations are collision-free."""
        use_quats = bool(robot.spec.foot_orientation)
        feet, quats = seg.feet[0], seg.quats[0]
        stance = seg.stance[0]
        start = np.concatenate([seg.torso[0, :3], _rpy(seg.torso[0])])
        goal = np.concatenate([seg.torso[-1, :3], _rpy(seg.torso[-1])])
        goal[3:] = start[3:] + np.angle(np.exp(1j * (goal[3:] - start[3:])))
        pad = np.array([0.15, 0.15, 0.1, 0.3, 0.3, 0.3])
        lower = np.minimum(start, goal) - pad
        upper = np.maximum(start, goal) + pad

        def pose(x: np.ndarray) -> np.ndarray:
            return np.concatenate([x[:3], Rotation.from_euler("xyz", x[3:]).as_quat()])

        def valid(x: np.ndarray) -> bool:
            res = robot.ik(pose(x), feet, quats if use_quats else None, seed=q0)
            return bool(res.ok) and self._free(collision, pose(x), res.q, stance)

        path = self.planner.plan(start, goal, lower, upper, valid, len(seg.torso))
        if path is None:
            cspace_log.append(f"step {seg.step} shift: no torso path found")
            return None
        torso = np.array([pose(x) for x in path])
        m = len(torso)
        path_seg = Segment(
            torso=torso,
            feet=np.broadcast_to(feet, (m, 4, 3)),
            quats=np.broadcast_to(quats, (m, 4, 4)),
            stance=seg.stance,
            support=seg.support,
            step=seg.step,
            kind=seg.kind,
        )
        qs, ok, _ = _solve_segment(robot, path_seg, use_quats, q0)
        joints = np.empty((m, len(q0)))
        q_prev = q0
        for i in range(m):  # a failed tick keeps the previous configuration
            if ok[i]:
                q_prev = qs[i]
            joints[i] = q_prev
        self_col, env_col = self._check(collision, torso, joints, seg.stance)
        cspace_log.append(f"step {seg.step} shift: planned in torso pose space")
        return torso, joints, ok, self_col, env_col

    def _com(self, robot, torso: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """Mass-weighted centre of mass (x, y) of every link, per tick."""
        masses = np.asarray(robot.link_masses(), dtype=np.float64)
        if hasattr(robot, "link_matrices_batch"):  # one vectorised FK for the segment
            xy = np.asarray(robot.link_matrices_batch(torso, joints))[..., :2, 3]
            return xy.transpose(0, 2, 1) @ masses / masses.sum()
        out = np.empty((len(torso), 2))
        for i, (t, q) in enumerate(zip(torso, joints, strict=True)):
            poses = np.asarray(robot.link_poses(t, q))
            out[i] = masses @ poses[:, :2] / masses.sum()
        return out

    def _motion(self, track: Track, robot, flags: list[str], cspace_log: list[str]) -> Motion:
        cat = np.concatenate
        n_cspace = sum("planned" in s for s in cspace_log)
        return Motion(
            dt=self.dt,
            torso=cat(track.torso),
            joints=cat(track.joints),
            feet=cat(track.feet),
            stance=cat(track.stance),
            ik_ok=cat(track.ik_ok),
            self_collision=cat(track.self_col),
            env_collision=cat(track.env_col),
            stability_margin=cat(track.margin),
            step_index=cat(track.step),
            joint_names=tuple(robot.joint_names),
            flags=tuple(flags),
            extras={
                "phase": cat(track.phase),  # 0 torso shift, 1 swing
                "ik_residual": cat(track.residual),
                "cspace_log": tuple(cspace_log),
                "cspace_paths": n_cspace,
                "torso_rotation": self.rotation.mode,
                "cspace_planner": self.cspace_planner,
            },
        )


def _solve_segment(robot, seg: Segment, use_quats: bool, seed: np.ndarray):
    """``(q (n, n_joints), ok (n,), residual (n,))`` of every tick of ``seg``: batched when
    the robot model offers ``ik_batch``, otherwise tick by tick seeded from the last answer."""
    quats = seg.quats if use_quats else None
    if hasattr(robot, "ik_batch"):
        q, ok, residual = robot.ik_batch(seg.torso, seg.feet, quats, seed=seed)
        return np.asarray(q, dtype=np.float64), np.asarray(ok, dtype=bool), np.asarray(residual)
    n = len(seg.torso)
    q = np.empty((n, len(seed)))
    ok = np.zeros(n, dtype=bool)
    residual = np.zeros(n)
    q_prev = seed
    for i in range(n):
        res = robot.ik(seg.torso[i], seg.feet[i], None if quats is None else quats[i], seed=q_prev)
        ok[i], residual[i] = bool(res.ok), float(res.residual)
        q[i] = res.q
        if res.ok:
            q_prev = np.asarray(res.q, dtype=np.float64)
    return q, ok, residual


def _not_better(new: tuple, old: tuple) -> bool:
    """True when (ok, self_col, env_col) ``new`` has at least as many bad ticks as ``old``."""
    bad_new = np.count_nonzero(~new[0]) + np.count_nonzero(new[1] | new[2])
    bad_old = np.count_nonzero(~old[0]) + np.count_nonzero(old[1] | old[2])
    return bool(bad_new >= bad_old)


def _rpy(torso: np.ndarray) -> np.ndarray:
    return Rotation.from_quat(torso[3:]).as_euler("xyz")
