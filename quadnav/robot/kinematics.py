"""Forward and inverse kinematics of four identical-length limb chains, batched in numpy.

A limb is the chain of movable joints from the torso to its foot link; fixed joints are
folded into the constant transforms. Everything works on arrays shaped ``(..., 4, n)``
(any batch of whole robots), so FK of one posture, IK of one stance and the thousands of
solves the reach sampler needs are the same code.

IK is damped least squares (Levenberg-Marquardt style) on the analytic geometric Jacobian,
with joint limits enforced by clipping every step and, for redundant limbs, a null-space
pull toward the nominal posture (so the 7-DOF limbs keep their elbows where the nominal
posture has them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from quadnav.robot.urdf import MOVABLE, Urdf


@dataclass(frozen=True)
class IKSettings:
    tolerance: float = 1e-4  # metres: a foot closer than this to its target has converged
    angle_tolerance: float = 1e-3  # radians, for commanded foot orientations
    max_iterations: int = 60
    damping: float = 0.01  # DLS damping (metres): keeps steps bounded near singularities
    orientation_weight: float = (
        0.5  # metres per radian: rotation error weight against position error
    )
    null_gain: float = 0.2  # pull toward the nominal posture in the null space of redundant limbs
    max_step: float = 0.4  # radians: largest joint change per iteration


_VEE_ROW, _VEE_COL = np.array([2, 0, 1]), np.array([1, 2, 0])  # (x, y, z) of a skew matrix
_C1, _C2 = np.array([1, 2, 0]), np.array([2, 0, 1])  # cross product index shuffles


def _skew(a: np.ndarray) -> np.ndarray:
    k = np.zeros(a.shape[:-1] + (3, 3))
    k[..., 0, 1], k[..., 0, 2] = -a[..., 2], a[..., 1]
    k[..., 1, 0], k[..., 1, 2] = a[..., 2], -a[..., 0]
    k[..., 2, 0], k[..., 2, 1] = -a[..., 1], a[..., 0]
    return k


class LimbChains:
    """The four limbs of ``urdf`` as constant transforms and joint axes, limb order 1..4."""

    def __init__(
        self, urdf: Urdf, limb_joints: list[tuple[str, ...]], foot_links: list[str]
    ) -> None:
        self.n = len(limb_joints[0])
        n = self.n
        self.origins = np.zeros((4, n, 4, 4))  # frame after joint k-1 (or torso) -> joint k frame
        self.axes = np.zeros((4, n, 3))
        self.tails = np.zeros((4, 4, 4))  # frame after the last joint -> foot link
        for i, (_names, foot) in enumerate(zip(limb_joints, foot_links, strict=True)):
            k, acc = 0, np.eye(4)
            for joint in urdf.path_to(foot):
                acc = acc @ joint.origin
                if joint.type in MOVABLE:
                    self.origins[i, k] = acc
                    self.axes[i, k] = joint.axis
                    acc, k = np.eye(4), k + 1
            self.tails[i] = acc
        self._k = _skew(self.axes)  # (4, n, 3, 3)
        self._k2 = self._k @ self._k
        self._eye4 = np.eye(4)
        self._k4 = np.zeros((4, n, 4, 4))
        self._k4[..., :3, :3] = self._k
        self._k4sq = self._k4 @ self._k4
        # origin @ (I + s K + (1 - c) K^2) = (origin + origin K^2) + s (origin K) - c (origin K^2):
        # the constant products are taken once, so a frame costs elementwise work only
        self._o_k = self.origins @ self._k4
        self._o_k2 = self.origins @ self._k4sq
        self._o_base = self.origins + self._o_k2
        # Every link hangs off a prefix of one limb's chain (or off the torso): record which.
        self.link_limb: dict[str, tuple[int, int, np.ndarray]] = {}
        for link in urdf.links:
            path = urdf.path_to(link)
            movable = tuple(j.name for j in path if j.type in MOVABLE)
            limb = next(
                (i for i, names in enumerate(limb_joints) if names[: len(movable)] == movable), None
            )
            if limb is None:
                from quadnav.errors import InputError

                raise InputError(
                    f"urdf {urdf.path}: link {link} is moved by joints {movable}, "
                    "which are not one limb's"
                )
            tail = np.eye(4)
            for joint in reversed(path):
                if joint.type in MOVABLE:
                    break
                tail = joint.origin @ tail
            self.link_limb[link] = (limb if movable else -1, len(movable), tail)

    def frames(self, q: np.ndarray) -> np.ndarray:
        """Joint frames of ``q (..., 4, n)`` in the torso frame: ``(..., 4, n+1, 4, 4)``.

        Frame 0 is the torso, frame k the frame after joint k's rotation. Each joint's
        homogeneous rotation is I + sin(q) K + (1 - cos(q)) K^2 (Rodrigues), multiplied
        onto its constant origin for all joints at once; only the chain product loops.
        """
        q = np.asarray(q, dtype=np.float64)
        s, c = np.sin(q)[..., None, None], np.cos(q)[..., None, None]
        m = self._o_base + s * self._o_k - c * self._o_k2  # (..., 4, n, 4, 4)
        out = np.empty(m.shape[:-3] + (self.n + 1, 4, 4))
        out[..., 0, :, :] = self._eye4
        out[..., 1, :, :] = m[..., 0, :, :]
        for k in range(1, self.n):
            np.matmul(out[..., k, :, :], m[..., k, :, :], out=out[..., k + 1, :, :])
        return out

    def feet(self, frames: np.ndarray) -> np.ndarray:
        """``(..., 4, 4, 4)`` foot link frames in the torso frame, from ``frames``."""
        return frames[..., self.n, :, :] @ self.tails

    def jacobian(self, frames: np.ndarray, foot: np.ndarray, orientation: bool) -> np.ndarray:
        """``(..., 4, 3 or 6, n)`` geometric Jacobian of the foot origin (and rotation)."""
        z = (frames[..., 1:, :3, :3] @ self.axes[..., None])[..., 0]  # joint axes, (..., 4, n, 3)
        d = foot[..., None, :] - frames[..., 1:, :3, 3]
        # z x d with index shuffles (np.cross costs several times more on small arrays)
        jp = z[..., _C1] * d[..., _C2] - z[..., _C2] * d[..., _C1]
        j = np.concatenate([jp, z], axis=-1) if orientation else jp
        return np.swapaxes(j, -1, -2)

    def solve(
        self,
        targets: np.ndarray,
        rotations: np.ndarray | None,
        q0: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
        q_rest: np.ndarray,
        settings: IKSettings,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
        """Damped least squares for foot origins ``targets (..., 4, 3)`` in the torso frame.

        ``rotations (..., 4, 3, 3)`` constrain foot orientation too (None: position only).
        Returns ``q``, per-limb position error, per-limb angle error and iterations used.
        """
        shape = np.broadcast_shapes(np.shape(q0), np.shape(targets)[:-1] + (self.n,))
        batch = shape[:-2]
        q = np.clip(np.broadcast_to(np.asarray(q0, dtype=np.float64), shape), lower, upper).reshape(
            -1, 4, self.n
        )
        targets = np.broadcast_to(targets, batch + (4, 3)).reshape(-1, 4, 3)
        orient = rotations is not None
        if orient:
            rotations = np.broadcast_to(rotations, batch + (4, 3, 3)).reshape(-1, 4, 3, 3)
        q_rest = np.broadcast_to(q_rest, shape).reshape(-1, 4, self.n)
        perr = np.zeros(q.shape[:2])
        rerr = np.zeros(q.shape[:2])
        active = np.arange(len(q))  # robots still iterating; solved ones drop out of the batch
        it = 0
        while len(active):
            qa = q[active]
            qa, pa, ra, done, used = self._iterate(
                targets[active],
                None if rotations is None else rotations[active],
                qa,
                lower,
                upper,
                q_rest[active],
                settings,
                settings.max_iterations - it,
            )
            q[active], perr[active], rerr[active] = qa, pa, ra
            it += used
            active = active[~done]
            if it >= settings.max_iterations:
                break
        return (
            q.reshape(shape),
            np.sqrt(perr).reshape(batch + (4,)),
            np.sqrt(rerr).reshape(batch + (4,)),
            it,
        )

    def _iterate(self, targets, rotations, q, lower, upper, q_rest, settings, budget):
        """Up to ``budget`` DLS iterations, stopping early when a quarter of the batch (or
        all of it) has converged so the caller can shrink the batch. Returns squared errors."""
        orient = rotations is not None
        m = 6 if orient else 3
        w = np.ones(m)
        if orient:
            w[3:] = settings.orientation_weight
        redundant = self.n > m
        eye_m = np.eye(m)
        tol2, atol2 = settings.tolerance**2, settings.angle_tolerance**2
        it = 0
        n_batch = len(q)
        while True:
            fr = self.frames(q)
            foot = self.feet(fr)
            frot, fpos = foot[..., :3, :3], foot[..., :3, 3]
            ep = targets - fpos
            perr2 = np.sum(ep * ep, axis=-1)
            if orient:
                # sin(angle) * axis of the error (cheap); the trace rules out angles past 90 deg,
                # where a small sine would otherwise pass for convergence
                er_m = rotations @ np.swapaxes(frot, -1, -2)
                er = 0.5 * (er_m - np.swapaxes(er_m, -1, -2))[..., _VEE_ROW, _VEE_COL]
                rerr2 = np.sum(er * er, axis=-1)
                rerr2 = np.where(np.trace(er_m, axis1=-2, axis2=-1) > 1.0, rerr2, 4.0)
                done = (perr2 < tol2) & (rerr2 < atol2)
                e = np.concatenate([ep, er * settings.orientation_weight], axis=-1)
            else:
                rerr2 = np.zeros_like(perr2)
                done = perr2 < tol2
                e = ep
            robot_done = done.all(axis=-1)
            n_done = int(robot_done.sum())
            if (
                it >= budget
                or n_done == n_batch
                or (n_batch > 8 and n_done >= max(1, n_batch // 4))
            ):
                return q, perr2, rerr2, robot_done, it
            it += 1
            jac = self.jacobian(fr, fpos, orient) * w[:, None]
            jt = np.swapaxes(jac, -1, -2)
            # damping shrinks with the error: bounded steps far away and near singularities,
            # Gauss-Newton speed close to the answer, and a null-space pull that stops
            # leaking into the task as the error vanishes
            enorm = np.sqrt(perr2 + rerr2)[..., None, None]
            a = jac @ jt + settings.damping**2 * np.clip(enorm / 0.05, 1e-6, 1.0) * eye_m
            if redundant:
                sol = np.linalg.solve(a, np.concatenate([e[..., None], jac], axis=-1))
                dq = (jt @ sol[..., :1])[..., 0]
                pull = settings.null_gain * (q_rest - q)
                # (I - J+ J) pull: move along the self-motion manifold toward the rest posture
                dq += pull - (jt @ (sol[..., 1:] @ pull[..., None]))[..., 0]
            else:
                dq = (jt @ np.linalg.solve(a, e[..., None]))[..., 0]
            step = np.max(np.abs(dq), axis=-1, keepdims=True)
            dq *= np.minimum(1.0, settings.max_step / np.maximum(step, 1e-12))
            dq[done] = 0.0
            q = np.clip(q + dq, lower, upper)
