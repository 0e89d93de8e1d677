"""The HeightMapper interface (``heightmap`` group): how the height map is sensed."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from quadnav.errors import ConfigError
from quadnav.maps.grid_map import GridMap
from quadnav.world.world import World


class HeightMapper(ABC):
    """Builds the height map of a World.

    ``build`` receives the World (and a ``np.random.Generator`` for mappers that simulate
    sensor noise); returns a ``GridMap`` named ``height`` whose cell centres span
    ``world.region`` at ``self.resolution`` metres per cell, holding the highest terrain
    or obstacle surface above each centre, NaN where nothing was seen. Raises
    ``ConfigError`` for a resolution <= 0 and ``InputError`` for unusable sensor data.
    """

    def __init__(self, resolution: float = 0.02) -> None:
        if not (np.isfinite(resolution) and resolution > 0):
            raise ConfigError(f"heightmap.resolution={resolution}: must be > 0 (metres per cell)")
        self.resolution = float(resolution)

    @abstractmethod
    def build(self, world: World, rng: np.random.Generator | None = None) -> GridMap: ...

    # Extra result columns a mapper measured (map_rmse_m, observed_fraction ...); empty by default.
    def metrics(self) -> dict[str, float]:
        return {}
