"""Configuration-space transitions: OMPL paths around the bad ticks of a crawl segment.

When a segment's straight transition collides (or its IK fails), ``cspace_planner=ompl``
replaces its bad stretch with an OMPL path from the last clear configuration before it to
the first clear one after it: in the moving limb's joint space for a swing, in the torso's
pose (x, y, z, roll, pitch, yaw) for a shift. A planned transition is kept only when it has
fewer bad ticks than the straight one.

``CSpaceTransitions`` is a mixin of ``CrawlGait``: it uses the gait's ``planner`` (a
``cspace.JointSpacePlanner``), ``contact_height``, ``_ground_max``, ``_check`` and ``_free``.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from quadnav.gait.segment import Segment, solve_segment

PLANT_RADIUS = 0.01  # metres: a swing foot this close (horizontally) to a foothold is over it


class CSpaceTransitions:
    def _replan(self, seg: Segment, robot, collision, state, joints, ok, bad, cspace_log):
        """An OMPL transition around the bad (colliding or IK-failing) ticks of ``seg``.

        It is planned from the last clear configuration before the first bad tick (the
        previous segment's last one when the first tick is bad) to the first clear one after
        the last: those are collision-free and solved by construction, where the first and
        last airborne ticks need not be. Returns ``(torso, joints, stance, ok, self_col,
        env_col)`` for the whole segment, or None.
        """
        bad = bad | ~ok
        idx = np.flatnonzero(bad)
        n = len(seg.torso)
        if idx[-1] == n - 1:
            cspace_log.append(f"step {seg.step} {seg.kind}: its last tick is not clear")
            return None
        i0, i1 = int(idx[0]) - 1, int(idx[-1]) + 1  # i0 = -1: the previous segment's end
        q_a = state["q"] if i0 < 0 else joints[i0]
        torso_a = state["torso"] if i0 < 0 else seg.torso[i0]
        if seg.kind == "swing":
            return self._replan_swing(seg, robot, collision, state, joints, ok, i0, i1, q_a)
        return self._replan_shift(
            seg, robot, collision, joints, ok, i0, i1, q_a, torso_a, cspace_log
        )

    def _planted(self, maps, foot: np.ndarray, ends: np.ndarray, radius: float) -> bool:
        """The swing foot is still (or already) on its foothold: straight above one of the
        two ``ends`` and touching the terrain within its radius (``_contact``'s rule)."""
        if np.min(np.hypot(*(ends[:, :2] - foot[:2]).T)) > PLANT_RADIUS:
            return False
        return bool(
            foot[2] - self._ground_max(maps, foot[None, :2], radius)[0] < self.contact_height
        )

    def _replan_swing(self, seg, robot, collision, state, joints, ok, i0, i1, q_a):
        cspace_log = state["cspace_log"]
        leg, maps, radius = seg.leg, state["maps"], float(robot.spec.foot_radius)
        torso = seg.torso[0]
        ends = np.array([seg.lift_off, seg.feet[-1, leg - 1]])
        idx = np.asarray(robot.limb_joints(leg))
        q_b = joints[i1]
        base_q = q_b.copy()
        stance0 = seg.stance[0].copy()

        def stance_of(q: np.ndarray) -> np.ndarray:
            st = stance0.copy()
            st[leg - 1] = self._planted(maps, robot.foot_positions(torso, q)[leg - 1], ends, radius)
            return st

        def valid(x: np.ndarray) -> bool:
            q = base_q.copy()
            q[idx] = x
            return self._free(collision, torso, q, stance_of(q))

        if not (valid(q_a[idx]) and valid(q_b[idx])):
            cspace_log.append(f"step {seg.step} swing: an end of the transition is in collision")
            return None
        m = i1 - i0 + 1
        path = self.planner.plan(q_a[idx], q_b[idx], robot.lower[idx], robot.upper[idx], valid, m)
        if path is None:
            cspace_log.append(f"step {seg.step} swing: no joint-space path found")
            return None
        out, new_ok, stance = joints.copy(), ok.copy(), seg.stance.copy()
        lo = max(i0, 0)
        rows = path[1:] if i0 < 0 else path  # i0 = -1 is the previous segment's tick
        out[lo : i1 + 1] = base_q
        out[lo : i1 + 1, idx] = rows
        new_ok[lo : i1 + 1] = True  # the moving limb has no target now; the others hold q_b's
        for i in range(lo, i1 + 1):
            stance[i] = stance_of(out[i])
        self_col, env_col = self._check(collision, seg.torso, out, stance)
        cspace_log.append(f"step {seg.step} swing: planned in limb {leg}'s joint space")
        return seg.torso, out, stance, new_ok, self_col, env_col

    def _replan_shift(self, seg, robot, collision, joints, ok, i0, i1, q_a, torso_a, cspace_log):
        """A torso path (x, y, z, roll, pitch, yaw) whose IK configurations are collision-free."""
        use_quats = bool(robot.spec.foot_orientation)
        feet, quats = seg.feet[0], seg.quats[0]
        stance = seg.stance[0]
        start = np.concatenate([torso_a[:3], _rpy(torso_a)])
        goal = np.concatenate([seg.torso[i1, :3], _rpy(seg.torso[i1])])
        goal[3:] = start[3:] + np.angle(np.exp(1j * (goal[3:] - start[3:])))
        pad = np.array([0.15, 0.15, 0.1, 0.3, 0.3, 0.3])
        lower = np.minimum(start, goal) - pad
        upper = np.maximum(start, goal) + pad

        def pose(x: np.ndarray) -> np.ndarray:
            return np.concatenate([x[:3], Rotation.from_euler("xyz", x[3:]).as_quat()])

        def valid(x: np.ndarray) -> bool:
            res = robot.ik(pose(x), feet, quats if use_quats else None, seed=q_a)
            return bool(res.ok) and self._free(collision, pose(x), res.q, stance)

        m = i1 - i0 + 1
        path = self.planner.plan(start, goal, lower, upper, valid, m)
        if path is None:
            cspace_log.append(f"step {seg.step} shift: no torso path found")
            return None
        lo = max(i0, 0)
        rows = path[1:] if i0 < 0 else path
        torso = seg.torso.copy()
        torso[lo : i1 + 1] = np.array([pose(x) for x in rows])
        k = len(rows)
        part = Segment(
            torso=torso[lo : i1 + 1],
            feet=np.broadcast_to(feet, (k, 4, 3)),
            quats=np.broadcast_to(quats, (k, 4, 4)),
            stance=seg.stance[lo : i1 + 1],
            support=seg.support,
            step=seg.step,
            kind=seg.kind,
        )
        qs, part_ok, _ = solve_segment(robot, part, use_quats, q_a)
        out, new_ok = joints.copy(), ok.copy()
        out[lo : i1 + 1], new_ok[lo : i1 + 1] = qs, part_ok
        self_col, env_col = self._check(collision, torso, out, seg.stance)
        cspace_log.append(f"step {seg.step} shift: planned in torso pose space")
        return torso, out, seg.stance.copy(), new_ok, self_col, env_col


def _not_better(new: tuple, old: tuple) -> bool:
    """True when (ok, self_col, env_col) ``new`` has at least as many bad ticks as ``old``."""
    bad_new = np.count_nonzero(~new[0]) + np.count_nonzero(new[1] | new[2])
    bad_old = np.count_nonzero(~old[0]) + np.count_nonzero(old[1] | old[2])
    return bool(bad_new >= bad_old)


def _rpy(torso: np.ndarray) -> np.ndarray:
    return Rotation.from_quat(torso[3:]).as_euler("xyz")
