"""Get-Estimated-Torso-XY-Yaw (report section 2.5) and the base-state feet of a torso pose.

Limb numbering is the report's: 1 front left, 2 front right, 3 back right, 4 back left;
arrays of feet are ``(..., 4, 2)`` in that order (index = limb - 1).
"""

from __future__ import annotations

import numpy as np


def wrap_angle(a: np.ndarray | float) -> np.ndarray:
    """Angles wrapped to [-pi, pi)."""
    return (np.asarray(a, dtype=np.float64) + np.pi) % (2.0 * np.pi) - np.pi


def estimate_torso(feet_xy: np.ndarray, base_state: np.ndarray | None = None) -> np.ndarray:
    """The torso (x, y, yaw) a stance implies, for any number of stances at once.

    ``feet_xy`` is ``(..., 4, 2)`` (extra columns such as Z are ignored); returns
    ``(..., 3)``. yaw is the heading of v = v_l + v_r, where v_l points from the back-left
    to the front-left foot and v_r from the back-right to the front-right foot. x, y is the
    mean of the four feet (the report's estimate) minus the mean of ``base_state`` rotated
    to yaw: a robot whose torso origin is not centred over its base-state feet (laikago's
    feet average 0.12 m behind its chassis origin) stands with its torso there, not at the
    feet's mean. Without ``base_state`` (or for a centred one) it is the report's mean.
    """
    f = np.asarray(feet_xy, dtype=np.float64)[..., :2]
    centre = f.mean(axis=-2)
    v = (f[..., 0, :] - f[..., 3, :]) + (f[..., 1, :] - f[..., 2, :])
    yaw = np.arctan2(v[..., 1], v[..., 0])
    if base_state is not None:
        centre = centre - base_offset(base_state, yaw)
    return np.concatenate([centre, yaw[..., None]], axis=-1)


def base_offset(base_state: np.ndarray, yaw: np.ndarray | float) -> np.ndarray:
    """``(..., 2)``: the mean of the base-state feet, rotated to ``yaw`` (torso to feet' mean)."""
    bx, by = np.asarray(base_state, dtype=np.float64)[:, :2].mean(axis=0)
    c, s = np.cos(yaw), np.sin(yaw)
    return np.stack([c * bx - s * by, s * bx + c * by], axis=-1)


def base_state_feet(base_state: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """World (x, y) ``(..., 4, 2)`` of the base-state feet for torso poses ``(..., 3)``."""
    p = np.asarray(poses, dtype=np.float64)
    b = np.asarray(base_state, dtype=np.float64)  # (4, 2) in the torso frame
    c, s = np.cos(p[..., 2])[..., None], np.sin(p[..., 2])[..., None]
    x = p[..., 0, None] + c * b[:, 0] - s * b[:, 1]
    y = p[..., 1, None] + s * b[:, 0] + c * b[:, 1]
    return np.stack([x, y], axis=-1)
