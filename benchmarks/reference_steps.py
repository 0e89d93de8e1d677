"""The step search's objective written plainly: one candidate at a time, in Python floats.

``PlainStepModel`` scores a state's successors as ``quadnav.planning.steps.successors.
StepModel`` does (the same rules, costs and heuristic, so the same plan), but with a loop
over candidates and scalar arithmetic instead of array operations; ``PlainAStar`` is the
planner with it. ``bench_steps.py --reference`` runs both and prints the ratio per
expansion: what the vectorised scoring buys. The loop, the tables built per plan (the path
track, the cost-to-go rate, the limb clearance's maps) and the search order are shared,
so the plans must be equal; the benchmark checks they are.
"""

from __future__ import annotations

import bisect
import math

import numpy as np

from quadnav.planning.steps.astar import AStarStepPlanner
from quadnav.planning.steps.successors import StepModel, Successors, _height_at
from quadnav.robot.reach_model import VerticalReach

_STAY = ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))
_SIGN = (1.0, 1.0, -1.0, -1.0)
_GRID = [
    (1.0 - i / 12 - j / 12, i / 12, j / 12) for j in range(13) for i in range(13) if i + j <= 12
]


def _cross(o, a, b) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _segments_cross(p1, p2, q1, q2) -> bool:
    return (_cross(q1, q2, p1) * _cross(q1, q2, p2) <= 0) and (
        _cross(p1, p2, q1) * _cross(p1, p2, q2) <= 0
    )


def _valid(f, pair) -> bool:
    """State-Is-Kinematically-Valid of one stance (four (x, y) tuples)."""
    if _segments_cross(f[0], f[1], f[3], f[2]) or _segments_cross(f[0], f[3], f[1], f[2]):
        return False
    area2 = (f[0][0] - f[2][0]) * (f[1][1] - f[3][1]) - (f[0][1] - f[2][1]) * (f[1][0] - f[3][0])
    if area2 >= 0:  # mirrored
        return False
    for i in range(4):
        for j in range(i + 1, 4):
            d = math.hypot(f[i][0] - f[j][0], f[i][1] - f[j][1])
            if d < pair[i][j][0] or d > pair[i][j][1]:
                return False
    return True


def _plane_offsets(pts, max_tilt) -> tuple[list[float], tuple[float, float]]:
    """Heights of five (x, y, z) points above their least-squares plane, tilt clipped, and
    that plane's gradient."""
    n = len(pts)
    mx = sum(p[0] for p in pts) / n
    my = sum(p[1] for p in pts) / n
    mz = sum(p[2] for p in pts) / n
    d = [(p[0] - mx, p[1] - my, p[2] - mz) for p in pts]
    vxx = sum(a * a for a, _, _ in d)
    vyy = sum(b * b for _, b, _ in d)
    vxy = sum(a * b for a, b, _ in d)
    vxz = sum(a * c for a, _, c in d)
    vyz = sum(b * c for _, b, c in d)
    det = vxx * vyy - vxy * vxy
    gx = gy = 0.0
    if det > 1e-12:
        gx, gy = (vyy * vxz - vxy * vyz) / det, (vxx * vyz - vxy * vxz) / det
    g = math.hypot(gx, gy)
    if g > math.tan(max_tilt):
        k = math.tan(max_tilt) / g
        gx, gy = gx * k, gy * k
    return [c - gx * a - gy * b for a, b, c in d], (gx, gy)


def _triangle_margin(p, tri) -> float:
    a, b, c = tri
    area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    if abs(area2) <= 1e-12:
        return -math.inf
    sign = 1.0 if area2 > 0 else -1.0
    out = math.inf
    for u, v in ((a, b), (b, c), (c, a)):
        ex, ey = v[0] - u[0], v[1] - u[1]
        out = min(out, sign * (ex * (p[1] - u[1]) - ey * (p[0] - u[0])) / math.hypot(ex, ey))
    return out


class PlainStepModel(StepModel):
    """``StepModel.expand``, one state and one candidate at a time."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.lazy = False  # every successor judged as it is scored (lazy_checks=false)
        # plain lists: scalar reads of them are what a plain implementation pays
        self._xyz_l = self.xyz.tolist()
        v = self.vrange
        self._profile = (v.dz.tolist(), v.ratio.tolist()) if isinstance(v, VerticalReach) else None

    def _ratio(self, dz: float) -> float:
        v = self.vrange
        if isinstance(v, VerticalReach):
            zs, rs = self._profile
            if dz < zs[0] or dz > zs[-1]:
                return 0.0
            k = min(max(bisect.bisect_right(zs, dz) - 1, 0), len(zs) - 2)
            t = (dz - zs[k]) / (zs[k + 1] - zs[k])
            return rs[k] + t * (rs[k + 1] - rs[k])
        u = dz / v
        return math.sqrt(max(0.0, 1.0 - u * u))

    def expand(self, keys, torsos, rejected, judge=True, wide=False) -> Successors:
        # (not lazy: every rule judges every candidate here, whatever ``judge`` says)
        c, track = self.c, self.track
        scale = c.stall_radius_scale if wide else 1.0
        xyz = self._xyz_l
        cost, pair, base = self.cost, self.pair.tolist(), self.base_l
        base_c, radius_r = self.base_c_l, self.range_r.tolist()
        parents, landings, costs, hs, progress = [], [], [], [], []
        for b, (key, t) in enumerate(zip(keys, torsos, strict=True)):
            leg = key[4]
            li = leg - 1
            m = self.pos_of[leg]
            s = float(track.project((t.x, t.y)))
            progress.append(s)
            shift = self.dl * (1.0 - m / 4.0) if c.phase_correction else self.dl
            px, py, pyaw = track.pose_at(s + shift)
            turn = (pyaw - t.yaw + math.pi) % (2.0 * math.pi) - math.pi
            if c.turn_limit and abs(turn) > self.max_turn:
                pyaw = t.yaw + math.copysign(self.max_turn, turn)
            cs, sn = math.cos(pyaw), math.sin(pyaw)
            bx, by = base[li]
            dx, dy = px + cs * bx - sn * by, py + sn * bx + cs * by
            zd = _height_at(self.maps.height, dx, dy)
            if not math.isfinite(zd):
                zd = xyz[key[li]][2]
            feet = [xyz[k] for k in key[:4]]
            ux, uy = track.tangent_at(s)
            nxt = self.next_leg(key)
            for ci in self.tree.query_ball_point((dx, dy), float(self.radius[li]) * scale):
                cx, cy, cz = xyz[ci]
                if abs(cz - zd) > c.max_height_diff_m:
                    rejected["height"] += 1
                    continue
                moved = [(f[0], f[1]) for f in feet]
                moved[li] = (cx, cy)
                if not _valid(moved, pair):
                    rejected["kinematics"] += 1
                    continue
                fx, fy = feet[li][0], feet[li][1]
                sg = _SIGN[li]
                nyaw = math.atan2(t.vy + sg * (cy - fy), t.vx + sg * (cx - fx))
                offsets, gradient = _plane_offsets([*feet, (cx, cy, cz)], c.shift_max_tilt_rad)
                yaw = nyaw
                penalty = 0.0
                three = flat = None
                land = (cx, cy, cz)
                if c.w_shift > 0:
                    ax, ay = base_c[li]
                    ddx, ddy = cx - fx, cy - fy
                    yaw = math.atan2(t.k_sin + ax * ddy - ay * ddx, t.k_cos + ax * ddx + ay * ddy)
                if self.clearance is not None:
                    slope = gradient[0] * math.cos(yaw) + gradient[1] * math.sin(yaw)
                    ok = self.clearance.ok(
                        li,
                        np.array([[cx, cy, cz]]),
                        yaw,
                        offsets[4:5],
                        np.array([math.atan(slope)]),
                    )
                    if not ok[0]:
                        rejected["limb_clearance"] += 1
                        continue
                if c.w_shift > 0:
                    three_d = self.vrange is not None
                    three = self._can_shift(feet, li, land, yaw, offsets, radius_r, three_d)
                    if three is None and self.pose is not None:
                        flat = self._can_shift(feet, li, land, yaw, offsets, radius_r, False)
                    if three is None and flat is None:
                        if math.isinf(c.w_shift):
                            rejected["torso_shift"] += 1
                            continue
                        penalty = c.w_shift
                if self.pose is not None and (three is not None or flat is not None):
                    pose = (feet, li, land, yaw, gradient)
                    ok = three is not None and self._serves(*pose, three)
                    if not ok and three is not None:
                        flat = self._can_shift(feet, li, land, yaw, offsets, radius_r, False)
                    if not ok and not (flat is not None and self._serves(*pose, flat)):
                        rejected["torso_pose"] += 1
                        continue
                wx, wy = cx - dx, cy - dy
                ex, ey = cs * wx + sn * wy, cs * wy - sn * wx
                step = c.w_x * ex * ex + c.w_y * ey * ey + c.w_c * float(cost[ci]) + penalty
                if c.w_stability > 0:
                    a, bb = (moved[k] for k in range(4) if k not in (li, nxt - 1))
                    area2 = abs((bb[0] - a[0]) * (cy - a[1]) - (bb[1] - a[1]) * (cx - a[0]))
                    longest = max(
                        math.hypot(bb[0] - a[0], bb[1] - a[1]),
                        math.hypot(cx - a[0], cy - a[1]),
                        math.hypot(cx - bb[0], cy - bb[1]),
                    )
                    margin = area2 / (3.0 * max(longest, 1e-12))
                    step += c.w_stability * max(0.0, self.target_m - margin)
                ntx = 0.25 * (t.sx - fx + cx)
                nty = 0.25 * (t.sy - fy + cy)
                if self.bc[0] or self.bc[1]:
                    mx, my = (sum(p[0] for p in base) / 4, sum(p[1] for p in base) / 4)
                    co, si = math.cos(nyaw), math.sin(nyaw)
                    ntx, nty = ntx - (co * mx - si * my), nty - (si * mx + co * my)
                h = self.heuristic(
                    np.array([ntx]),
                    np.array([nty]),
                    np.array([nyaw]),
                    (np.array([s]), np.array([t.x]), np.array([t.y]), ux, uy),
                )[0]
                parents.append(b)
                landings.append(ci)
                costs.append(step)
                hs.append(float(h))
        return Successors(
            np.array(parents, dtype=np.int64),
            np.array(landings, dtype=np.int64),
            np.array(costs),
            np.array(hs),
            progress,
        )

    def _serves(self, feet, li, land, yaw, gradient, xy) -> bool:
        """``pose_check.PoseCheck`` of one move, the torso over ``xy``."""
        slack = self.pose.slack(
            np.array([feet]),
            np.array([li]),
            np.array([land]),
            np.array([xy]),
            np.array([yaw]),
            np.array([gradient]),
        )[0]
        return bool(slack >= self.pose_slack)

    def _can_shift(
        self, feet, li, land, yaw, offsets, radius_r, three_d
    ) -> tuple[float, float] | None:
        """``validity.torso_can_shift`` for one move: the mean of the grid points of the
        staying triangle, ``support_margin`` inside it, in all five (3-D shrunk) range
        circles (None when there is none)."""
        tri = [(feet[k][0], feet[k][1]) for k in _STAY[li]]
        co, si = math.cos(yaw), math.sin(yaw)
        circles = []
        for j, limb in enumerate((0, 1, 2, 3, li)):
            fx, fy = (land[0], land[1]) if j == 4 else (feet[limb][0], feet[limb][1])
            bx, by = self.base_l[limb]
            r = radius_r[limb]
            if three_d:
                r *= self._ratio(offsets[j])
            r = max(r - self.c.shift_reach_margin_m, 0.0)
            circles.append((fx - (co * bx - si * by), fy - (si * bx + co * by), r * r))
        n = sx = sy = 0.0
        for w0, w1, w2 in _GRID:
            px = w0 * tri[0][0] + w1 * tri[1][0] + w2 * tri[2][0]
            py = w0 * tri[0][1] + w1 * tri[1][1] + w2 * tri[2][1]
            if _triangle_margin((px, py), tri) < self.shift_margin:
                continue
            if all((px - x) ** 2 + (py - y) ** 2 <= r2 for x, y, r2 in circles):
                if self.pose is None:  # the centre is not needed: the first point will do
                    return (px, py)
                n, sx, sy = n + 1, sx + px, sy + py
        return (sx / n, sy / n) if n else None


class PlainAStar(AStarStepPlanner):
    """The step planner with the plain model (and one state per expansion)."""

    model = PlainStepModel

    def __init__(self, **params) -> None:
        super().__init__(**{**params, "expand_batch": 1})
