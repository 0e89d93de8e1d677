"""Foot orientations normal to the ground and their interpolation (report section 2.6).

The report's recipe: n = (dh/dx, dh/dy, 1) normalised, axis = n x z, phi = arccos(n . z),
R_rotation = from_axis_angle(axis, phi), R = U R_rotation with U the upright foot rotation.
With that sign of the gradient, the rotation about n x z by phi is exactly the rotation
taking z onto the true surface normal (-dh/dx, -dh/dy, 1): both have axis
(dh/dy, -dh/dx, 0) and the same angle. quadnav applies it in the world frame, after the
upright rotation (R = R_rotation U, U being the foot's orientation relative to the torso
heading when the robot stands on flat ground), so a foot whose sole faces down on flat
ground has its sole normal equal to the terrain normal on a slope.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

# The report prints U = [0,0,-1, 0,-1,0, 1,0,0], whose determinant is -1: a reflection, not a
# rotation (a sign slip in the middle entry). The proper rotation it stands for is Ry(-90°),
# which agrees with it in the first and last columns: the foot's x axis along world z.
REPORT_UPRIGHT = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])


def surface_normals(gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    """Unit normals ``(..., 3)`` of the surface z = h(x, y) with gradient (gx, gy)."""
    n = np.stack(
        [-np.asarray(gx, float), -np.asarray(gy, float), np.ones_like(np.asarray(gx, float))], -1
    )
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def tilt_to_normal(gx: np.ndarray, gy: np.ndarray) -> Rotation:
    """The report's R_rotation: axis = n x z with n = (gx, gy, 1), angle = arccos(n . z).

    That is the shortest rotation taking world z to the surface normal; vectorised over
    any number of (gx, gy).
    """
    gx = np.atleast_1d(np.asarray(gx, dtype=np.float64))
    gy = np.atleast_1d(np.asarray(gy, dtype=np.float64))
    n = np.stack([gx, gy, np.ones_like(gx)], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    axis = np.cross(n, [0.0, 0.0, 1.0])
    phi = np.arccos(np.clip(n[:, 2], -1.0, 1.0))
    norm = np.linalg.norm(axis, axis=-1, keepdims=True)
    unit = np.divide(axis, norm, out=np.zeros_like(axis), where=norm > 1e-12)
    return Rotation.from_rotvec(unit * phi[:, None])


def foot_rotations(
    gx: np.ndarray, gy: np.ndarray, yaw: float, upright: np.ndarray = REPORT_UPRIGHT
) -> Rotation:
    """Foot orientations normal to the ground: R = R_rotation Rz(yaw) U.

    ``upright`` is the foot's rotation relative to the torso frame on flat ground (the
    report's U by default; a robot model gives its own), ``yaw`` the torso heading.
    """
    heading = Rotation.from_euler("z", yaw) * Rotation.from_matrix(upright)
    return tilt_to_normal(gx, gy) * heading


def slerp(q0: np.ndarray, q1: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Quaternions ``(len(t), 4)`` (xyzw) on the shortest arc from q0 to q1 (one Slerp call)."""
    key = Rotation.from_quat(np.stack([q0, q1]))
    return Slerp([0.0, 1.0], key)(np.clip(np.asarray(t, dtype=np.float64), 0.0, 1.0)).as_quat()
