"""The CostModel interface (``costmap`` group): the foothold cost map."""

from __future__ import annotations

from abc import ABC, abstractmethod

from quadnav.maps.grid_map import GridMap


class CostModel(ABC):
    """Turns the height and gradient maps into a foothold cost map.

    Receives the ``height`` GridMap and the ``gradient`` GridMap (layers ``x``, ``y``);
    returns a GridMap named ``cost`` on the same grid, values in [0, 1] (0 = ideal
    foothold), NaN where the height is unknown. Raises ``ConfigError`` (constructor) for
    bad parameters and ``ValueError`` for a gradient map not on the height map's grid.
    """

    @abstractmethod
    def build(self, height: GridMap, gradient: GridMap) -> GridMap: ...
