"""The swing foot's arc (report section 2.6), vectorised over time.

The report's arc: X, Y linear in t, and

    Z = Z0 + t (Zf - Z0) + h * dxy (dxy_total - dxy) / dxy_total

with dxy the horizontal distance covered at t. Because X, Y are linear in t,
dxy = t * dxy_total, so the lift term is h * dxy_total * t (1 - t): its peak at mid-step is
h * dxy_total / 4, i.e. the report's h is a height per metre of step. quadnav's
``step_height`` is the apex lift in metres (what a config reader expects), so the lift used
is ``4 * step_height * t (1 - t)`` = the report's term with h = 4 step_height / dxy_total.
Written in t it also stays defined for a step straight up (dxy_total = 0).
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


def clearance_height(
    start: np.ndarray,
    end: np.ndarray,
    step_height: float,
    ground: np.ndarray,
    t: np.ndarray,
    clearance: float,
    max_height: float,
) -> float:
    """The smallest apex lift >= ``step_height`` keeping the arc ``clearance`` above ``ground``.

    ``ground`` is the terrain height under the arc at ``t`` (``(len(t),)``). The report's arc
    only lifts relative to the chord, so a bump between the footholds would be kicked; this
    raises the apex just enough (never above ``max_height``). End points (t near 0 or 1) are
    left out: there the foot is meant to touch the ground.
    """
    t = np.asarray(t, dtype=np.float64)
    inner = (t > 0.15) & (t < 0.85)
    if not np.any(inner):
        return float(step_height)
    chord = start[2] + t[inner] * (end[2] - start[2])
    need = (np.asarray(ground)[inner] + clearance - chord) / (4.0 * t[inner] * (1.0 - t[inner]))
    return float(
        np.clip(max(step_height, float(np.max(need))), step_height, max(max_height, step_height))
    )


def smooth_profile(t: np.ndarray) -> np.ndarray:
    """Minimum-jerk time scaling s(t) in [0, 1]: zero velocity and acceleration at both ends."""
    t = np.clip(np.asarray(t, dtype=np.float64), 0.0, 1.0)
    return t**3 * (10.0 - 15.0 * t + 6.0 * t * t)
