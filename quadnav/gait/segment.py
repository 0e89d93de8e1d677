"""A segment of the crawl (one torso shift or one swing) and its full-body IK."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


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
    lift_off: np.ndarray | None = None  # (3,) a swing's foothold before it (the arc's start)


def solve_segment(robot, seg: Segment, use_quats: bool, seed: np.ndarray):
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
