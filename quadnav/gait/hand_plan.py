"""Footstep plans made by hand: a straight crawl, for tests, benchmarks and examples.

They let the gait run without the step planner: every foot steps ``step`` metres along the
heading in the report's order, its landing height read from the height map.
"""

from __future__ import annotations

import math

import numpy as np

from quadnav.maps.grid_map import GridMap
from quadnav.planning.steps.base import FootstepPlan


def straight_crawl(
    height: GridMap,
    base_state: np.ndarray,
    start: tuple[float, float, float],
    length: float,
    step: float = 0.175,
    order: tuple[int, ...] = (3, 2, 4, 1),
) -> FootstepPlan:
    """Feet start at the base state around ``start`` (x, y, yaw); each cycle of ``order`` moves
    every foot ``step`` forward until the torso has advanced ``length`` metres."""
    x, y, yaw = start
    c, s = math.cos(yaw), math.sin(yaw)
    rot = np.array([[c, -s], [s, c]])
    xy = np.array([x, y]) + np.asarray(base_state) @ rot.T
    ahead = step * np.array([c, s])
    n_cycles = max(1, math.ceil(length / step - 1e-9))
    legs = np.tile(np.asarray(order), n_cycles)
    stances_xy = np.empty((len(legs), 4, 2))
    current = xy.copy()
    for k, leg in enumerate(legs):
        current[leg - 1] += ahead
        stances_xy[k] = current

    def with_height(p: np.ndarray) -> np.ndarray:
        return np.concatenate([p, height.value_at(p[..., 0], p[..., 1])[..., None]], axis=-1)

    return FootstepPlan(
        initial=with_height(xy),
        legs=legs,
        stances=with_height(stances_xy),
        indices=np.full((len(legs) + 1, 4), -1),
        cost=0.0,
        expansions=0,
        search_s=0.0,
    )
