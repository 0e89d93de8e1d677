"""Torso height and rotation at each torso waypoint (the report's future work, section 2.6).

The report gave its IK solver only the torso position and left the rotation free, which
makes the torso jump when the solver's feasible manifold disappears, and it put the torso
at the terrain under it plus the nominal height, whatever the feet: on terraces and beside
raised blocks a limb then needed more than its full reach (issue 15). ``TorsoPose`` chooses
the height and the attitude together, from the feet the waypoint serves:

- every candidate (z, roll, pitch, yaw) is scored by each served limb's slack inside its
  reach band (``quadnav.robot.reach_model``: the hip-to-wrist distance the IK reaches along
  that direction, sampled from the kinematic model), a smooth minimum over the limbs, and
  by the torso's and shoulders' clearance above the terrain near them;
- ``TorsoRotation`` holds the attitude's bounds: ``fixed`` (the report's, made
  deterministic) keeps roll = pitch = 0 and yaw = the heading the stance suggests;
  ``optimise`` searches roll, pitch and yaw within bounds on the tilt, the yaw offset and
  the change from the previous waypoint (the gait then spreads the change over the shift
  so each tick stays within ``max_rate`` rad/s).

The earlier model scored rotations by a foot's offset from its nominal place scaled per
axis (the range radius, a vertical range): an ellipsoid that gave -9.4 deg of roll where
about -20 deg was best on side slopes. The band replaces it.
"""

from __future__ import annotations

import numpy as np

from quadnav.errors import ConfigError

MODES = ("optimise", "fixed")
POSE_POINTS = 5  # TorsoPose: candidates per axis (z, roll, pitch, yaw) and level: 625 a pass
POSE_LEVELS = 5  # ... refinements: the last spacing is the box / 4**5 (0.6 mm in 0.6 m)
HARD_SLACK = 0.03  # band slack every limb keeps, a fraction of its base-state hip-to-wrist
# distance (robosimian 1.9 cm): about the band's sampling step
HARD_WEIGHT = 10.0  # ... a shortfall from it costs this many times a shortfall from the target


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


class TorsoRotation:
    """The bounds on the torso's roll, pitch and yaw at a waypoint (``TorsoPose`` searches
    within them), and the vertical range the support region's circles shrink with."""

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
        # None: the robot's RobotSpec.vertical_range (robosimian 0.25 m): the vertical offset
        # at which a range circle of the support region has shrunk to nothing
        self.vertical_range = None if vertical_range is None else float(vertical_range)
        self.smoothness = float(smoothness)


class TorsoPose:
    """Chooses a torso waypoint's height and attitude together, from the feet it serves.

    Every candidate (z, roll, pitch, yaw) is scored by the limbs' reach (``ReachBand``: each
    limb's hip-to-wrist distance must lie in the band the IK can reach along that
    direction): each foot the waypoint serves (and each torso point over the terrain) costs
    its slack's shortfall from ``slack_target``, softened by ``slack_scale``; then the
    departure from the guessed height, the tilt, and the change from the previous waypoint.
    A slack below ``HARD_SLACK`` of the limb's length costs ``HARD_WEIGHT`` times more: no
    prior may push a limb out of its band. A coarse-to-fine grid over the 4-D box, one array
    pass per level. ``fixed`` rotation keeps roll = pitch = 0 and yaw = heading and chooses
    the height alone.
    """

    def __init__(
        self,
        rotation: TorsoRotation,
        height_span: float,
        height_weight: float,
        level_weight: float,
        slack_scale: float,
        slack_target: float,
        fold_margin: float = 0.0,
    ) -> None:
        self.rotation = rotation
        self.slack_target = float(slack_target)
        self.fold_margin = float(fold_margin)
        self.height_span = float(height_span)
        self.height_weight = float(height_weight)
        self.level_weight = float(level_weight)
        self.slack_scale = float(slack_scale)

    def slack(self, x, xy, feet, foot_rot, limbs, band, fold_margin: float = 0.0) -> np.ndarray:
        """``(..., k)`` band slack of each served foot for candidates ``x (..., 4)``."""
        d, low, high = self.bounds(x, xy, feet, foot_rot, limbs, band)
        return np.minimum(d - low - fold_margin, high - d)

    def bounds(self, x, xy, feet, foot_rot, limbs, band):
        """``(distance, low, high)`` of each served limb (``reach_model.band_bounds``)."""
        from quadnav.robot.reach_model import band_bounds, hip_wrist_vectors

        pos = np.concatenate([np.broadcast_to(xy, x.shape[:-1] + (2,)), x[..., :1]], axis=-1)
        v = hip_wrist_vectors(pos, rpy_matrices(x[..., 1:]), feet, foot_rot, band, limbs)
        return band_bounds(v, band, limbs)

    def choose(
        self,
        xy: np.ndarray,
        z_guess: float,
        heading: float,
        previous: np.ndarray | None,
        feet: np.ndarray,
        foot_rot: np.ndarray,
        limbs: np.ndarray,
        band,
        body: np.ndarray | None = None,
        ground: np.ndarray | None = None,
    ) -> tuple[float, np.ndarray, float]:
        """``(z, rpy (3,), min slack)`` for the torso over ``xy`` serving ``feet (k, 3)`` with
        foot rotations ``foot_rot (k, 3, 3)`` on ``limbs (k,)``.

        The height is searched within ``z_guess`` +- ``height_span``; ``previous`` is the
        last waypoint's (z, roll, pitch, yaw) (None for the start: attitude bounded only by
        the tilt and yaw limits). ``body`` ``(p, 3)`` are points of the torso and shoulders
        (torso frame) that must stay above ``ground`` ``(p,)`` (the terrain near each, plus
        the clearance wanted): their heights above it count as slack too, so the torso
        does not sink onto a step edge to ease a stretched limb.
        """
        rot = self.rotation
        fixed = rot.mode == "fixed"
        if previous is None:
            prev = np.array([z_guess, 0.0, 0.0, heading])
            change = np.inf
        else:
            prev = np.array(previous, dtype=np.float64)
            prev[3] = heading + np.angle(np.exp(1j * (prev[3] - heading)))
            change = rot.max_change
        lo = np.array(
            [
                z_guess - self.height_span,
                max(prev[1] - change, -rot.max_tilt),
                max(prev[2] - change, -rot.max_tilt),
                max(prev[3] - change, heading - rot.max_yaw_offset),
            ]
        )
        hi = np.array(
            [
                z_guess + self.height_span,
                min(prev[1] + change, rot.max_tilt),
                min(prev[2] + change, rot.max_tilt),
                min(prev[3] + change, heading + rot.max_yaw_offset),
            ]
        )
        hi = np.maximum(hi, lo)  # a turn larger than max_change: stay as close as allowed
        if fixed:
            lo[1:] = hi[1:] = [0.0, 0.0, heading]
        x0 = np.clip([z_guess, prev[1], prev[2], heading], lo, hi)
        smooth = rot.smoothness if previous is not None else 0.0

        hard = HARD_SLACK * float(np.max(band.nominal))

        def cost(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            d, low, high = self.bounds(x, xy, feet, foot_rot, limbs, band)
            # the soft target counts the folded end raised by fold_margin (where the thigh
            # may touch the torso: the band knows only the IK), the hard barrier half of it,
            # so a limb that needs nearly its whole range still gets it
            s = np.minimum(d - low - 0.5 * self.fold_margin, high - d)
            soft = np.minimum(d - low - self.fold_margin, high - d)
            if body is not None:
                # world z of each body point: z + (R p)_z, the third row of R
                rz = rpy_matrices(x[..., 1:])[..., 2, :]
                clear = x[..., :1] + rz @ body.T - ground
                s = np.concatenate([s, clear], axis=-1)
                soft = np.concatenate([soft, clear], axis=-1)
            d = x - prev
            # a soft hinge per limb: slack beyond the target is worth nothing (the height
            # and attitude then stay near their priors), a limb short of it costs about
            # its shortfall, so the tightest limbs decide
            tau = self.slack_scale
            c = tau * np.sum(np.logaddexp(0.0, (self.slack_target - soft) / tau), axis=-1)
            c = c + HARD_WEIGHT * tau * np.sum(np.logaddexp(0.0, (hard - s) / tau), axis=-1)
            c = c + smooth * np.sum(d[..., 1:] ** 2, axis=-1)
            c = c + self.height_weight * (x[..., 0] - z_guess) ** 2
            c = c + self.level_weight * np.sum(x[..., 1:3] ** 2, axis=-1)
            return c, s.min(axis=-1)

        best, half = x0, (hi - lo) / 2.0
        mid = (lo + hi) / 2.0
        for level in range(POSE_LEVELS):
            centre = mid if level == 0 else best
            axes = [
                np.linspace(centre[i] - half[i], centre[i] + half[i], POSE_POINTS)
                if half[i] > 0
                else np.array([centre[i]])
                for i in range(4)
            ]
            grid = np.stack(np.meshgrid(*axes, indexing="ij"), -1).reshape(-1, 4)
            grid = np.clip(np.vstack([grid, best]), lo, hi)
            values, _ = cost(grid)
            best = grid[int(np.argmin(values))]
            half = half * 2.0 / (POSE_POINTS - 1)
        _, slack = cost(best[None])
        return float(best[0]), best[1:].copy(), float(slack[0])
