"""TerrainMaps: the four maps one world produces, passed on together."""

from __future__ import annotations

from dataclasses import dataclass

from quadnav.maps.cost import CostModel
from quadnav.maps.gradient import gradient_map
from quadnav.maps.grid_map import GridMap
from quadnav.maps.scatter import ScatterList, build_scatter


@dataclass(frozen=True, eq=False)
class TerrainMaps:
    height: GridMap
    gradient: GridMap  # layers ("x", "y"): dh/dx, dh/dy
    cost: GridMap
    scatter: ScatterList


def terrain_maps(
    height: GridMap, cost_model: CostModel, granularity: float = 0.1, max_cost: float = 0.9
) -> TerrainMaps:
    """The maps that follow from a height map: gradient, foothold cost, scatter list.

    The one place the chain is written; the runner and the tests both call it.
    """
    gradient = gradient_map(height)
    cost = cost_model.build(height, gradient)
    return TerrainMaps(height, gradient, cost, build_scatter(height, cost, granularity, max_cost))
