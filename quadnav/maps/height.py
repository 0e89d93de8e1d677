"""The HeightMapper interface (``heightmap`` group): how the height map is sensed."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from quadnav.maps.grid_map import GridMap
from quadnav.validate import grid_cells, positive
from quadnav.world.world import World


class HeightMapper(ABC):
    """Builds the height map of a World.

    ``build`` receives the World (and a ``np.random.Generator`` for mappers that simulate
    sensor noise); returns a ``GridMap`` named ``height`` whose cell centres span
    ``world.region`` at ``self.resolution`` metres per cell, holding the highest terrain
    or obstacle surface above each centre, NaN where nothing was seen. Raises
    ``ConfigError`` for a resolution <= 0 and ``InputError`` for unusable sensor data.
    """

    # the largest map a run may ask for (a 10 x 6 m region at 0.02 m is 150,801 cells): the
    # maps that follow take about 100 bytes per cell, so this is about 2 GiB
    MAX_CELLS = 20_000_000

    def __init__(self, resolution: float = 0.02) -> None:
        self.resolution = positive(resolution, "heightmap.resolution", "metres per cell")

    def check_region(self, region: tuple[float, float, float, float]) -> int:
        """The map's cell count over ``region``; ConfigError naming ``heightmap.resolution``
        (with the size it would need) when it is too large to allocate."""
        xmin, ymin, xmax, ymax = region
        return grid_cells(
            (xmax - xmin, ymax - ymin), self.resolution, "heightmap.resolution", self.MAX_CELLS
        )

    @abstractmethod
    def build(self, world: World, rng: np.random.Generator | None = None) -> GridMap: ...

    # Extra result columns a mapper measured (map_rmse_m, observed_fraction ...); empty by default.
    def metrics(self) -> dict[str, float]:
        return {}
