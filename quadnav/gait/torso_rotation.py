"""Torso rotation at each torso waypoint (the report's future work, section 2.6).

The report gave its IK solver only the torso position and left the rotation free, which
makes the torso jump when the solver's feasible manifold disappears. Two modes:

- ``fixed`` (the report's behaviour, made deterministic): roll = pitch = 0, yaw = the
  heading the stance suggests.
- ``optimise``: roll, pitch and yaw that maximise the limbs' cumulative remaining range,
  subject to a bound on the change from the previous waypoint (the gait then spreads the
  change over the shift so each tick stays within ``max_rate`` rad/s).

A limb's remaining range is 1 - |d| with d the foot's offset from its nominal place in the
torso frame (base state at the nominal height), horizontal components scaled by the limb's
range radius (``Reach.range_radius``) and the vertical one by ``vertical_range``: 1 with
the foot in its base state, 0 where the limb runs out of range.
"""

from __future__ import annotations

import numpy as np

from quadnav.errors import ConfigError

MODES = ("optimise", "fixed")
GRID_POINTS = 7  # candidates per axis and level of the grid search
GRID_LEVELS = 4  # refinements: the last grid spacing is the box / 6**4


def rpy_matrices(rpy: np.ndarray) -> np.ndarray:
    """``(..., 3, 3)`` rotation matrices of extrinsic x-y-z angles (scipy's ``"xyz"``): Rz Ry Rx."""
    rpy = np.asarray(rpy, dtype=np.float64)
    cr, cp, cy = np.cos(rpy[..., 0]), np.cos(rpy[..., 1]), np.cos(rpy[..., 2])
    sr, sp, sy = np.sin(rpy[..., 0]), np.sin(rpy[..., 1]), np.sin(rpy[..., 2])
    m = np.empty(rpy.shape[:-1] + (3, 3))
    m[..., 0, 0], m[..., 0, 1], m[..., 0, 2] = (
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
    )
    m[..., 1, 0], m[..., 1, 1], m[..., 1, 2] = (
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
    )
    m[..., 2, 0], m[..., 2, 1], m[..., 2, 2] = -sp, cp * sr, cp * cr
    return m


def remaining_range(
    rpy: np.ndarray,
    centre: np.ndarray,
    feet: np.ndarray,
    limbs: np.ndarray,
    nominal: np.ndarray,
    scale: np.ndarray,
) -> np.ndarray:
    """``(..., k)`` remaining range of each (foot, limb), torso at ``centre`` with ``rpy (..., 3)``.

    ``nominal`` is ``(4, 3)`` feet in the torso frame, ``scale`` ``(4, 3)`` the per-axis
    range of each limb. Vectorised over any batch of candidate rotations.
    """
    rot = rpy_matrices(rpy)  # (..., 3, 3)
    rel = np.asarray(feet) - centre  # (k, 3)
    local = np.einsum("...ji,kj->...ki", rot, rel)  # R^T rel, per candidate
    d = (local - nominal[limbs - 1]) / scale[limbs - 1]
    return 1.0 - np.linalg.norm(d, axis=-1)


class TorsoRotation:
    """Chooses the torso's roll, pitch and yaw for a torso waypoint."""

    def __init__(
        self,
        mode: str = "optimise",
        max_tilt_rad: float = 0.35,
        max_yaw_offset_rad: float = 0.35,
        max_change_rad: float = 0.2,
        vertical_range: float | None = None,
        smoothness: float = 0.5,
    ) -> None:
        if mode not in MODES:
            raise ConfigError(f"gait.torso_rotation={mode}: must be one of {', '.join(MODES)}")
        for key, value in (
            ("max_tilt_rad", max_tilt_rad),
            ("max_yaw_offset_rad", max_yaw_offset_rad),
            ("max_change_rad", max_change_rad),
            ("vertical_range", 1.0 if vertical_range is None else vertical_range),
        ):
            if not value > 0:
                raise ConfigError(f"gait.rotation.{key}={value}: must be > 0")
        if smoothness < 0:
            raise ConfigError(f"gait.rotation.smoothness={smoothness}: must be >= 0")
        self.mode = mode
        self.max_tilt = float(max_tilt_rad)
        self.max_yaw_offset = float(max_yaw_offset_rad)
        self.max_change = float(max_change_rad)
        # None: the robot's RobotSpec.vertical_range (robosimian 0.25 m), given to choose()
        self.vertical_range = None if vertical_range is None else float(vertical_range)
        self.smoothness = float(smoothness)

    def choose(
        self,
        centre: np.ndarray,
        heading: float,
        previous: np.ndarray,
        feet: np.ndarray,
        limbs: np.ndarray,
        base_state: np.ndarray,
        nominal_height: float,
        range_radius: np.ndarray,
        vertical_range: float | None = None,
    ) -> np.ndarray:
        """Roll, pitch, yaw ``(3,)`` for the torso at ``centre`` ``(3,)``.

        ``feet`` ``(k, 3)`` with their ``limbs`` (1..4) are every foot position the torso
        must serve at this waypoint (the stance now and the moving foot's landing);
        ``previous`` is the last waypoint's roll, pitch, yaw (yaw unwrapped near heading).
        ``vertical_range`` is the robot's, used when the config's is None (neither: the
        report robot's 0.25 m scaled by ``nominal_height``, 0.25 at 0.65 m).
        """
        if self.mode == "fixed":
            return np.array([0.0, 0.0, heading])
        nominal = np.column_stack([base_state, np.full(4, -nominal_height)])
        vertical = self.vertical_range or vertical_range or 0.25 / 0.65 * nominal_height
        scale = np.column_stack([range_radius, range_radius, np.full(4, vertical)])
        prev = np.array(previous, dtype=np.float64)
        prev[2] = heading + np.angle(np.exp(1j * (prev[2] - heading)))  # unwrap next to heading
        lo = np.maximum(
            prev - self.max_change, [-self.max_tilt, -self.max_tilt, heading - self.max_yaw_offset]
        )
        hi = np.minimum(
            prev + self.max_change, [self.max_tilt, self.max_tilt, heading + self.max_yaw_offset]
        )
        hi = np.maximum(hi, lo)  # a heading turn larger than max_change: stay as close as allowed
        x0 = np.clip([prev[0], prev[1], heading], lo, hi)

        def cost(x: np.ndarray) -> np.ndarray:  # (..., 3) candidates -> (...,)
            r = remaining_range(x, centre, feet, limbs, nominal, scale)
            # cumulative range, with a soft barrier that keeps any single limb off its limit
            barrier = np.sum(np.exp(-20.0 * r), axis=-1)
            change = np.sum((x - prev) ** 2, axis=-1)
            return -np.sum(r, axis=-1) + barrier + self.smoothness * change

        # coarse-to-fine grid search inside the bounds: vectorised, deterministic, and the
        # bound on the change is exact (no solver can step outside the box)
        best, half = x0, (hi - lo) / 2.0
        centre_box = (lo + hi) / 2.0
        for level in range(GRID_LEVELS):
            mid = centre_box if level == 0 else best
            axes = [np.linspace(mid[i] - half[i], mid[i] + half[i], GRID_POINTS) for i in range(3)]
            grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 3)
            grid = np.clip(np.vstack([grid, best]), lo, hi)
            values = cost(grid)
            best = grid[int(np.argmin(values))]
            half = half * 2.0 / (GRID_POINTS - 1)
        return best
