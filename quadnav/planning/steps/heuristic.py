"""The step search's heuristic (Algorithm 7's form) and its goal metric, on torso poses.

``w_h' sqrt(h_wx rem^2 + h_wyaw dyaw^2)`` with ``rem`` the body path left after the torso's
closest point (``heuristic: path``; the report's straight distance to the goal,
``h_wx dx^2 + h_wy dy^2``, misleads the search wherever the path detours) and
``w_h' = w_h + typical step cost per metre`` with ``h_step_cost``, so that on costly
terrain f does not grow along every branch. With ``h_cost_to_go`` that rate is local: the
mean, over the body path still ahead of the torso's closest point, of the step cost per
metre at each path point (``step_cost_rate``), so a path whose last metres are costly (a
cinder-block course: 0.31 against a whole-path median of 0.08), or whose footholds sit away
from where the feet should go (block faces' keep-out bands), informs the search there
instead of letting it spread wide.
"""

from __future__ import annotations

import math

import numpy as np

from quadnav.maps.scatter import ScatterList
from quadnav.planning.steps.path_track import PathTrack
from quadnav.planning.steps.torso_estimate import base_state_feet, wrap_angle


class StepHeuristic:
    """Built once per plan; called on arrays of torso poses (x, y, yaw).

    ``weights``: the planner's config (``w_h``, ``heuristic``, ``h_step_cost``,
    ``h_cost_to_go``, ``h_wx``, ``h_wy``, ``h_wyaw``, ``w_x``, ``w_y``, ``w_c``);
    ``radius``: each limb's successor radius; ``dl``: the step length.
    """

    def __init__(
        self,
        weights,
        scatter: ScatterList,
        track: PathTrack,
        base: np.ndarray,
        radius: list[float],
        dl: float,
        goal: tuple[float, float, float],
    ) -> None:
        c = self.c = weights
        self.track = track
        self.goal = tuple(float(v) for v in goal)
        self.along_path = c.heuristic == "path"
        self.w_h = float(c.w_h)
        self.rate_to_go = None  # the local step-cost rate ahead, per dense path sample
        if c.h_step_cost and c.h_cost_to_go and self.along_path:
            rate = step_cost_rate(c, scatter, track, base, radius, dl)
            self.rate_to_go = track.mean_rate_to_go(rate)
        elif c.h_step_cost:
            self.w_h += expected_step_cost(c, scatter, track) * 4.0 / dl

    def goal_error(self, tx: float, ty: float, tyaw: float) -> float:
        """The weighted error of a torso pose to the goal (Algorithms 4, 8)."""
        c, (gx, gy, gyaw) = self.c, self.goal
        dyaw = (tyaw - gyaw + math.pi) % (2.0 * math.pi) - math.pi
        return math.sqrt(c.h_wx * (tx - gx) ** 2 + c.h_wy * (ty - gy) ** 2 + c.h_wyaw * dyaw**2)

    def __call__(
        self, tx: np.ndarray, ty: np.ndarray, tyaw: np.ndarray, near: tuple | None = None
    ) -> np.ndarray:
        """The heuristic of torso poses; ``near``: arrays (s, x, y, ux, uy) of a torso
        nearby (the parent's arc length, position and path tangent), one per pose."""
        c, (gx, gy, gyaw) = self.c, self.goal
        dyaw = wrap_angle(tyaw - gyaw)
        if not self.along_path:
            return self.w_h * np.sqrt(
                c.h_wx * (tx - gx) ** 2 + c.h_wy * (ty - gy) ** 2 + c.h_wyaw * dyaw**2
            )
        track = self.track
        if near is None:
            s = track.project(np.column_stack([tx, ty]))
        else:  # a successor's torso moves a few cm: project along the parent's tangent
            s0, x0, y0, ux, uy = near
            s = np.minimum(np.maximum(s0 + (tx - x0) * ux + (ty - y0) * uy, 0.0), track.length)
        rem = track.length - s
        w = self.w_h
        if self.rate_to_go is not None:
            w = w + np.interp(s, track.dense_s, self.rate_to_go)
        return w * np.sqrt(c.h_wx * rem**2 + c.h_wyaw * dyaw**2)


def step_cost_rate(
    c, scatter: ScatterList, track: PathTrack, base: np.ndarray, radius: list[float], dl: float
) -> np.ndarray:
    """The typical step cost per metre of travel at each body-path vertex: a cycle of
    four steps advances dL, and limb i's step there pays about the larger of (a) the
    cheapest successor cost of a step whose desired foothold is its base-state foot at
    that pose: the parabola ``w_x ex^2 + w_y ey^2`` (along and across the heading) plus
    ``w_c`` times the foothold's cost, over the footholds within its successor radius
    (where faces, keep-out bands or blocked ground push the footholds away from where
    the feet should go, what the search pays there), and (b) ``w_c`` times the median
    cost of those footholds plus the parabola's mean over the grid's rounding (costly
    ground all round). A foot with no foothold in reach counts the dearest of the
    others."""
    poses = np.column_stack([track.xy, track.yaw])
    feet = base_state_feet(base, poses)  # (n, 4, 2)
    cs, sn = np.cos(track.yaw), np.sin(track.yaw)
    xy, cost = scatter.xy, scatter.cost
    rounding = (c.w_x + c.w_y) * scatter.granularity**2 / 12.0  # parabola's grid mean
    best = np.full(feet.shape[:2], np.nan)
    for li in range(4):
        near = scatter.tree.query_ball_point(feet[:, li], radius[li])
        counts = np.fromiter((len(n) for n in near), dtype=np.int64, count=len(near))
        if counts.sum() == 0:
            continue
        idx = np.fromiter((j for n in near for j in n), dtype=np.int64, count=counts.sum())
        row = np.repeat(np.arange(len(near)), counts)
        wx, wy = xy[idx, 0] - feet[row, li, 0], xy[idx, 1] - feet[row, li, 1]
        ex, ey = cs[row] * wx + sn[row] * wy, cs[row] * wy - sn[row] * wx
        step = c.w_x * ex * ex + c.w_y * ey * ey + c.w_c * cost[idx]
        has = counts > 0
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])[has]
        cheapest = np.minimum.reduceat(step, starts)
        # ... or the median foothold cost plus the grid's mean rounding, if more: the
        # cheapest step undersells ground where most footholds in reach are costly
        median = np.array([np.median(cost[n]) for n in near if n])
        best[has, li] = np.maximum(cheapest, c.w_c * median + rounding)
    worst = np.nanmax(best) if np.isfinite(best).any() else 0.0
    return np.where(np.isnan(best), worst, best).sum(axis=1) / dl


def expected_step_cost(c, scatter: ScatterList, track: PathTrack) -> float:
    """What a step typically pays: w_c times the median foothold cost within 1 m of the
    body path, plus the parabola's mean over the foothold grid's rounding error
    (granularity^2 / 12 per axis)."""
    near = scatter.tree.query_ball_point(track.xy, 1.0)
    idx = np.unique(np.concatenate([np.asarray(n, dtype=np.int64) for n in near]))
    median_c = float(np.median(scatter.cost[idx])) if len(idx) else 0.0
    g2 = scatter.granularity**2 / 12.0
    return c.w_c * median_c + (c.w_x + c.w_y) * g2
