"""The fractal world (``world=fractal``): seeded fBm rough terrain as a height-field mesh.

Fractional Brownian motion: ``octaves`` layers of smooth value noise (random lattice
values, cubic-spline interpolated), layer k with wavelength ``wavelength / 2**k`` and weight
``roughness**k``. The sum is centred on zero; around the start and goal it is blended down
to a flat pad within ``flatten_radius`` (plus a smooth ``flatten_blend``), so the robot can
stand there. The pad lies at ``pad_height`` (before scaling), or with ``pad_height=null``
at the noise's own mean around the pose, so it sits in the terrain instead of on a plinth or
in a pit. Last the terrain is scaled by exactly one of:

- ``median_slope_deg``: the median slope, atan(|grad z|) over the mesh's vertex grid inside
  the region and outside the pads (radius + blend), becomes this many degrees. A scale of
  the slopes, which are what a walking robot meets, is the same for every seed; a scale of
  the heights is not (the largest |z| of a few long waves varies much from seed to seed);
- ``amplitude``: the largest |z| of the terrain as built becomes this many metres.

The same ``seed`` gives the same world. The defaults (``conf/world/fractal.yaml``) are the
report's kind of terrain: about 1 m of relief, median slope 14.5 deg, 95th percentile
25-30 deg. The gentle terrain of earlier versions is ``median_slope_deg=null
amplitude=0.1 wavelength=2.0 octaves=4 pad_height=0.0 flatten_blend=0.5`` on the old
region (see worlds/README.md).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import trimesh
from scipy.ndimage import map_coordinates

from quadnav.errors import ConfigError
from quadnav.validate import grid_cells, integer, number, positive
from quadnav.world.generator import TERRAIN_MARGIN, RegionWorldGenerator
from quadnav.world.primitives import height_field
from quadnav.world.world import Pose2, Region

# the largest height-field mesh a config may ask for (10 x 6 m at the default 0.05 m: 29k)
MAX_VERTICES = 5_000_000


class FractalWorld(RegionWorldGenerator):
    def __init__(
        self,
        name: str,
        region: Sequence[float],
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        seed: int = 0,
        median_slope_deg: float | None = 14.5,
        amplitude: float | None = None,
        roughness: float = 0.5,
        wavelength: float = 4.0,
        octaves: int = 5,
        spacing: float = 0.05,
        flatten_radius: float = 1.0,
        flatten_blend: float = 1.0,
        pad_height: float | None = None,
        random_poses: Mapping[str, Any] | None = None,
    ) -> None:
        super().__init__(name, region, start, goal, seed, random_poses)
        if (median_slope_deg is None) == (amplitude is None):
            raise ConfigError(
                f"world.median_slope_deg={median_slope_deg}, world.amplitude={amplitude}: "
                "give exactly one of them (the terrain's scale), the other null"
            )
        w = "world."
        self.median_slope_deg = (
            None
            if median_slope_deg is None
            else number(median_slope_deg, w + "median_slope_deg", ge=0, lt=90, unit="degrees")
        )
        self.amplitude = (
            None if amplitude is None else number(amplitude, w + "amplitude", ge=0, unit="metres")
        )
        self.roughness = number(
            roughness, w + "roughness", gt=0, le=1, unit="the weight ratio of successive octaves"
        )
        self.wavelength = positive(wavelength, w + "wavelength", "metres")
        self.spacing = positive(spacing, w + "spacing", "metres between mesh vertices")
        self.flatten_radius = number(flatten_radius, w + "flatten_radius", ge=0, unit="metres")
        self.flatten_blend = number(flatten_blend, w + "flatten_blend", ge=0, unit="metres")
        self.pad_height = None if pad_height is None else number(pad_height, w + "pad_height")
        self.octaves = integer(octaves, w + "octaves", ge=1, le=12)
        if self.region is not None:  # the mesh's vertex grid, refused before it is allocated
            xmin, ymin, xmax, ymax = self.region
            extent = (xmax - xmin + 2 * TERRAIN_MARGIN, ymax - ymin + 2 * TERRAIN_MARGIN)
            grid_cells(extent, self.spacing, w + "spacing", MAX_VERTICES, "the terrain mesh")

    @property
    def pad_radius(self) -> float:
        """Distance from the start and goal within which the pads shape the terrain (m)."""
        return self.flatten_radius + self.flatten_blend

    def walked_mask(
        self, gx: np.ndarray, gy: np.ndarray, region: Region, start: Pose2, goal: Pose2
    ) -> np.ndarray:
        """The points (gx, gy) inside ``region`` and outside both pads (radius + blend)."""
        xmin, ymin, xmax, ymax = region
        inside = (gx >= xmin) & (gx <= xmax) & (gy >= ymin) & (gy <= ymax)
        for pose in (start, goal):
            inside &= np.hypot(gx - pose[0], gy - pose[1]) > self.pad_radius
        return inside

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
            if self.pad_height is not None:  # both pads at one level
                keep = np.minimum(self._flatten(gx, gy, start), self._flatten(gx, gy, goal))
                z = self.pad_height + keep * (z - self.pad_height)
            else:  # each pad at the noise's mean around it
                for pose in (start, goal):
                    near = np.hypot(gx - pose[0], gy - pose[1]) <= self.pad_radius
                    level = float(z[near].mean()) if near.any() else 0.0
                    z = level + self._flatten(gx, gy, pose) * (z - level)
        if self.median_slope_deg is not None:
            dzy, dzx = np.gradient(z, ys, xs)
            walked = self.walked_mask(gx, gy, self._region(), start, goal)
            median = float(np.median(np.hypot(dzx, dzy)[walked])) if walked.any() else 0.0
            if median > 0:  # scaled last, so the median slope is the terrain's as built
                z *= np.tan(np.radians(self.median_slope_deg)) / median
        else:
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
