"""Height map by embree ray casting in trimesh (``heightmap=trimesh``, report 2.1 ``height_at_xy``).

One ray straight down from above every mesh at every cell centre, against all of the
world's meshes (terrain and obstacles, concatenated into one scene), keeping the first hit,
which for a downward ray from above everything is the highest surface. Embree returns the
hit triangle; the height is that triangle's plane evaluated at the cell centre in float64,
so the map is exact to double precision, not embree's single precision.
"""

from __future__ import annotations

import numpy as np
import trimesh

from quadnav.errors import ConfigError
from quadnav.maps.grid_map import GridMap
from quadnav.maps.height import HeightMapper
from quadnav.world.world import World


def _embree_intersector(mesh: trimesh.Trimesh):
    """trimesh's embree-backed intersector; ConfigError if embreex is not installed."""
    try:
        from trimesh.ray import ray_pyembree
    except ImportError as exc:  # pragma: no cover - embreex is a dependency
        raise ConfigError(f"heightmap=trimesh needs embree (pip install embreex): {exc}") from exc
    return ray_pyembree.RayMeshIntersector(mesh)


def face_planes(mesh: trimesh.Trimesh) -> np.ndarray:
    """Per face (c0, cx, cy) with z = c0 + cx * x + cy * y on its plane; NaN for vertical faces."""
    v0 = mesh.triangles[:, 0, :]
    n = mesh.face_normals
    with np.errstate(divide="ignore", invalid="ignore"):
        cx, cy = -n[:, 0] / n[:, 2], -n[:, 1] / n[:, 2]
        c0 = v0[:, 2] - cx * v0[:, 0] - cy * v0[:, 1]
    planes = np.column_stack([c0, cx, cy])
    planes[np.abs(n[:, 2]) < 1e-9] = np.nan
    return planes


def plane_heights(
    mesh: trimesh.Trimesh, faces: np.ndarray, x: np.ndarray, y: np.ndarray
) -> np.ndarray:
    """z where the vertical line at (x, y) meets the plane of each face ``faces[i]``.

    Computed per face once, then looked up per ray (a hit list is as long as the map).
    A vertical face can only be grazed; its top is what a foot would meet there.
    """
    planes = face_planes(mesh)
    top = mesh.triangles[:, :, 2].max(axis=1)
    c = planes[faces]
    z = c[:, 0] + c[:, 1] * x + c[:, 2] * y
    return np.where(np.isnan(c[:, 0]), top[faces], z)


class TrimeshHeightMapper(HeightMapper):
    """Receives a World, returns the ``height`` GridMap over its region (NaN where no ray hits)."""

    def __init__(self, resolution: float = 0.02) -> None:
        super().__init__(resolution)
        self.backend = ""

    def build(self, world: World, rng: np.random.Generator | None = None) -> GridMap:
        self.check_region(world.region)  # before anything is allocated
        grid = GridMap.from_region(world.region, self.resolution, name="height")
        mesh = world.combined_mesh()
        intersector = _embree_intersector(mesh)
        self.backend = type(intersector).__module__  # trimesh.ray.ray_pyembree
        gx, gy = grid.mesh_xy()
        x, y = gx.ravel(), gy.ravel()
        z_top = float(mesh.bounds[1, 2]) + 1.0
        origins = np.column_stack([x, y, np.full_like(x, z_top)])
        directions = np.broadcast_to(np.array([0.0, 0.0, -1.0]), origins.shape)
        faces = np.asarray(intersector.intersects_first(origins, directions), dtype=np.int64)
        z = np.full(x.shape, np.nan)
        hit = faces >= 0
        z[hit] = plane_heights(mesh, faces[hit], x[hit], y[hit])
        return grid.with_data(z.reshape(grid.shape))
