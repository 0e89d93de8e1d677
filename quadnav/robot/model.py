"""RobotModel: a robot spec plus its URDF, posed, solved and sampled (``robot`` group).

Conventions (shared by every stage):

- torso poses are ``(7,)`` x, y, z, qx, qy, qz, qw in the world (z up, metres);
- ``q`` is the actuated joint vector, limb 1's joints first, then 2, 3, 4;
- a *foot position* is the foot's sole point, the point that touches flat ground: the
  foot link's origin (its sphere's centre) minus ``sole_offset`` along world z. So the
  footholds of the scatter list are IK targets as they are, and FK of the nominal
  posture puts the feet on the ground at the base state.
- for robots whose feet can be oriented (``spec.foot_orientation``), IK without
  ``foot_quats`` keeps each foot level: its nominal orientation turned by the torso's yaw.
"""

from __future__ import annotations

import dataclasses
from functools import cached_property
from pathlib import Path

import numpy as np

from quadnav.errors import ConfigError, InputError
from quadnav.robot.ik import IKResult
from quadnav.robot.kinematics import IKSettings, LimbChains
from quadnav.robot.spec import Reach, RobotSpec
from quadnav.robot.spec_file import load_robot_file
from quadnav.robot.transforms import (
    matrix_to_pose,
    matrix_to_quat,
    pose_to_matrix,
    quat_to_matrix,
    rot_z,
    yaw_of,
)
from quadnav.robot.urdf import MOVABLE, Shape
from quadnav.validate import number

EZ = np.array([0.0, 0.0, 1.0])
# ik_batch's coarse pass solves every this many ticks from the seed; the fine pass starts
# each tick from the coarse answer at or before it (at most this many ticks away)
_COARSE_STRIDE = 8


class RobotModel:
    """Kinematic model of a quadruped read from ``robots/<spec>/robot.yaml``.

    ``spec`` is a robot name under ``quadnav.paths.ROBOTS_DIR``, a folder or a YAML path.
    Raises ``InputError`` for a bad spec or URDF and ``ConfigError`` for bad parameters.
    """

    def __init__(
        self,
        spec: str | Path = "robosimian",
        name: str | None = None,
        ik_tolerance: float = 1e-4,
        ik_angle_tolerance: float = 1e-3,
        ik_max_iterations: int = 60,
        ik_damping: float = 0.01,
        reach_cache_dir: str | None = "~/.cache/quadnav/reach",
        support_margin: float | None = None,
    ) -> None:
        for key, value in (
            ("ik_tolerance", ik_tolerance),
            ("ik_angle_tolerance", ik_angle_tolerance),
            ("ik_damping", ik_damping),
        ):
            if not value > 0:
                raise ConfigError(f"robot.{key}={value}: must be > 0")
        if int(ik_max_iterations) < 1:
            raise ConfigError(f"robot.ik_max_iterations={ik_max_iterations}: must be >= 1")
        self.file = load_robot_file(spec)
        self.spec: RobotSpec = self.file.spec
        if support_margin is not None:
            # resolved once, here: the step planner's torso-shift check and the crawl both
            # read spec.support_margin, so the two stages can never disagree on it
            margin = number(support_margin, "robot.support_margin", ge=0.0, unit="metres")
            self.spec = dataclasses.replace(self.spec, support_margin=margin)
        self.name = name or self.spec.name
        self.urdf = self.file.urdf
        self.reach_cache_dir = reach_cache_dir
        self.settings = IKSettings(
            ik_tolerance, ik_angle_tolerance, int(ik_max_iterations), ik_damping
        )
        limbs = self.spec.limbs
        self.n_limb_joints = len(limbs[0].joints)
        self.joint_names: tuple[str, ...] = tuple(j for limb in limbs for j in limb.joints)
        lower, upper = [], []
        for jname in self.joint_names:
            joint = self.urdf.joints[jname]
            lo, hi = self.file.joint_limits.get(jname, (joint.lower, joint.upper))
            if not (np.isfinite(lo) and np.isfinite(hi)):
                raise InputError(
                    f"robot spec {self.spec.source}: key joint_limits.{jname}: the URDF joint "
                    "has no limits; give [lower, upper]"
                )
            lower.append(lo)
            upper.append(hi)
        self.lower, self.upper = np.array(lower), np.array(upper)
        torso = self.spec.torso_link
        self.link_names: tuple[str, ...] = (torso, *[n for n in self.urdf.links if n != torso])
        self.chains = LimbChains(
            self.urdf, [limb.joints for limb in limbs], list(self.spec.foot_links)
        )
        info = [self.chains.link_limb[n] for n in self.link_names]
        self._link_limb = np.array([max(limb, 0) for limb, _, _ in info])
        self._link_k = np.array([k for _, k, _ in info])
        self._link_tail = np.array([tail for _, _, tail in info])
        self.foot_index = np.array([self.link_names.index(f) for f in self.spec.foot_links])
        self.sole_offset = (
            self.file.sole_offset
            if self.file.sole_offset is not None
            else self._foot_sphere_radius()
        )
        self._lower4 = self.lower.reshape(4, -1)
        self._upper4 = self.upper.reshape(4, -1)
        self._nominal_q = self._solve_nominal()

    # ----- posture -------------------------------------------------------------------------

    def limb_joints(self, limb: int) -> np.ndarray:
        """Indices into ``q`` of limb ``limb``'s joints (limb 1..4), shoulder to foot."""
        if limb not in (1, 2, 3, 4):
            raise ValueError(f"limb={limb}: must be 1, 2, 3 or 4")
        n = self.n_limb_joints
        return np.arange((limb - 1) * n, limb * n)

    def nominal_q(self) -> np.ndarray:
        """The base-state posture: feet on flat ground at the base state, torso at nominal
        height."""
        return self._nominal_q.copy()

    def nominal_torso(self, x: float, y: float, yaw: float, ground_z: float = 0.0) -> np.ndarray:
        return np.array(
            [x, y, ground_z + self.spec.nominal_height, 0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)]
        )

    # ----- forward kinematics -------------------------------------------------------------

    def link_matrices(self, torso: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``(n_links, 4, 4)`` world transforms, ``link_names`` order."""
        frames = self.chains.frames(np.asarray(q, dtype=np.float64).reshape(4, -1))
        local = frames[self._link_limb, self._link_k] @ self._link_tail
        return pose_to_matrix(torso) @ local

    def link_matrices_batch(self, torsos: np.ndarray, qs: np.ndarray) -> np.ndarray:
        """``(n, n_links, 4, 4)`` world transforms of ``n`` configurations ``torsos (n, 7)``,
        ``qs (n, n_joints)`` in one vectorised FK (the collision backends' batched check)."""
        torsos = np.asarray(torsos, dtype=np.float64).reshape(-1, 7)
        qs = np.asarray(qs, dtype=np.float64).reshape(len(torsos), 4, -1)
        frames = self.chains.frames(qs)  # (n, 4, k+1, 4, 4)
        local = frames[:, self._link_limb, self._link_k] @ self._link_tail
        return pose_to_matrix(torsos)[:, None] @ local

    def link_poses(self, torso: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``(n_links, 7)`` world poses x, y, z, qx, qy, qz, qw, ``link_names`` order."""
        return matrix_to_pose(self.link_matrices(torso, q))

    def _foot_matrices(self, torso: np.ndarray, q: np.ndarray) -> np.ndarray:
        frames = self.chains.frames(np.asarray(q, dtype=np.float64).reshape(4, -1))
        return pose_to_matrix(torso) @ self.chains.feet(frames)

    def foot_positions(self, torso: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``(4, 3)`` sole points in the world, limb order 1..4."""
        return self._foot_matrices(torso, q)[:, :3, 3] - self.sole_offset * EZ

    def foot_orientations(self, torso: np.ndarray, q: np.ndarray) -> np.ndarray:
        """``(4, 4)`` foot link orientations (quaternions xyzw) in the world."""
        return matrix_to_quat(self._foot_matrices(torso, q)[:, :3, :3])

    # ----- inverse kinematics -------------------------------------------------------------

    def level_foot_rotations(self, torso: np.ndarray) -> np.ndarray:
        """``(4, 3, 3)`` world foot orientations keeping each foot level, turned with the torso's
        yaw."""
        return rot_z(yaw_of(np.asarray(torso)[3:7])) @ self._nominal_foot_rot

    def ik(self, torso, feet, foot_quats=None, seed=None) -> IKResult:
        """Joint vector putting the soles at ``feet (4, 3)`` (world) with the torso at ``torso``.

        ``foot_quats (4, 4)`` (xyzw, world) are honoured where the limbs can orient the foot.
        Seeded from ``seed`` (default the nominal posture), retried from the nominal
        posture if that fails. Never raises for unreachable or non-finite targets: the
        result has ``ok=False`` and the best posture found.
        """
        torso = np.asarray(torso, dtype=np.float64)
        feet = np.asarray(feet, dtype=np.float64).reshape(4, 3)
        q0 = self._nominal_q if seed is None else np.asarray(seed, dtype=np.float64)
        if not (
            np.all(np.isfinite(torso)) and np.all(np.isfinite(feet)) and np.all(np.isfinite(q0))
        ):
            return IKResult(self._nominal_q.copy(), False, float("inf"), 0)
        t = pose_to_matrix(torso)
        targets = (feet + self.sole_offset * EZ - t[:3, 3]) @ t[:3, :3]
        rotations = None
        if self.spec.foot_orientation:
            world = (
                self.level_foot_rotations(torso)
                if foot_quats is None
                else quat_to_matrix(np.asarray(foot_quats).reshape(4, 4))
            )
            rotations = t[:3, :3].T @ world
        result = self._solve(targets, rotations, q0)
        if not result.ok and seed is not None:
            retry = self._solve(targets, rotations, self._nominal_q)
            if retry.ok or retry.residual < result.residual:
                result = IKResult(
                    retry.q, retry.ok, retry.residual, result.iterations + retry.iterations
                )
        return result

    def ik_batch(
        self, torsos, feet, foot_quats=None, seed=None, refine: bool = True
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """IK of ``n`` ticks at once: ``torsos (n, 7)``, ``feet (n, 4, 3)`` (world soles),
        ``foot_quats (n, 4, 4)`` or None (as in ``ik``), ``seed (n_joints,)``.

        Returns ``q (n, n_joints)``, ``ok (n,)`` and ``residual (n,)`` (metres), each tick
        as good as a sequential ``ik`` would make it. Batched DLS solves cost a fraction
        of ``n`` separate calls (the solver's cost is numpy overhead, not arithmetic), and
        the warm start keeps consecutive postures as close together on the redundant limbs'
        self-motion manifold as a tick-by-tick solve leaves them: with ``refine`` (default)
        a coarse pass solves every 8th tick from ``seed`` (default the nominal posture),
        then a fine pass solves every tick from the coarse answer at or before it, a few
        ticks (millimetres) away. Without ``refine`` (or for short batches) every tick
        starts from ``seed`` (short batches then get a second pass seeded from the previous
        tick's answer). Ticks still failing are re-solved one by one with ``ik`` from the
        last good answer before them (which retries from the nominal posture). Never raises
        for unreachable or non-finite targets: such ticks come back with ``ok`` False.
        """
        torsos = np.asarray(torsos, dtype=np.float64).reshape(-1, 7)
        n = len(torsos)
        feet = np.asarray(feet, dtype=np.float64).reshape(n, 4, 3)
        q0 = self._nominal_q if seed is None else np.asarray(seed, dtype=np.float64).reshape(-1)
        quats = None if foot_quats is None else np.asarray(foot_quats).reshape(n, 4, 4)
        nj = len(self.joint_names)
        q = np.tile(self._nominal_q, (n, 1))
        ok = np.zeros(n, dtype=bool)
        residual = np.full(n, np.inf)
        if n == 0:
            return q, ok, residual
        finite = np.all(np.isfinite(torsos), axis=1) & np.all(np.isfinite(feet), axis=(1, 2))
        if quats is not None:
            finite &= np.all(np.isfinite(quats), axis=(1, 2))
        if not np.all(np.isfinite(q0)):
            return q, ok, residual
        rows = np.flatnonzero(finite)
        if len(rows):
            t = pose_to_matrix(torsos[rows])  # (m, 4, 4)
            rot_t = np.swapaxes(t[:, :3, :3], -1, -2)
            # (foot - torso origin) in the torso frame, per foot: v @ R == R^T v
            targets = (feet[rows] + self.sole_offset * EZ - t[:, None, :3, 3]) @ t[:, :3, :3]
            rotations = None
            if self.spec.foot_orientation:
                if quats is None:
                    # level feet turned by each torso's yaw (``level_foot_rotations``, batched)
                    r = t[:, :3, :3]
                    yaws = np.arctan2(r[:, 1, 0], r[:, 0, 0])
                    c, sn = np.cos(yaws), np.sin(yaws)
                    rz = np.zeros((len(rows), 3, 3))
                    rz[:, 0, 0], rz[:, 0, 1], rz[:, 1, 0], rz[:, 1, 1] = c, -sn, sn, c
                    rz[:, 2, 2] = 1.0
                    world = rz[:, None] @ self._nominal_foot_rot
                else:
                    world = quat_to_matrix(quats[rows])
                rotations = rot_t[:, None] @ world
            m = len(rows)
            start = np.broadcast_to(q0, (m, nj))
            if refine and m > 2 * _COARSE_STRIDE:
                sub = np.arange(0, m, _COARSE_STRIDE)
                q_sub, _, _ = self._solve_batch(
                    targets[sub], None if rotations is None else rotations[sub], start[sub]
                )
                seeds = q_sub[np.arange(m) // _COARSE_STRIDE]
                qb, okb, resb = self._solve_batch(targets, rotations, seeds)
            else:
                qb, okb, resb = self._solve_batch(targets, rotations, start)
                if refine and m > 1:
                    # seed each tick from the previous tick's answer (the first from ``seed``)
                    seeds = np.vstack([q0[None], qb[:-1]])
                    qr, okr, resr = self._solve_batch(targets, rotations, seeds)
                    take = okr | ~okb
                    qb[take], okb[take], resb[take] = qr[take], okr[take], resr[take]
            q[rows], ok[rows], residual[rows] = qb, okb, resb
        # what is still failing: one by one from the last good answer, as ``ik`` would
        q_prev = q0
        for i in range(n):
            if ok[i] or not finite[i]:
                if ok[i]:
                    q_prev = q[i]
                continue
            res = self.ik(torsos[i], feet[i], None if quats is None else quats[i], seed=q_prev)
            if res.ok or res.residual < residual[i]:
                q[i], ok[i], residual[i] = res.q, res.ok, res.residual
            if res.ok:
                q_prev = q[i]
        return q, ok, residual

    def _solve_batch(
        self, targets: np.ndarray, rotations: np.ndarray | None, q0: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = self.settings
        m = len(targets)
        q, perr, rerr, _ = self.chains.solve(
            targets,
            rotations,
            np.asarray(q0).reshape(m, 4, -1),
            self._lower4,
            self._upper4,
            self._nominal_q.reshape(4, -1),
            s,
        )
        ok = np.all(perr < s.tolerance, axis=-1) & np.all(rerr < s.angle_tolerance, axis=-1)
        return q.reshape(m, -1), ok, np.max(perr, axis=-1)

    def _solve(self, targets: np.ndarray, rotations: np.ndarray | None, q0: np.ndarray) -> IKResult:
        s = self.settings
        q, perr, rerr, it = self.chains.solve(
            targets,
            rotations,
            q0.reshape(4, -1),
            self._lower4,
            self._upper4,
            self._nominal_q.reshape(4, -1),
            s,
        )
        ok = bool(np.all(perr < s.tolerance) and np.all(rerr < s.angle_tolerance))
        return IKResult(q.reshape(-1), ok, float(np.max(perr)), it)

    def _solve_nominal(self) -> np.ndarray:
        seed = np.clip(self.file.seeds.reshape(-1), self.lower, self.upper)
        self._nominal_q = seed
        frames = self.chains.frames(seed.reshape(4, -1))
        self._nominal_foot_rot = self.chains.feet(frames)[:, :3, :3]
        torso = self.nominal_torso(0.0, 0.0, 0.0)
        feet = np.column_stack([self.spec.base_state, np.zeros(4)])
        settings, self.settings = self.settings, IKSettings(1e-8, 1e-7, 200, self.settings.damping)
        try:  # solved tightly: every stage starts from this posture
            result = self.ik(torso, feet, seed=None)
        finally:
            self.settings = settings
        if not result.ok:
            raise InputError(
                f"robot spec {self.spec.source}: key limbs[].base_state: the base state is not "
                "reachable at "
                f"nominal_height={self.spec.nominal_height} (IK residual {result.residual:.4f} m); "
                "check base_state, nominal_height and the limbs' seed"
            )
        return result.q

    # ----- geometry for the collision backends ---------------------------------------------

    def _foot_sphere_radius(self) -> float:
        shapes = self.urdf.shapes[self.spec.foot_links[0]]
        spheres = [
            s.size[0] for s in shapes if s.kind == "sphere" and np.allclose(s.origin[:3, 3], 0)
        ]
        return float(max(spheres)) if spheres else 0.0

    def link_masses(self) -> np.ndarray:
        """``(n_links,)`` URDF masses (kg), ``link_names`` order (for centre-of-mass estimates)."""
        return np.array([self.urdf.masses.get(name, 0.0) for name in self.link_names])

    def link_shapes(self) -> list[list[Shape]]:
        """Collision primitives per link, ``link_names`` order (empty: a link without geometry)."""
        return [self.urdf.shapes[name] for name in self.link_names]

    @cached_property
    def self_collision_pairs(self) -> tuple[tuple[int, int], ...]:
        """Index pairs of links with geometry that may collide: not adjacent, not allowed."""
        group = {}
        for name in self.link_names:  # a link and the links fixed to it move as one body
            link = name
            while (
                link in self.urdf.parent_joint and self.urdf.parent_joint[link].type not in MOVABLE
            ):
                link = self.urdf.parent_joint[link].parent
            group[name] = link
        has_geom = {group[n] for n in self.link_names if self.urdf.shapes[n]}

        def geometric_parent(g: str) -> str | None:
            link = g
            while link in self.urdf.parent_joint:
                link = group[self.urdf.parent_joint[link].parent]
                if link in has_geom:
                    return link
            return None

        allowed = {frozenset(p) for p in self.spec.allowed_collisions}
        names = [n for n in self.link_names if self.urdf.shapes[n]]
        pairs = []
        for a_i, a in enumerate(names):
            for b in names[a_i + 1 :]:
                ga, gb = group[a], group[b]
                if ga == gb or geometric_parent(ga) == gb or geometric_parent(gb) == ga:
                    continue
                if frozenset((a, b)) in allowed:
                    continue
                pairs.append((self.link_names.index(a), self.link_names.index(b)))
        return tuple(pairs)

    # ----- reach ----------------------------------------------------------------------------

    @cached_property
    def reach(self) -> Reach:
        from quadnav.robot.reach import compute_reach

        return compute_reach(self)

    def close(self) -> None:
        """Nothing to release: the model is pure numpy (kept for the contract)."""
