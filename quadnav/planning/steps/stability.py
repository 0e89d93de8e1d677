"""Support-triangle margin: how far a point lies inside the triangle of three stance feet.

The step planner's stability term (an addition to the report, which says its desired
footholds "can lead to over stretched and comparatively unstable robot poses"): while a
leg swings, the other three feet hold the robot, and the torso's planned position should
sit well inside their triangle.
"""

from __future__ import annotations

import numpy as np


def triangle_margin(point: np.ndarray, tri: np.ndarray) -> np.ndarray:
    """Signed distance from ``point`` ``(..., 2)`` to the edges of ``tri`` ``(..., 3, 2)``.

    Positive inside (the distance to the nearest edge line), negative outside; a
    degenerate triangle gives ``-inf``.
    """
    p = np.asarray(point, dtype=np.float64)[..., None, :2]
    a = np.asarray(tri, dtype=np.float64)[..., :2]
    b = np.roll(a, -1, axis=-2)
    e = b - a
    length = np.linalg.norm(e, axis=-1)
    cross = e[..., 0] * (p[..., 1] - a[..., 1]) - e[..., 1] * (p[..., 0] - a[..., 0])
    # orientation of the triangle, so inside is positive either way round
    area2 = e[..., 0, 0] * (a[..., 2, 1] - a[..., 0, 1]) - e[..., 0, 1] * (
        a[..., 2, 0] - a[..., 0, 0]
    )
    sign = np.sign(area2)[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        d = sign * cross / length
    margin = np.min(d, axis=-1)
    return np.where(np.abs(area2) > 1e-12, margin, -np.inf)


def support_margin(
    feet_xy: np.ndarray, swing_leg: np.ndarray | int, point: np.ndarray
) -> np.ndarray:
    """Margin of ``point`` ``(..., 2)`` in the triangle of the feet other than ``swing_leg`` (1..4).

    ``feet_xy`` is ``(..., 4, 2)``; ``swing_leg`` broadcasts against its leading axes.
    """
    f = np.asarray(feet_xy, dtype=np.float64)[..., :2]
    swing = np.broadcast_to(np.asarray(swing_leg) - 1, f.shape[:-2])
    # indices of the three stance legs, in limb order (the margin does not depend on order)
    others = np.array([[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]])[swing]
    tri = np.take_along_axis(f, others[..., None], axis=-2)
    return triangle_margin(point, tri)


def centroid_margin_moved(
    feet_xy: np.ndarray, leg: int, swing_leg: int, cand_xy: np.ndarray
) -> np.ndarray:
    """Margin at the support triangle's centroid, for limb ``leg`` moved to each of ``cand_xy``.

    The triangle is the feet other than ``swing_leg`` (which differs from ``leg``); the
    centroid's distance to edge k is a third of that edge's altitude, so the margin is
    ``2 area / (3 longest edge)`` (never negative). The same answer as ``support_margin``
    at the centroid, in a handful of array operations.
    """
    f = np.asarray(feet_xy, dtype=np.float64)[:, :2]
    c = np.asarray(cand_xy, dtype=np.float64)[:, :2]
    a, b = (f[k] for k in range(4) if k not in (leg - 1, swing_leg - 1))
    ab = b - a
    ac = c - a
    area2 = np.abs(ab[0] * ac[:, 1] - ab[1] * ac[:, 0])
    bc = c - b
    longest = np.maximum(
        np.hypot(ab[0], ab[1]),
        np.maximum(np.hypot(ac[:, 0], ac[:, 1]), np.hypot(bc[:, 0], bc[:, 1])),
    )
    return area2 / (3.0 * np.maximum(longest, 1e-12))  # coincident feet: area 0, margin 0
