"""The body path as a curve the step planner can project onto and move along.

Algorithm 6 of the report places the desired foothold by taking the path point closest to
the estimated torso and shifting the torso along the path by dL from there. ``PathTrack``
does both in arc length: ``project`` gives the closest point's arc length (of a copy of
the path resampled every ``spacing`` metres, through a KD-tree, so many points project in
one call), ``pose_at`` the (x, y, yaw) at an arc length, clamped to the ends, so beyond the
goal the desired footholds are the goal's base-state feet. ``mean_rate_to_go`` turns a cost
rate given at the path's vertices (cost per metre of travel there) into the mean rate over
the rest of the path from each arc length: the step planner's local cost-to-go.
"""

from __future__ import annotations

import bisect

import numpy as np
from scipy.spatial import cKDTree

from quadnav.errors import InputError


class PathTrack:
    def __init__(self, poses: np.ndarray, spacing: float = 0.01) -> None:
        p = np.asarray(poses, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 3 or len(p) == 0 or not np.all(np.isfinite(p)):
            raise InputError(
                f"body path poses must be a non-empty finite (n, 3) array, got shape {p.shape}"
            )
        yaw = np.unwrap(p[:, 2])
        step = np.linalg.norm(np.diff(p[:, :2], axis=0), axis=1)
        # of repeated points (turns on the spot) keep the last, with the yaw the turn reaches
        keep = np.concatenate([step > 1e-9, [True]])
        self.xy = p[keep, :2]
        self.yaw = yaw[keep]
        self.s = np.concatenate(
            [[0.0], np.cumsum(np.linalg.norm(np.diff(self.xy, axis=0), axis=1))]
        )
        self.length = float(self.s[-1])
        n = max(int(np.ceil(self.length / spacing)), 1) + 1
        self._dense_s = np.linspace(0.0, self.length, n)
        dense = np.column_stack(
            [
                np.interp(self._dense_s, self.s, self.xy[:, 0]),
                np.interp(self._dense_s, self.s, self.xy[:, 1]),
            ]
        )
        self._tree = cKDTree(dense)
        self._dense_x, self._dense_y = dense[:, 0].copy(), dense[:, 1].copy()
        # plain lists for the scalar pose_at, which the step planner calls once per expansion
        self._s_list = self.s.tolist()
        self._pose_list = np.column_stack([self.xy, self.yaw]).tolist()

    @property
    def dense_s(self) -> np.ndarray:
        """The arc lengths of the resampled path (``project`` answers with these)."""
        return self._dense_s

    def mean_rate_to_go(self, rate: np.ndarray) -> np.ndarray:
        """Mean of ``rate`` over the path from each ``dense_s`` to the end: ``(n_dense,)``.

        ``rate`` ``(len(self.xy),)`` is a cost per metre at each (kept) vertex, linear in
        between, so ``mean * (length - s)`` is the cost of the rest of the path (trapezoid
        rule, exact for the linear interpolant). At the end, where no path is left, it is
        the rate there."""
        r = np.asarray(rate, dtype=np.float64)
        if r.shape != self.s.shape:
            raise InputError(
                f"rate must have one value per path vertex {self.s.shape}, got {r.shape}"
            )
        dense = np.interp(self._dense_s, self.s, r)
        seg = 0.5 * (dense[1:] + dense[:-1]) * np.diff(self._dense_s)
        to_go = np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])
        left = self.length - self._dense_s
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(left > 1e-12, to_go / np.maximum(left, 1e-12), dense)

    def project(self, xy: np.ndarray) -> np.ndarray | float:
        """Arc length of the path point closest to ``xy`` (``(2,)`` or ``(n, 2)``)."""
        if (
            len(xy) == 2 and np.ndim(xy[0]) == 0
        ):  # one point: a plain scan beats the tree's call overhead
            d = (self._dense_x - xy[0]) ** 2 + (self._dense_y - xy[1]) ** 2
            return float(self._dense_s[d.argmin()])
        _, k = self._tree.query(xy)
        return self._dense_s[k]

    def tangent_at(self, s: float) -> tuple[float, float]:
        """Unit direction of travel at arc length ``s`` (of the segment holding it)."""
        sl, pl = self._s_list, self._pose_list
        if len(sl) == 1:
            return (1.0, 0.0)
        k = min(max(bisect.bisect_right(sl, s) - 1, 0), len(sl) - 2)
        a, b = pl[k], pl[k + 1]
        d = sl[k + 1] - sl[k]
        return ((b[0] - a[0]) / d, (b[1] - a[1]) / d)

    def pose_at(self, s: float) -> tuple[float, float, float]:
        """(x, y, yaw) at arc length ``s`` (clamped to [0, length])."""
        sl, pl = self._s_list, self._pose_list
        if s <= 0.0 or len(sl) == 1:
            return tuple(pl[0])
        if s >= self.length:
            return tuple(pl[-1])
        k = bisect.bisect_right(sl, s) - 1
        t = (s - sl[k]) / (sl[k + 1] - sl[k])
        a, b = pl[k], pl[k + 1]
        return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2]))
