"""The swing foot's arc (report section 2.6), vectorised over time.

The report's arc: X, Y linear in t, and

    Z = Z0 + t (Zf - Z0) + h * dxy (dxy_total - dxy) / dxy_total

with dxy the horizontal distance covered at t. Because X, Y are linear in t,
dxy = t * dxy_total, so the lift term is h * dxy_total * t (1 - t): its peak at mid-step is
h * dxy_total / 4, i.e. the report's h is a height per metre of step. quadnav's
``step_height`` is the apex lift in metres (what a config reader expects), so the lift used
is ``4 * step_height * t (1 - t)`` = the report's term with h = 4 step_height / dxy_total.
Written in t it also stays defined for a step straight up (dxy_total = 0).

The crawl walks ``lifted_arc`` instead: straight up, across above the terrain within the
foot's radius, straight down (issue 15: the parabola's first and last moves are sideways,
so on blocks and terraces the foot sphere cut into the face next to its foothold).
"""

from __future__ import annotations

import numpy as np


def swing_arc(start: np.ndarray, end: np.ndarray, step_height: float, t: np.ndarray) -> np.ndarray:
    """Foot positions ``(len(t), 3)`` along the arc from ``start`` to ``end`` (each ``(3,)``).

    ``t`` in [0, 1]; the lift above the straight line is ``4 h t (1 - t)``, so the arc passes
    both end points and is ``step_height`` above the chord's midpoint at t = 0.5.
    """
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    t = np.asarray(t, dtype=np.float64)[:, None]
    points = start + t * (end - start)
    points[:, 2] += 4.0 * step_height * t[:, 0] * (1.0 - t[:, 0])
    return points


def smooth_profile(t: np.ndarray) -> np.ndarray:
    """Minimum-jerk time scaling s(t) in [0, 1]: zero velocity and acceleration at both ends."""
    t = np.clip(np.asarray(t, dtype=np.float64), 0.0, 1.0)
    return t**3 * (10.0 - 15.0 * t + 6.0 * t * t)


# phases of a lifted swing (``lifted_arc``): straight up, across, straight down
LIFT, ACROSS, LOWER = 0, 1, 2


def lift_clearance(
    start: np.ndarray,
    end: np.ndarray,
    step_height: float,
    ground_max: np.ndarray,
    clearance: float,
    max_height: float,
) -> float:
    """The lift of a ``lifted_arc`` above its higher foothold (m).

    The foot crosses at the report's apex, ``step_height`` above the chord's midpoint,
    raised to ``clearance`` above ``ground_max`` (the highest terrain within the foot's
    radius of each point of the horizontal path, both footholds included, ``(m,)``), and
    never more than ``max_height`` above the higher foothold. So a sphere that lifted
    straight out of a foothold beside a block face is above the block before it moves
    towards it, and a step down does not first climb a full step height.
    """
    top = max(float(start[2]), float(end[2]))
    apex = 0.5 * (float(start[2]) + float(end[2])) + step_height
    need = float(np.max(ground_max)) + clearance if len(ground_max) else -np.inf
    return float(np.clip(max(apex, need) - top, 0.0, max(max_height, 0.0)))


def lifted_arc(
    start: np.ndarray, end: np.ndarray, lift: float, tau: np.ndarray, min_fraction: float = 0.15
) -> tuple[np.ndarray, np.ndarray]:
    """Foot positions ``(n, 3)`` and phase ``(n,)`` (LIFT, ACROSS, LOWER) of a swing that goes
    straight up from ``start`` to ``max(start z, end z) + lift``, across at that height, and
    straight down onto ``end``; ``tau`` in [0, 1] is linear time.

    Each phase gets a share of the time proportional to its length (at least
    ``min_fraction``) and its own minimum-jerk profile, so the foot stops at both corners
    and never moves sideways near a foothold: the report's parabola, which starts sideways,
    drags the foot sphere across a block face it stands next to.
    """
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    tau = np.clip(np.asarray(tau, dtype=np.float64), 0.0, 1.0)
    top = max(start[2], end[2]) + lift
    lengths = np.array([top - start[2], np.hypot(*(end[:2] - start[:2])), top - end[2]])
    share = np.maximum(lengths / max(lengths.sum(), 1e-12), min_fraction)
    share /= share.sum()
    t1, t2 = share[0], share[0] + share[1]
    up = smooth_profile(tau / t1)
    across = smooth_profile((tau - t1) / max(t2 - t1, 1e-12))
    down = smooth_profile((tau - t2) / max(1.0 - t2, 1e-12))
    points = np.empty((len(tau), 3))
    points[:, :2] = start[:2] + across[:, None] * (end[:2] - start[:2])
    points[:, 2] = start[2] + up * (top - start[2]) - down * (top - end[2])
    phase = np.where(tau < t1, LIFT, np.where(tau < t2, ACROSS, LOWER)).astype(np.int8)
    return points, phase
