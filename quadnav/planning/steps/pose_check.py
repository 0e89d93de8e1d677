"""Is there a torso height at which the gait can serve a step? The step planner asks.

The range circles of the torso-shift check (``validity.torso_can_shift``) are sampled with
the torso at its nominal height over flat ground, shrunk by each foot's offset from the
plane of the feet; the gait then chooses the torso's height and attitude by the limbs'
reach bands and the body's clearance (``gait.torso_rotation.TorsoPose``). On terraces the
two disagreed: a stance spanning three treads (feet at 0.15, 0.40 and 0.75 m) passed the
circles, and the gait found no height at which the stretched limb, the folded one and the
torso's clearance above the higher tread all held; the walk failed its IK there (issue 15).

``PoseCheck`` asks the gait's own question of each step the search keeps, in one array
pass per batch: with the torso over where its shift will take it (``xy``: the centroid of
the shift region's grid points), at the heading the gait will use, tilted to the plane of
the five feet (clipped to the gait's maximum tilt), is there a height at which

- every limb the step's waypoint serves (the four feet, the landing, and the swing's
  corners above the lift-off and the landing) is inside its reach band
  (``reach_model.band_slack``, the fold end raised by half the fold margin, as the gait's
  hard barrier), and
- every body point (torso and shoulders, ``TorsoReach.body``) stays ``clearance`` above the
  highest terrain within ``BODY_GROUND_RADIUS`` of it?

The height is searched on a coarse then a fine grid around the feet's mean plus the
nominal height. The attitude is not searched (the gait may roll, pitch and turn further),
so the check errs towards refusing a step the gait could just serve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from quadnav.gait.torso_rotation import rpy_matrices
from quadnav.maps.grid_map import GridMap
from quadnav.robot.reach_model import band_bounds
from quadnav.robot.torso_reach import (
    BODY_CLEARANCE,
    BODY_GROUND_RADIUS,
    FOLD_MARGIN,
    TorsoReach,
)

NOMINAL = 0.65  # robosimian's nominal height, at which the torso_reach margins are given
SPAN = 0.35  # heights searched: the feet's mean + nominal height +- this (robosimian), m
COARSE, FINE = 15, 9  # heights per pass: 5 cm, then 1.25 cm apart (robosimian)
# the slack (m) a step needs here for the gait to serve it: the gait's own pose differs (it
# turns the feet to the terrain, weighs a height prior, bounds the attitude's change), and
# over the 936 steps of six terraces plans every waypoint the gait left short of its band
# had less than 0.03 m here (robosimian's: the step planner's default pose_slack_m and the
# gait's choice between the two region centres scale it with the robot, serve_slack)
SERVE_SLACK = 0.03


def serve_slack(nominal_height: float) -> float:
    """``SERVE_SLACK`` scaled to a robot of ``nominal_height`` (m), as the other margins are:
    3 cm is 5 % of robosimian's limb and 10 % of a Go1's."""
    return SERVE_SLACK * (float(nominal_height) / NOMINAL)


def attitude(yaw: np.ndarray, gradient: np.ndarray) -> np.ndarray:
    """``(n, 3, 3)``: the torso turned to ``yaw`` ``(n,)`` with its z axis normal to the
    plane of ``gradient`` ``(n, 2)`` (dz/dx, dz/dy)."""
    cs, sn = np.cos(yaw), np.sin(yaw)
    g_fwd = gradient[:, 0] * cs + gradient[:, 1] * sn
    g_left = -gradient[:, 0] * sn + gradient[:, 1] * cs
    pitch = -np.arctan(g_fwd)
    roll = np.arctan(g_left * np.cos(pitch))
    return rpy_matrices(np.column_stack([roll, pitch, yaw]))


class PoseCheck:
    """The torso-pose test of one plan: a height map dilated once, then ``slack`` per batch.

    ``torso``: the robot's ``TorsoReach``; ``height``: the terrain; ``nominal_height``,
    ``step_height``: the robot's. The plane each step's torso is tilted to comes with the
    step, its tilt already clipped to the gait's (``validity.plane_fit_moved``)."""

    def __init__(
        self,
        torso: TorsoReach,
        height: GridMap,
        nominal_height: float,
        step_height: float,
    ) -> None:
        self.band = torso.band
        scale = float(nominal_height) / NOMINAL
        self.nominal = float(nominal_height)
        self.apex = float(step_height)
        self.clearance = BODY_CLEARANCE * scale
        self.fold = 0.5 * FOLD_MARGIN * scale  # the gait's hard barrier takes half of it
        self.span = SPAN * scale
        self.body = np.asarray(torso.body, dtype=np.float64)  # (p, 3)
        # the wrist above the sole point, in the torso's heading frame (feet upright)
        band = self.band
        self.wrist = torso.uprights @ band.wrist + np.array([0.0, 0.0, band.sole_offset])
        # the highest terrain within BODY_GROUND_RADIUS of each cell (unknown: no bound)
        self.res, self.origin = float(height.resolution), height.origin
        r = max(1, int(math.ceil(BODY_GROUND_RADIUS / self.res)))
        yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
        data = np.where(np.isfinite(height.data), height.data, -np.inf)
        self.ground = ndimage.maximum_filter(data, footprint=(xx**2 + yy**2) <= r * r)

    def _ground_at(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        ny, nx = self.ground.shape
        ix = np.rint((x - self.origin[0]) / self.res).astype(np.int64)
        iy = np.rint((y - self.origin[1]) / self.res).astype(np.int64)
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        g = self.ground[np.clip(iy, 0, ny - 1), np.clip(ix, 0, nx - 1)]
        return np.where(inside, g, -np.inf)

    def slack(
        self,
        feet: np.ndarray,
        li: np.ndarray,
        cand: np.ndarray,
        xy: np.ndarray,
        yaw: np.ndarray,
        gradient: np.ndarray,
    ) -> np.ndarray:
        """``(n,)``: the best, over torso heights, of the least slack (m) of the served
        limbs' bands and the body's clearance, for limb index ``li`` ``(n,)`` moving from
        the stances ``feet`` ``(n, 4, 3)`` to ``cand`` ``(n, 3)``, the torso over ``xy``
        ``(n, 2)`` at heading ``yaw`` ``(n,)``, tilted to the plane of ``gradient``
        ``(n, 2)`` (dz/dx, dz/dy, already clipped). Negative: no height serves the step."""
        return self.serve(feet, li, cand, xy, yaw, gradient)[0]

    def serve(self, feet, li, cand, xy, yaw, gradient) -> tuple[np.ndarray, np.ndarray]:
        """``slack``'s ``(n,)`` slack and the torso height ``(n,)`` that has it."""
        if len(cand) == 0:
            return np.zeros(0), np.zeros(0)
        return self._search(self._setup(feet, li, cand, xy, yaw, gradient))

    def serves(self, feet, li, cand, xy, yaw, gradient, need: float) -> np.ndarray:
        """``(n,)``: ``slack(...) >= need``. The height the feet's mean plus the nominal
        height is tried first, and only the rows it leaves short are searched: on level
        ground that is nearly all of them, and the answer is the same."""
        n = len(cand)
        if n == 0:
            return np.zeros(0, dtype=bool)
        setup = self._setup(feet, li, cand, xy, yaw, gradient)
        ok = self._slack_at(setup, setup.centre[:, None])[:, 0] >= need
        rest = np.flatnonzero(~ok)
        if len(rest):
            ok[rest] = self._search(setup.rows(rest))[0] >= need
        return ok

    def _setup(self, feet, li, cand, xy, yaw, gradient) -> _Served:
        """What the height search reads: the served limbs' hip-to-wrist vectors with the
        torso at height 0, the change per metre of height, the body's clearance at 0."""
        n = len(cand)
        p0 = feet[np.arange(n), li]  # (n, 3) lift-off
        top = np.maximum(p0[:, 2], cand[:, 2]) + self.apex
        pts = np.concatenate(
            [
                feet,
                cand[:, None],
                np.column_stack([p0[:, :2], top])[:, None],
                np.column_stack([cand[:, :2], top])[:, None],
            ],
            axis=1,
        )  # (n, 7, 3)
        limbs = np.concatenate(
            [np.broadcast_to(np.arange(1, 5), (n, 4)), np.repeat(li[:, None] + 1, 3, 1)], 1
        )
        rot = attitude(yaw, gradient)  # (n, 3, 3)
        cs, sn = np.cos(yaw), np.sin(yaw)
        # wrists: sole point + the upright wrist offset turned to the heading
        w = self.wrist[limbs - 1]  # (n, 7, 3)
        wx = cs[:, None] * w[..., 0] - sn[:, None] * w[..., 1]
        wy = sn[:, None] * w[..., 0] + cs[:, None] * w[..., 1]
        wrist = pts + np.stack([wx, wy, w[..., 2]], axis=-1)
        # hip-to-wrist in the torso frame for the torso at height 0; a height z adds -z R^T e_z
        rel = wrist - np.concatenate([xy, np.zeros((n, 1))], axis=1)[:, None]
        v0 = np.einsum("nji,nkj->nki", rot, rel) - self.band.hip[limbs - 1]  # (n, 7, 3)
        # the body's clearance is linear in the height: z + min_p (R p)_z - ground_p
        bw = np.einsum("nij,pj->npi", rot, self.body)  # (n, p, 3)
        ground = self._ground_at(xy[:, None, 0] + bw[..., 0], xy[:, None, 1] + bw[..., 1])
        clear0 = np.min(bw[..., 2] - ground, axis=1) - self.clearance  # (n,)
        centre = pts[:, :4, 2].mean(axis=1) + self.nominal
        return _Served(v0, rot[:, 2, :], limbs, clear0, centre)

    def _slack_at(self, setup: _Served, z: np.ndarray) -> np.ndarray:
        """``(n, k)``: the least slack of the served limbs and the body at heights ``z``."""
        v = setup.v0[:, None] - z[..., None, None] * setup.up[:, None, None, :]  # (n, k, 7, 3)
        d, low, high = band_bounds(v, self.band, setup.limbs[:, None, :])
        limbs = np.minimum(d - low - self.fold, high - d).min(axis=-1)
        return np.minimum(limbs, z + setup.clear0[:, None])

    def _search(self, setup: _Served) -> tuple[np.ndarray, np.ndarray]:
        rows = np.arange(len(setup.centre))
        best_z, best, half = setup.centre, None, self.span
        for k in (COARSE, FINE):
            z = best_z[:, None] + np.linspace(-half, half, k)[None]
            s = self._slack_at(setup, z)
            i = np.argmax(s, axis=1)
            best, best_z = s[rows, i], z[rows, i]
            half = 2.0 * half / (k - 1)
        return best, best_z


@dataclass(frozen=True)
class _Served:
    """``PoseCheck._setup``'s arrays, one row per step."""

    v0: np.ndarray  # (n, 7, 3) hip-to-wrist vectors, torso frame, torso at height 0
    up: np.ndarray  # (n, 3) R^T e_z: a metre of height takes this off each vector
    limbs: np.ndarray  # (n, 7) the served limbs (1..4)
    clear0: np.ndarray  # (n,) the body's clearance at height 0 (it grows with the height)
    centre: np.ndarray  # (n,) the heights searched are centred here

    def rows(self, rows: np.ndarray) -> _Served:
        return _Served(*(a[rows] for a in (self.v0, self.up, self.limbs, self.clear0, self.centre)))
