"""The report's statically stable crawl (section 2.6): torso shift, then swing, per step.

For every step of the FootstepPlan:

1. **Torso shift** to the centroid of the support triangle (the three feet that stay, shrunk
   by ``support_margin``) ∩ the five range circles, each shrunk by its foot's offset from
   the plane of the feet (``support_region.torso_target``, ``reach_model``); where no
   torso height serves the step there and one serves it better over the centre of the
   flat circles' region, that centre (the step planner's ``pose_check.PoseCheck``, the same
   test: a torso raised over a terrace's edge serves a foot below it). The height
   and the rotation are chosen together (``torso_rotation.TorsoPose``) so that every limb
   the waypoint serves (the stance, the moving foot's whole swing) is inside its reach
   band and the torso clears the terrain (``torso_height=terrain``: the report's terrain
   under the torso plus the nominal height). The height blends between waypoints. An
   empty region is a flag in ``Motion.flags`` and the torso goes to the fallback target.
2. **Swing** of the moving foot: straight up off its foothold, across above the terrain
   within the foot's radius, straight down (``swing.lifted_arc``), its orientation slerped
   from the ground normal where it lifts to the ground normal where it lands while it
   crosses.

Every tick is solved with full-body IK seeded from the previous tick (a failed tick counts
as an IK failure and takes the solver's best effort) and checked by the collision backend
with the stance feet excused (a swing foot rising straight off its foothold is still in
stance while it touches the terrain within its radius). When a segment collides,
``cspace_planner=ompl`` replaces its bad stretch with an OMPL path from the last clear
configuration before it to the first clear one after it (the moving limb's joint space for
a swing, the torso pose for a shift). A final shift settles the torso over the last stance.

Closed loop (``max_replans``): a step whose motion is not clean is undone and the rest of
the walk re-planned by the step planner, from that step's stance or further back
(``replan_start``: a failed shift, or the same step failing again, is the stance's fault).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from quadnav.collision.base import CollisionChecker
from quadnav.errors import ConfigError
from quadnav.gait.base import Gait, Motion
from quadnav.gait.cspace import JointSpacePlanner
from quadnav.gait.orientation import foot_rotations, slerp
from quadnav.gait.segment import Segment, solve_segment
from quadnav.gait.support_region import (
    TorsoTarget,
    fit_torso_xy_yaw,
    plane_offsets,
    polygon_of,
    stability_margins,
    torso_target,
)
from quadnav.gait.swing import ACROSS, lift_clearance, lifted_arc, smooth_profile
from quadnav.gait.torso_rotation import TorsoPose, TorsoRotation
from quadnav.gait.transitions import CSpaceTransitions, _not_better
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.steps.base import FootstepPlan
from quadnav.planning.steps.pose_check import PoseCheck, serve_slack
from quadnav.planning.steps.validity import plane_fit_moved, torso_can_shift
from quadnav.robot.reach_model import reach_band
from quadnav.robot.torso_reach import (
    BODY_CLEARANCE,
    BODY_GROUND_RADIUS,
    FOLD_MARGIN,
    body_points,
    upright_rotations,
)
from quadnav.validate import integer, one_of

SWING_HEIGHTS = ("apex", "per_distance")
CSPACE_CHOICES = ("ompl", "none")
HEIGHT_CHOICES = ("reach", "terrain")
# robosimian's (0.65 m nominal height) defaults of the nulls, scaled to other robots
# (BODY_CLEARANCE, FOLD_MARGIN: robot/torso_reach.py, which the step planner reads too)
HEIGHT_SPAN, SLACK_TARGET = 0.3, 0.1
# _clear_pose's nudges of a waypoint whose stance touches something, nearest first:
# (dx, dy, dz) m and (droll, dpitch, dyaw) rad
_Z, _R = np.zeros(3), np.zeros(3)
POSE_NUDGES = tuple(
    (_Z + np.array(d), _R + np.array(r))
    for d, r in (
        ((0, 0, 0.03), (0, 0, 0)),
        ((0, 0, -0.03), (0, 0, 0)),
        ((0, 0, 0), (0, 0, 0.05)),
        ((0, 0, 0), (0, 0, -0.05)),
        ((0.03, 0, 0), (0, 0, 0)),
        ((-0.03, 0, 0), (0, 0, 0)),
        ((0, 0.03, 0), (0, 0, 0)),
        ((0, -0.03, 0), (0, 0, 0)),
        ((0, 0, 0.06), (0, 0, 0)),
        ((0, 0, -0.06), (0, 0, 0)),
        ((0, 0, 0), (0, 0, 0.1)),
        ((0, 0, 0), (0, 0, -0.1)),
    )
)  # metres: a body point keeps clear of the terrain within this of it
# the closed loop re-plans from at most this many steps back (a cycle: the foot in the way
# was put down within the last four steps)
MAX_BACKTRACK = 4
GROUND_RING = 12  # directions of the ring of points a foot's nearby terrain is sampled on
COM_CHOICES = ("torso", "links")


# the closed loop's re-plan: (stance's foothold indices (4,), next leg, banned moves) ->
# a plan from that stance, or None when there is none
Replan = Callable[[np.ndarray, int, frozenset], FootstepPlan | None]


@dataclass(frozen=True)
class Waypoint:
    """Where the torso goes before step ``step`` (``leg`` 0: the start or the final settle)."""

    step: int
    leg: int
    centre: np.ndarray  # (3,) x, y, z
    rpy: np.ndarray  # (3,) roll, pitch, yaw
    target: TorsoTarget | None  # the support-region construction behind it
    slack: float = float("nan")  # the reach model's least limb slack at this pose (m)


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

    def clean_since(self, mark: int) -> bool:
        """No IK failure, collision or lost stability in the segments from ``mark`` on."""
        return all(
            ok.all() and not (s | e).any() and (m > 0).all()
            for ok, s, e, m in zip(
                self.ik_ok[mark:],
                self.self_col[mark:],
                self.env_col[mark:],
                self.margin[mark:],
                strict=True,
            )
        )

    def truncate(self, mark: int) -> None:
        """Forget the segments from ``mark`` on (a step undone by the closed loop)."""
        for f in dataclasses.fields(self):
            del getattr(self, f.name)[mark:]


class CrawlGait(CSpaceTransitions, Gait):
    """The crawl gait; parameters default to the report's (see conf/gait/crawl.yaml)."""

    def __init__(
        self,
        rate_hz: float = 100.0,
        step_height: float | None = None,
        swing_height: str = "apex",
        swing_duration_s: float = 1.0,
        shift_speed: float = 0.25,
        shift_min_duration_s: float = 0.4,
        max_rotation_rate: float = 0.5,
        swing_clearance: float = 0.05,
        max_step_height: float = 0.3,
        max_foot_tilt_rad: float | None = 0.6,
        height_window: float = 0.2,
        contact_height: float = 0.01,
        torso_height: str = "reach",
        height_span: float | None = None,
        body_clearance: float | None = None,
        height_weight: float = 4.0,
        level_weight: float = 0.1,
        slack_scale: float = 0.01,
        slack_target: float | None = None,
        fold_margin: float | None = None,
        swing_min_phase: float = 0.15,
        torso_rotation: str = "optimise",
        rotation: dict | None = None,
        cspace_planner: str = "ompl",
        cspace: dict | None = None,
        check_collisions: bool = True,
        com: str = "torso",
        settle: bool = True,
        max_replans: int = 10,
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
            "swing_clearance": swing_clearance,
            "max_step_height": max_step_height,
            "max_foot_tilt_rad": 0.0 if max_foot_tilt_rad is None else max_foot_tilt_rad,
            "height_window": height_window,
            "contact_height": contact_height,
            "height_span": 0.0 if height_span is None else height_span,  # None: the robot's
            "body_clearance": 0.0 if body_clearance is None else body_clearance,
            "height_weight": height_weight,
            "level_weight": level_weight,
            "slack_target": 0.0 if slack_target is None else slack_target,
            "fold_margin": 0.0 if fold_margin is None else fold_margin,
        }
        for key, value in nonneg.items():
            if not (isinstance(value, int | float) and math.isfinite(value) and value >= 0):
                raise ConfigError(f"gait.{key}={value}: must be a number >= 0 (metres)")
        if not (isinstance(slack_scale, int | float) and slack_scale > 0):
            raise ConfigError(f"gait.slack_scale={slack_scale}: must be a number > 0 (metres)")
        if not (isinstance(swing_min_phase, int | float) and 0 < swing_min_phase < 1 / 3):
            raise ConfigError(
                f"gait.swing_min_phase={swing_min_phase}: must be in (0, 1/3) (share of a swing)"
            )
        if torso_height not in HEIGHT_CHOICES:
            raise ConfigError(
                f"gait.torso_height={torso_height}: must be one of {', '.join(HEIGHT_CHOICES)}"
            )
        if cspace_planner not in CSPACE_CHOICES:
            raise ConfigError(
                f"gait.cspace_planner={cspace_planner}: must be one of {', '.join(CSPACE_CHOICES)}"
            )
        if com not in COM_CHOICES:
            raise ConfigError(f"gait.com={com}: must be one of {', '.join(COM_CHOICES)}")
        self.dt = 1.0 / float(rate_hz)
        # None: the robot's RobotSpec.step_height (robosimian: the report's 0.12 m)
        self.step_height = None if step_height is None else float(step_height)
        # apex: step_height is the swing's height (m); per_distance: a factor on the horizontal
        # step distance D, apex = step_height * D (the report's code: h 4 d (D - d) / D)
        self.swing_height = one_of(swing_height, "gait.swing_height", SWING_HEIGHTS)
        self.swing_duration_s = float(swing_duration_s)
        self.shift_speed = float(shift_speed)
        self.shift_min_duration_s = float(shift_min_duration_s)
        self.max_rotation_rate = float(max_rotation_rate)
        self.swing_clearance = float(swing_clearance)
        self.max_step_height = float(max_step_height)
        # a foot normal to the ground tilts at most this: on a block's edge or corner the
        # height map's gradient (59 deg at a corner of a 0.23 m block) is no surface a sole
        # can stand on, the foot rests on the edge, and a limb asked to turn its foot that
        # far failed its IK for 100+ ticks (blocks seed 6). None: the report's, unbounded
        self.max_foot_tilt = None if max_foot_tilt_rad is None else float(max_foot_tilt_rad)
        self.height_window = float(height_window)
        self.contact_height = float(contact_height)
        self.torso_height = torso_height
        # None: robosimian's values (0.3, 0.05, 0.1 m at 0.65 m) scaled by the nominal height
        self.height_span = None if height_span is None else float(height_span)
        self.body_clearance = None if body_clearance is None else float(body_clearance)
        self.slack_target = None if slack_target is None else float(slack_target)
        self.fold_margin = None if fold_margin is None else float(fold_margin)
        self.height_weight = float(height_weight)
        self.level_weight = float(level_weight)
        self.slack_scale = float(slack_scale)
        self.swing_min_phase = float(swing_min_phase)
        self.rotation = TorsoRotation(torso_rotation, **(rotation or {}))
        # in terrain mode the height is the terrain's (no span to search): only the attitude
        self.cspace_planner = cspace_planner
        self.cspace_cfg = dict(cspace or {})
        self.planner = JointSpacePlanner(**self.cspace_cfg) if cspace_planner == "ompl" else None
        self.check_collisions = bool(check_collisions)
        self.com = com
        self.settle = bool(settle)
        self.max_replans = integer(max_replans, "gait.max_replans", ge=0)
        # run() takes the step planner's re-plan (the pipeline passes it when this is set)
        self.closed_loop = self.max_replans > 0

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

    def _ground_max(self, maps: TerrainMaps, xy: np.ndarray, radius: float) -> np.ndarray:
        """Highest terrain within ``radius`` of each point ``(n, 2)``: a foot sphere of that
        radius whose sole is above it clears the terrain (sampled at the centre and on rings
        at the radius and half of it; outside the map: -inf)."""
        xy = np.atleast_2d(xy)
        angles = np.linspace(0.0, 2 * np.pi, GROUND_RING, endpoint=False)
        ring = np.column_stack([np.cos(angles), np.sin(angles)])
        ring = np.vstack([[0.0, 0.0], radius * ring, 0.5 * radius * ring])
        pts = xy[:, None, :] + ring[None]
        h = maps.height.value_at(pts[..., 0], pts[..., 1], outside=np.nan)
        h = np.where(np.isfinite(h), h, -np.inf)
        return h.max(axis=1)

    def rested(self, plan: FootstepPlan, maps: TerrainMaps, radius: float) -> FootstepPlan:
        """``plan`` with every foothold's height where the foot sphere rests on the terrain.

        A plan's foothold height is the map's under the foot's centre; beside or across an
        edge the sphere then sits in the terrain (the stance rule allows 2 cm). Resting on
        it, the sole is at max over the terrain within the radius of h - (r - sqrt(r^2 - d^2)),
        d the point's distance from the centre: never below the plan's, the same on a plane,
        and at most a radius above it (more is a wall beside the foot).
        """
        angles = np.linspace(0.0, 2 * np.pi, GROUND_RING, endpoint=False)
        ring = np.column_stack([np.cos(angles), np.sin(angles)])
        fractions = np.array([0.5, 0.75, 1.0])
        offsets = np.vstack([[0.0, 0.0], *(f * radius * ring for f in fractions)])
        drop = radius - np.sqrt(np.maximum(radius**2 - np.sum(offsets**2, axis=1), 0.0))

        def rest(feet: np.ndarray) -> np.ndarray:
            pts = feet[..., None, :2] + offsets
            h = maps.height.value_at(pts[..., 0], pts[..., 1], outside=np.nan)
            top = np.max(np.where(np.isfinite(h), h - drop, -np.inf), axis=-1)
            out = feet.copy()
            # a rise of more than the radius is a wall beside the foot, not an edge under it:
            # the sphere cannot rest there, and the plan's height is kept
            rise = top - feet[..., 2]
            out[..., 2] = np.where((rise > 0) & (rise <= radius), top, feet[..., 2])
            return out

        return dataclasses.replace(
            plan, initial=rest(np.asarray(plan.initial)), stances=rest(np.asarray(plan.stances))
        )

    def _foot_quat(
        self, maps: TerrainMaps, p: np.ndarray, yaw: float, upright: np.ndarray
    ) -> np.ndarray:
        gx = maps.gradient.value_at(p[0], p[1], layer="x", outside=0.0)
        gy = maps.gradient.value_at(p[0], p[1], layer="y", outside=0.0)
        gx, gy = np.nan_to_num(gx), np.nan_to_num(gy)
        if self.max_foot_tilt is not None:
            slope = float(np.hypot(gx, gy))
            limit = math.tan(self.max_foot_tilt)
            if slope > limit:
                gx, gy = gx * limit / slope, gy * limit / slope
        return foot_rotations(gx, gy, yaw, upright).as_quat()[0]

    def _lift(self, maps: TerrainMaps, p0, pf, apex: float, radius: float) -> float:
        """The swing's lift above its higher foothold: clear of the terrain within the foot's
        radius all along the horizontal path, footholds included."""
        distance = float(np.hypot(*(pf[:2] - p0[:2])))
        if self.swing_height == "per_distance":
            apex = apex * distance
        u = np.linspace(0.0, 1.0, max(2, int(np.ceil(distance / 0.02)) + 1))
        path = p0[None, :2] + u[:, None] * (pf[:2] - p0[:2])[None]
        ground = self._ground_max(maps, path, radius)
        return lift_clearance(p0, pf, apex, ground, self.swing_clearance, self.max_step_height)

    def _served_xy(self, check, target, feet, pf, leg, heading, base, radii, shrink, tilt):
        """Where the torso goes for a step: the support region's centre (``target``), unless
        no torso height serves the step there with ``serve_slack`` to spare and one serves it
        better over the centre of the region the flat range circles leave (the step
        planner's ``PoseCheck`` fallback, the same test: the 3-D circles assume the torso at
        its nominal height over the plane of the feet, and a torso raised over a terrace's
        edge serves a foot below it)."""
        if check is None:
            return target.xy
        grad = plane_fit_moved(feet, pf[None], tilt)[1]
        li = np.array([leg - 1])

        def slack(xy: np.ndarray) -> float:
            return float(
                check.slack(feet[None], li, pf[None], xy[None], np.array([heading]), grad)[0]
            )

        here = slack(target.xy) if not target.empty else -np.inf
        if here >= serve_slack(check.nominal):
            return target.xy
        ok, flat = torso_can_shift(
            feet[:, :2],
            leg,
            pf[None, :2],
            np.array([heading]),
            base,
            radii,
            shrink,
            0.0,
            centroid=True,
        )
        if ok[0] and slack(flat[0]) > here:
            return flat[0]
        return target.xy

    @staticmethod
    def _scaled(value: float | None, robosimian: float, spec) -> float:
        """``value``, or robosimian's (at its 0.65 m nominal height) scaled to the robot."""
        return float(value) if value is not None else robosimian / 0.65 * spec.nominal_height

    def _pose(self, spec) -> TorsoPose:
        """The height-and-attitude chooser for this robot (the nulls scaled to its size)."""
        span = self._scaled(self.height_span, HEIGHT_SPAN, spec)
        return TorsoPose(
            self.rotation,
            span if self.torso_height == "reach" else 0.0,  # terrain: only the attitude
            self.height_weight,
            self.level_weight,
            self.slack_scale,
            self._scaled(self.slack_target, SLACK_TARGET, spec),
            self._scaled(self.fold_margin, FOLD_MARGIN, spec),
        )

    # ---- the loop -------------------------------------------------------------------------
    def waypoints(self, plan: FootstepPlan, maps: TerrainMaps, robot) -> list[Waypoint]:
        """The torso waypoint of every step (and the final settle), before any IK.

        Pure geometry: the support-region centroid (range circles shrunk by each foot's
        offset from the plane of the feet), then height and attitude chosen together
        (``TorsoPose``) so every limb the waypoint serves is inside its reach band: the
        stance, and the moving foot's whole swing (lift-off, the corners above both
        footholds, the landing). Each attitude is bounded by the previous one. The first
        entry is the starting pose.
        """
        spec = robot.spec
        plan = self.rested(plan, maps, float(spec.foot_radius))
        base = spec.base_state
        nominal_h = float(spec.nominal_height)
        radii = np.asarray(robot.reach.range_radius, dtype=np.float64)
        # the robot's, as the step planner's torso-shift check reads it: one number for both
        # (robot.support_margin overrides robots/<name>/robot.yaml's)
        shrink = float(spec.support_margin)
        apex = self.step_height if self.step_height is not None else float(spec.step_height)
        band = reach_band(robot)
        pose = self._pose(spec)
        clearance = self._scaled(self.body_clearance, BODY_CLEARANCE, spec)
        uprights, body = _torso_geometry(robot)
        # the range circles' vertical profile: the model's sampled one, unless the config
        # gives the ellipse's range (rotation.vertical_range), or the reach has none
        vertical = getattr(robot.reach, "vertical", None)
        if self.rotation.vertical_range:
            vrange = float(self.rotation.vertical_range)
        elif vertical is not None:
            vrange = vertical
        else:
            vrange = float(spec.vertical_range)
        tilt = self.rotation.max_tilt if self.rotation.mode == "optimise" else 0.0
        torso = getattr(robot.reach, "torso", None)
        check = (
            PoseCheck(torso, maps.height, nominal_h, apex)
            if torso is not None and self.torso_height == "reach"
            else None
        )

        def rotations(points: np.ndarray, limbs: np.ndarray, yaw: float) -> np.ndarray:
            quats = [
                self._foot_quat(maps, p, yaw, uprights[i - 1])
                for p, i in zip(points, limbs, strict=True)
            ]
            return Rotation.from_quat(np.asarray(quats)).as_matrix()

        def under(xy: np.ndarray, yaw: float) -> np.ndarray:
            """The terrain near each body point (the torso over ``xy`` at ``yaw``) + clearance."""
            c, sn = np.cos(yaw), np.sin(yaw)
            pts = xy + body[:, :2] @ np.array([[c, sn], [-sn, c]])
            return self._ground_max(maps, pts, BODY_GROUND_RADIUS) + clearance

        def z_guess(xy: np.ndarray, feet: np.ndarray) -> float:
            if self.torso_height == "terrain":  # the report: terrain under the torso + nominal
                return float(self._ground(maps, xy, float(feet[:, 2].mean()))[0]) + nominal_h
            return float(feet[:, 2].mean()) + nominal_h

        feet = np.asarray(plan.initial, dtype=np.float64)
        xy, yaw = fit_torso_xy_yaw(feet[:, :2], base)
        limbs4 = np.arange(1, 5)
        z, rpy, slack = pose.choose(
            xy,
            z_guess(xy, feet),
            yaw,
            None,
            feet,
            rotations(feet, limbs4, yaw),
            limbs4,
            band,
            body,
            under(xy, yaw),
        )
        out = [Waypoint(-1, 0, np.array([*xy, z]), rpy, None, slack)]
        for k in range(plan.n_steps):
            leg, before, after = int(plan.legs[k]), plan.before(k), plan.stances[k]
            _, heading = fit_torso_xy_yaw(after[:, :2], base)
            heading = yaw + np.angle(np.exp(1j * (heading - yaw)))  # continuous heading
            p0, pf = before[leg - 1], after[leg - 1]
            serve5 = np.vstack([before, pf])
            target = torso_target(
                before,
                after,
                leg,
                heading,
                base,
                radii,
                shrink,
                vertical_offset=plane_offsets(serve5, tilt),
                vertical_range=vrange,
            )
            xy = self._served_xy(check, target, before, pf, leg, heading, base, radii, shrink, tilt)
            top = max(p0[2], pf[2]) + self._lift(maps, p0, pf, apex, spec.foot_radius)
            corners = np.array([[*p0[:2], top], [*((p0[:2] + pf[:2]) / 2), top], [*pf[:2], top]])
            serve = np.vstack([serve5, corners])
            limbs = np.array([1, 2, 3, 4, leg, leg, leg, leg])
            rots = rotations(serve, limbs, heading)
            rots[5] = rots[leg - 1]  # above the lift-off the foot is still turned as it was
            previous = np.concatenate([[z], rpy])
            z, rpy, slack = pose.choose(
                xy,
                z_guess(xy, before),
                heading,
                previous,
                serve,
                rots,
                limbs,
                band,
                body,
                under(xy, heading),
            )
            yaw = float(rpy[2])
            out.append(Waypoint(k, leg, np.array([*xy, z]), rpy, target, slack))
        if self.settle:
            last = plan.stances[-1] if plan.n_steps else feet
            xy, heading = fit_torso_xy_yaw(last[:, :2], base)
            heading = yaw + np.angle(np.exp(1j * (heading - yaw)))
            previous = np.concatenate([[z], rpy])
            z, rpy, slack = pose.choose(
                xy,
                z_guess(xy, last),
                heading,
                previous,
                last,
                rotations(last, limbs4, heading),
                limbs4,
                band,
                body,
                under(xy, heading),
            )
            out.append(Waypoint(max(plan.n_steps - 1, 0), 0, np.array([*xy, z]), rpy, None, slack))
        return out

    def run(
        self,
        plan: FootstepPlan,
        maps: TerrainMaps,
        robot,
        collision: CollisionChecker,
        replan: Replan | None = None,
    ) -> Motion:
        """Shift, then swing, per step of ``plan``; returns the checked Motion.

        Infeasible ticks are counted (``ik_ok`` False, collision flags) and empty support
        regions flagged, never raised.

        Closed loop (``replan``, the step planner's, and ``max_replans`` > 0): each step's
        motion (its shift and its swing) is checked before the walk goes on. When it is not
        clean (an IK failure, a collision or no stability margin on any tick) the step is
        undone and the rest of the walk re-planned from the stance it started from, with
        that move, and every move banned before from there, banned. At most ``max_replans``
        times per walk; a step no re-plan can replace is walked as planned (and counted).
        ``Motion.extras``: ``step_replans`` and, after any, the ``plan`` walked.
        """
        spec = robot.spec
        apex = self.step_height if self.step_height is not None else float(spec.step_height)
        q_nominal = np.asarray(robot.nominal_q(), dtype=np.float64)
        uprights = _torso_geometry(robot)[0]
        flags: list[str] = []
        track = Track()
        cspace_log: list[str] = []
        plan = self.rested(plan, maps, float(spec.foot_radius))
        points = self.waypoints(plan, maps, robot)

        feet = np.asarray(plan.initial, dtype=np.float64)
        init = points[0]
        yaw = float(init.rpy[2])
        torso = np.concatenate([init.centre, Rotation.from_euler("xyz", init.rpy).as_quat()])
        quats = np.array([self._foot_quat(maps, feet[i], yaw, uprights[i]) for i in range(4)])
        state = {"q": q_nominal.copy(), "torso": torso, "maps": maps, "cspace_log": cspace_log}
        # the starting pose gets its own solve, so the first tick is a real configuration
        first = robot.ik(torso, feet, quats if spec.foot_orientation else None, seed=q_nominal)
        if first.ok:
            state["q"] = np.asarray(first.q, dtype=np.float64)
        else:
            flags.append(f"start: no IK solution for the initial stance ({first.residual:.3f} m)")

        replans, banned = 0, set()
        failures: dict[int, int] = {}  # step -> how often it was not clean
        history: list[_Undo] = []  # how to undo each step walked, the last one last
        # a hand-made plan has no foothold indices to re-plan from (a planner's always has)
        indexed = bool(np.all(plan.indices >= 0))
        i = 1
        while i < len(points):
            point = points[i]
            k, leg = point.step, point.leg
            last = plan.stances[-1] if plan.n_steps else feet
            before = plan.before(k) if leg else last
            undo = _Undo(i, k, len(track.torso), len(flags), len(cspace_log), dict(state), quats)
            if point.target is not None and point.target.empty:
                flags.append(f"step {k}: empty support region (leg {leg}); fallback target used")
            if self.check_collisions and self.torso_height == "reach":  # terrain: the report's
                after = plan.stances[k] if leg else last
                point = self._clear_pose(point, before, after, quats, robot, collision, state)
            shift = self._shift(state["torso"], point.centre, point.rpy, before, quats, k, maps)
            self._execute(shift, robot, collision, spec, state, track, cspace_log)
            shift_clean = track.clean_since(undo.mark)
            if not leg:  # the final settle
                i += 1
                continue
            after = plan.stances[k]
            land = self._foot_quat(maps, after[leg - 1], float(point.rpy[2]), uprights[leg - 1])
            swing = self._swing(
                state["torso"], before, after, leg, quats, land, k, maps, apex, spec.foot_radius
            )
            self._execute(swing, robot, collision, spec, state, track, cspace_log)
            history.append(undo)
            if (
                replan is not None
                and replans < self.max_replans
                and indexed
                and not track.clean_since(undo.mark)
            ):
                # re-plan from this step's stance, or further back (replan_start); when
                # there is no plan from there (a foot an earlier step put down is the
                # trouble), from the step before, and so on
                failures[k] = failures.get(k, 0) + 1
                first = replan_start(shift_clean, failures[k], len(history))
                replanned = False
                for back in range(first, min(first + MAX_BACKTRACK, len(history))):
                    if replans >= self.max_replans:
                        break
                    replans += 1
                    at = history[-1 - back]
                    stand, moved = plan.indices[at.k], int(plan.legs[at.k])
                    banned.add((*map(int, stand), moved, int(plan.indices[at.k + 1][moved - 1])))
                    new = replan(np.asarray(stand), moved, frozenset(banned))
                    if new is None:
                        continue
                    track.truncate(at.mark)
                    del (
                        flags[at.n_flags :],
                        cspace_log[at.n_log :],
                        history[len(history) - 1 - back :],
                    )
                    state.clear()
                    state.update(at.state)
                    quats = at.quats
                    flags.append(
                        f"step {k}: limb {leg}'s move was not clean; re-planned from step {at.k}"
                    )
                    new = self.rested(new, maps, float(spec.foot_radius))
                    plan = _splice(plan, at.k, new)
                    ahead = self.waypoints(new, maps, robot)[1:]  # [0]: where the torso is
                    points = points[: at.i] + [
                        dataclasses.replace(p, step=p.step + at.k) for p in ahead
                    ]
                    i, replanned = at.i, True
                    break
                if replanned:  # walk on from where the new plan starts
                    continue
                flags.append(f"step {k}: limb {leg}'s move was not clean; no re-plan found")
            quats = quats.copy()
            quats[leg - 1] = land
            i += 1
        if not track.torso:  # an empty plan without settle: one tick standing still
            hold = self._shift(torso, init.centre, init.rpy, feet, quats, 0, maps)
            self._execute(hold, robot, collision, spec, state, track, cspace_log)
        motion = self._motion(track, robot, flags, cspace_log)
        # the reach model's least limb slack at each waypoint (start, steps, settle): where
        # it is small, the IK had little room
        motion.extras["waypoint_reach_slack_m"] = np.array([p.slack for p in points])
        motion.extras["step_replans"] = replans
        if replans:
            motion.extras["plan"] = plan
        return motion

    def _clear_pose(self, point, before, after, quats, robot, collision, state) -> Waypoint:
        """``point``, or the nearest of a few nudged poses, whose stance before and after the
        step solve and are collision-free. The reach model knows no shins: beside a box or
        a block a stance shin can touch it at the chosen pose, and a few centimetres or
        degrees clear it. One IK and one check per waypoint when the pose is clear."""
        use_quats = quats if robot.spec.foot_orientation else None

        def clear(centre: np.ndarray, rpy: np.ndarray) -> bool:
            torso = np.concatenate([centre, Rotation.from_euler("xyz", rpy).as_quat()])
            for feet in (before, after):
                res = robot.ik(torso, feet, use_quats, seed=state["q"])
                if not (res.ok and self._free(collision, torso, res.q, np.ones(4, bool))):
                    return False
            return True

        if clear(point.centre, point.rpy):
            return point
        for dxyz, drpy in POSE_NUDGES:
            centre, rpy = point.centre + dxyz, point.rpy + drpy
            if clear(centre, rpy):
                return dataclasses.replace(point, centre=centre, rpy=rpy)
        return point

    # ---- segments -----------------------------------------------------------------------------
    def _shift(self, start, centre, rpy, feet, quats, step, maps) -> Segment:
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
        if self.torso_height == "reach":
            # both ends were chosen for these very feet: blend between them (the terrain
            # under the torso says nothing about what the limbs can reach)
            zs = start[2] + s * (centre[2] - start[2])
        else:
            # the report: the height follows the (smoothed) terrain under the torso; the
            # offsets at both ends are blended in so the path starts and ends where it must
            nominal_h = centre[2] - float(self._ground(maps, centre[:2], centre[2])[0])
            ends = self._ground(maps, np.vstack([start[:2], centre[:2]]), centre[2]) + nominal_h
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

    def _swing(self, torso, before, after, leg, quats, land, step, maps, apex, radius) -> Segment:
        n = max(2, int(math.ceil(self.swing_duration_s / self.dt)) + 1)
        tau = np.linspace(0.0, 1.0, n)[1:]
        p0, pf = before[leg - 1], after[leg - 1]
        lift = self._lift(maps, p0, pf, apex, radius)
        arc, phase = lifted_arc(p0, pf, lift, tau, self.swing_min_phase)
        m = len(tau)
        feet = np.broadcast_to(before, (m, 4, 3)).copy()
        feet[:, leg - 1] = arc
        # the foot turns from its lift-off to its landing orientation while it crosses
        across = (
            np.interp(tau, tau[phase == ACROSS][[0, -1]], [0.0, 1.0])
            if (phase == ACROSS).any()
            else tau
        )
        qs = np.broadcast_to(quats, (m, 4, 4)).copy()
        qs[:, leg - 1] = slerp(quats[leg - 1], land, across)
        stance = np.ones((m, 4), dtype=bool)
        stance[:, leg - 1] = self._contact(maps, arc, phase, radius)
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
            lift_off=p0.copy(),
        )

    def _contact(
        self, maps: TerrainMaps, arc: np.ndarray, phase: np.ndarray, radius: float
    ) -> np.ndarray:
        """Which ticks of a swing still (or already) touch the ground.

        A foot rising straight out of its foothold (or sinking straight onto it) touches only
        what it touched standing there; it is in contact while its sole is less than
        ``contact_height`` above the highest terrain within its radius (a sphere beside a
        block face slides along the face). Once it moves sideways it is in the air, so a
        foot scraping anything while it crosses is an environment collision.
        """
        ground = self._ground_max(maps, arc[:, :2], radius)
        near = (arc[:, 2] - ground) < self.contact_height
        contact = near & (phase != ACROSS)
        # only the runs that reach the swing's ends: a foot that left the ground is airborne
        lead = int(np.argmin(contact)) if not contact.all() else len(arc)
        trail = int(np.argmin(contact[::-1])) if not contact.all() else len(arc)
        out = np.zeros(len(arc), dtype=bool)
        out[:lead] = True
        out[len(arc) - trail :] = True
        out[-1] = True  # the last tick has landed
        return out

    # ---- solving and checking -----------------------------------------------------------------
    def _execute(
        self, seg: Segment, robot, collision, spec, state, track: Track, cspace_log: list
    ) -> None:
        """IK and collision for every tick of ``seg``; OMPL replaces a colliding transition.

        A tick whose IK fails takes the solver's best-effort configuration (the feet as near
        their targets as it got) and counts as an IK failure: keeping the previous joints
        while the torso moves on would drag the stance feet through the ground.
        """
        use_quats = bool(spec.foot_orientation)
        n = len(seg.torso)
        q_start = state["q"]
        # the whole segment's targets are known up front: one batched solve (ik_batch)
        joints, ok, residual = solve_segment(robot, seg, use_quats, q_start)
        self_col, env_col = self._check(collision, seg.torso, joints, seg.stance)
        feet = seg.feet
        if self.planner is not None and np.any(self_col | env_col):
            planned = self._replan(
                seg, robot, collision, state, joints, ok, self_col | env_col, cspace_log
            )
            # a planned transition is kept only when it is better than the straight one
            if planned is not None and not _not_better(planned[3:], (ok, self_col, env_col)):
                torso, joints, stance, ok, self_col, env_col = planned
                seg.torso, seg.stance = torso, stance
                feet = seg.feet.copy()
                moved = np.asarray(
                    [robot.foot_positions(t, q) for t, q in zip(torso, joints, strict=True)]
                )
                leg = seg.leg - 1 if seg.kind == "swing" else slice(None)
                feet[:, leg] = moved[:, leg]  # the planned limb goes where its joints put it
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
                "torso_height": self.torso_height,
            },
        )


def replan_start(shift_clean: bool, failures: int, walked: int) -> int:
    """How many steps back the closed loop's first re-plan starts, for a step that was not
    clean for the ``failures``-th time, ``walked`` steps into the walk: 0 (from its own
    stance) the first time its swing fails. A shift that failed (all four feet down, before
    the swing) is the stance's fault, not the landing's: one step back. And each time the
    same step fails again (the new plans kept the stance that fails it), one further back."""
    return max(0, min((0 if shift_clean else 1) + failures - 1, walked - 1))


def _torso_geometry(robot) -> tuple[np.ndarray, np.ndarray]:
    """The feet's upright rotations and the body's underside points: the robot's reach
    carries them (``TorsoReach``, sampled once per robot); a hand-made reach does not."""
    torso = getattr(robot.reach, "torso", None)
    if torso is not None:
        return torso.uprights, torso.body
    return upright_rotations(robot), body_points(robot)


@dataclass(frozen=True)
class _Undo:
    """What the closed loop needs to undo a step: where it was in the waypoints and the
    plan, how long the track, flags and C-space log were, the loop state and foot turns."""

    i: int
    k: int
    mark: int
    n_flags: int
    n_log: int
    state: dict
    quats: np.ndarray


def _splice(plan: FootstepPlan, k: int, new: FootstepPlan) -> FootstepPlan:
    """``plan``'s first ``k`` steps, then ``new`` (which starts from the stance before step k)."""
    return dataclasses.replace(
        plan,
        legs=np.concatenate([plan.legs[:k], new.legs]),
        stances=np.concatenate([plan.stances[:k], new.stances]),
        indices=np.concatenate([plan.indices[:k], new.indices]),
        cost=float("nan"),  # two searches' costs do not add up to one plan's
        expansions=plan.expansions + new.expansions,
        search_s=plan.search_s + new.search_s,
        min_stability_margin_m=min(plan.min_stability_margin_m, new.min_stability_margin_m),
    )
