"""The report's cost map plus a penalty near tall obstacles (an example ``costmap`` plugin).

The report's cost (``ReportCostModel``) only sees the slopes under a foot, so a foothold
right beside a wall costs nothing and the planners hug walls and boxes. This model adds
one feature on top of it:

- **obstacle cells**: cells whose height rises more than ``obstacle_height_m`` above the
  local ground, the lowest known height within ``ground_window_m`` (a box's top and its
  walls; not a ramp, which rises slowly, nor a low platform);
- **penalty**: ``penalty_weight * max(1 - d / penalty_radius_m, 0)`` with ``d`` the
  distance (metres, a Euclidean distance transform) from the cell to the nearest obstacle
  cell: ``penalty_weight`` on the obstacle, fading linearly to 0 at ``penalty_radius_m``.

The cost is ``clip(report cost + penalty, 0, 1)``: still in [0, 1], NaN where the height
is unknown. Every key of ``costmap=report`` is taken as well.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import distance_transform_edt, minimum_filter

from quadnav.errors import ConfigError
from quadnav.maps.grid_map import GridMap
from quadnav.maps.report_cost import ReportCostModel


class ObstaclePenaltyCostModel(ReportCostModel):
    """``ReportCostModel`` + a penalty fading with the distance to tall obstacles.

    ``build`` receives the height and gradient GridMaps and returns the ``cost`` GridMap
    (values in [0, 1], NaN where the height is unknown), as every ``CostModel``; the
    constructor raises ``ConfigError`` naming the key for a bad parameter.
    """

    def __init__(
        self,
        obstacle_height_m: float = 0.15,
        ground_window_m: float = 0.5,
        penalty_radius_m: float = 0.5,
        penalty_weight: float = 0.5,
        **report_params,
    ) -> None:
        super().__init__(**report_params)
        for key, value in (
            ("obstacle_height_m", obstacle_height_m),
            ("ground_window_m", ground_window_m),
            ("penalty_radius_m", penalty_radius_m),
            ("penalty_weight", penalty_weight),
        ):
            try:
                number = float(value)
            except (TypeError, ValueError):
                number = np.nan
            if not (np.isfinite(number) and number > 0):
                raise ConfigError(f"costmap.{key}={value!r}: must be a finite number > 0")
            setattr(self, key, number)

    def obstacle_cells(self, height: GridMap) -> np.ndarray:
        """``(ny, nx)`` bools: cells more than ``obstacle_height_m`` above the local ground."""
        h = np.asarray(height.data, dtype=np.float64)
        known = np.isfinite(h)
        n = max(3, 2 * int(round(self.ground_window_m / height.resolution / 2)) + 1)
        ground = minimum_filter(np.where(known, h, np.inf), size=n, mode="nearest")
        with np.errstate(invalid="ignore"):
            return known & np.isfinite(ground) & (h - ground > self.obstacle_height_m)

    def penalty(self, height: GridMap) -> np.ndarray:
        """``(ny, nx)`` penalty: ``penalty_weight`` on obstacle cells, 0 beyond the radius."""
        obstacle = self.obstacle_cells(height)
        if not obstacle.any():
            return np.zeros(height.shape)
        # distance from every cell to the nearest obstacle cell (0 on them), in metres
        d = distance_transform_edt(~obstacle, sampling=height.resolution)
        return self.penalty_weight * np.clip(1.0 - d / self.penalty_radius_m, 0.0, 1.0)

    def build(self, height: GridMap, gradient: GridMap) -> GridMap:
        cost = super().build(height, gradient)
        # NaN (unknown height) stays NaN: NaN + penalty is NaN, and clip keeps it
        total = np.clip(np.asarray(cost.data) + self.penalty(height), 0.0, 1.0)
        return cost.with_data(total, name="cost")
