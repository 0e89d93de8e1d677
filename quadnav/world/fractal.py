"""The fractal world (``world=fractal``): seeded fBm rough terrain as a height-field mesh.

Fractional Brownian motion: ``octaves`` layers of smooth value noise (random lattice
values, cubic-spline interpolated), layer k with wavelength ``wavelength / 2**k`` and weight
``roughness**k``. The sum is centred on zero; around the start and goal it is blended down
to z = 0 within ``flatten_radius`` (plus a smooth ``flatten_blend``), so the robot can
stand there; last it is scaled so its largest |z| is ``amplitude``.
The same ``seed`` gives the same world.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import trimesh
from scipy.ndimage import map_coordinates

from quadnav.errors import ConfigError
from quadnav.world.generator import TERRAIN_MARGIN, RegionWorldGenerator, finite_number
from quadnav.world.primitives import height_field
from quadnav.world.world import Pose2, Region


class FractalWorld(RegionWorldGenerator):
    def __init__(
        self,
        name: str,
        region: Sequence[float],
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        seed: int = 0,
        amplitude: float = 0.1,
        roughness: float = 0.5,
        wavelength: float = 2.0,
        octaves: int = 4,
        spacing: float = 0.05,
        flatten_radius: float = 1.0,
        flatten_blend: float = 0.5,
    ) -> None:
        super().__init__(name, region, start, goal, seed)
        self.amplitude = finite_number(amplitude, "world.amplitude")
        self.roughness = finite_number(roughness, "world.roughness")
        self.wavelength = finite_number(wavelength, "world.wavelength")
        self.spacing = finite_number(spacing, "world.spacing")
        self.flatten_radius = finite_number(flatten_radius, "world.flatten_radius")
        self.flatten_blend = finite_number(flatten_blend, "world.flatten_blend")
        if self.amplitude < 0:
            raise ConfigError(f"world.amplitude={amplitude}: must be >= 0 (metres)")
        if not 0 < self.roughness <= 1:
            raise ConfigError(
                f"world.roughness={roughness}: must be in (0, 1] "
                "(the weight ratio of successive octaves)"
            )
        if self.wavelength <= 0:
            raise ConfigError(f"world.wavelength={wavelength}: must be > 0 (metres)")
        if self.spacing <= 0:
            raise ConfigError(
                f"world.spacing={spacing}: must be > 0 (metres between mesh vertices)"
            )
        if self.flatten_radius < 0 or self.flatten_blend < 0:
            raise ConfigError(
                f"world.flatten_radius={flatten_radius}, world.flatten_blend={flatten_blend}: "
                "must be >= 0 (metres)"
            )
        if isinstance(octaves, bool) or not isinstance(octaves, int) or not 1 <= octaves <= 12:
            raise ConfigError(f"world.octaves={octaves!r}: must be an integer in [1, 12]")
        self.octaves = octaves

    def heights(self, xs: np.ndarray, ys: np.ndarray, start: Pose2, goal: Pose2) -> np.ndarray:
        """z[iy, ix] of the surface at the grid (xs[ix], ys[iy])."""
        rng = np.random.default_rng(self.seed)
        gx, gy = np.meshgrid(xs, ys)
        z = np.zeros_like(gx)
        for k in range(self.octaves):
            wl = self.wavelength / 2**k
            # lattice cells of size wl covering the grid, two spare on each side for the spline
            nx = int(np.ceil((xs[-1] - xs[0]) / wl)) + 5
            ny = int(np.ceil((ys[-1] - ys[0]) / wl)) + 5
            lattice = rng.uniform(-1.0, 1.0, size=(ny, nx))
            coords = [(gy - ys[0]) / wl + 2.0, (gx - xs[0]) / wl + 2.0]
            z += self.roughness**k * map_coordinates(lattice, coords, order=3, mode="nearest")
        z -= z.mean()
        if self.flatten_radius > 0 or self.flatten_blend > 0:
            z *= np.minimum(self._flatten(gx, gy, start), self._flatten(gx, gy, goal))
        peak = np.abs(z).max()
        if peak > 0:  # scaled last, so the amplitude is the terrain's largest |z| as built
            z *= self.amplitude / peak
        return z

    def _flatten(self, gx: np.ndarray, gy: np.ndarray, pose: Pose2) -> np.ndarray:
        """0 within flatten_radius of the pose, 1 beyond radius + blend, smoothstep between."""
        d = np.hypot(gx - pose[0], gy - pose[1])
        t = np.clip((d - self.flatten_radius) / max(self.flatten_blend, 1e-9), 0.0, 1.0)
        return t * t * (3.0 - 2.0 * t)

    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        start, goal = self._poses(region)
        xmin, ymin, xmax, ymax = region
        m = TERRAIN_MARGIN
        xs = np.linspace(xmin - m, xmax + m, int(np.ceil((xmax - xmin + 2 * m) / self.spacing)) + 1)
        ys = np.linspace(ymin - m, ymax + m, int(np.ceil((ymax - ymin + 2 * m) / self.spacing)) + 1)
        return [height_field(xs, ys, self.heights(xs, ys, start, goal))]
