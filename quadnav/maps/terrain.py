"""TerrainMaps: the four maps one world produces, passed on together."""

from __future__ import annotations

from dataclasses import dataclass

from quadnav.maps.grid_map import GridMap
from quadnav.maps.scatter import ScatterList


@dataclass(frozen=True, eq=False)
class TerrainMaps:
    height: GridMap
    gradient: GridMap  # layers ("x", "y"): dh/dx, dh/dy
    cost: GridMap
    scatter: ScatterList
