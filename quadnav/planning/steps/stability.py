"""Support-triangle margin: how far a point lies inside the triangle of three stance feet.

The step planner's stability term (an addition to the report, which says its desired
footholds "can lead to over stretched and comparatively unstable robot poses"): while a
leg swings, the other three feet hold the robot, and the torso's planned position should
sit well inside their triangle.
"""

from __future__ import annotations

import numpy as np

from quadnav.planning.steps.torso_estimate import estimate_torso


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


# the two limbs (index) that stay in the support triangle when limb index i has moved and
# limb index j swings next (i != j): the triangle is those two feet and the moved one
_TWO = np.array(
    [
        [[k for k in range(4) if k not in (i, j)] if i != j else [0, 0] for j in range(4)]
        for i in range(4)
    ]
)


def centroid_margin_moved(
    feet_xy: np.ndarray,
    leg: int | np.ndarray,
    swing_leg: int | np.ndarray,
    cand_xy: np.ndarray,
) -> np.ndarray:
    """Margin at the support triangle's centroid, for limb ``leg`` moved to each of ``cand_xy``.

    The triangle is the feet other than ``swing_leg`` (which differs from ``leg``); the
    centroid's distance to edge k is a third of that edge's altitude, so the margin is
    ``2 area / (3 longest edge)`` (never negative). The same answer as ``support_margin``
    at the centroid, in a handful of array operations. ``feet_xy`` is one stance ``(4, 2)``
    or one per move ``(n, 4, 2)``; ``leg`` and ``swing_leg`` one limb or one per move.
    """
    c = np.asarray(cand_xy, dtype=np.float64)[:, :2]
    n = len(c)
    f = np.broadcast_to(np.asarray(feet_xy, dtype=np.float64)[..., :2], (n, 4, 2))
    two = _TWO[np.asarray(leg) - 1, np.asarray(swing_leg) - 1]  # (2,) or (n, 2)
    ab = np.take_along_axis(f, np.broadcast_to(two, (n, 2))[..., None], axis=1)  # (n, 2, 2)
    a, b = ab[:, 0], ab[:, 1]
    e = b - a
    ac = c - a
    area2 = np.abs(e[:, 0] * ac[:, 1] - e[:, 1] * ac[:, 0])
    bc = c - b
    longest = np.maximum(
        np.hypot(e[:, 0], e[:, 1]),
        np.maximum(np.hypot(ac[:, 0], ac[:, 1]), np.hypot(bc[:, 0], bc[:, 1])),
    )
    return area2 / (3.0 * np.maximum(longest, 1e-12))  # coincident feet: area 0, margin 0


def stance_margin(
    feet_xy: np.ndarray,
    swing_leg: np.ndarray | int,
    point: str,
    base_state: np.ndarray | None = None,
) -> np.ndarray:
    """Support margin of stances ``(..., 4, 2)`` for the swing of ``swing_leg``.

    ``point`` is where the torso is taken to be during the swing: ``torso`` the estimated
    torso of the stance (mean of the four feet; 0 on the diagonal of a square stance, so a
    crawl that does not shift its torso has no margin), ``support_centroid`` the centroid of
    the three stance feet, where a crawl gait shifts the torso before it lifts a foot (the
    margin then measures how wide the support triangle is: about 0.3 m in robosimian's base
    state, less when a foot is staggered or far to the side). ``base_state`` places the
    estimated torso of a robot whose torso is not centred over its base-state feet
    (``estimate_torso``).
    """
    f = np.asarray(feet_xy, dtype=np.float64)[..., :2]
    if point == "torso":
        p = estimate_torso(f, base_state)[..., :2]
    else:
        swing = np.broadcast_to(np.asarray(swing_leg) - 1, f.shape[:-2])
        p = (
            f.sum(axis=-2) - np.take_along_axis(f, swing[..., None, None], axis=-2)[..., 0, :]
        ) / 3.0
    return support_margin(f, swing_leg, p)
