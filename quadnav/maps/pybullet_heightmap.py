"""Height map by ray casting in pybullet (``heightmap=pybullet``).

Every mesh of the world (terrain and obstacles) is loaded into a private DIRECT-mode
client as a static concave triangle mesh (``GEOM_FORCE_CONCAVE_TRIMESH``, mass 0: Bullet
otherwise wraps a mesh in its convex hull), then one ray per cell centre is cast straight
down with ``rayTestBatch``, in chunks of ``MAX_RAY_INTERSECTION_BATCH_SIZE - 1`` (a full
batch loses its last ray). The closest hit of a downward ray from above everything is the
highest surface.
"""

from __future__ import annotations

import numpy as np

from quadnav.bullet import connect_direct
from quadnav.bullet import pybullet as p
from quadnav.maps.grid_map import GridMap
from quadnav.maps.height import HeightMapper
from quadnav.world.world import World


class PybulletHeightMapper(HeightMapper):
    """Receives a World, returns the ``height`` GridMap over its region (NaN where no ray hits)."""

    def __init__(self, resolution: float = 0.02, num_threads: int = 0) -> None:
        super().__init__(resolution)
        self.num_threads = int(num_threads)  # rayTestBatch threads; 0 = all cores

    def build(self, world: World, rng: np.random.Generator | None = None) -> GridMap:
        self.check_region(world.region)  # before anything is allocated
        grid = GridMap.from_region(world.region, self.resolution, name="height")
        gx, gy = grid.mesh_xy()
        x, y = gx.ravel(), gy.ravel()
        meshes = world.meshes
        z_top = max(float(m.bounds[1, 2]) for m in meshes) + 1.0
        z_bottom = min(float(m.bounds[0, 2]) for m in meshes) - 1.0
        froms = np.column_stack([x, y, np.full_like(x, z_top)])
        tos = np.column_stack([x, y, np.full_like(x, z_bottom)])
        z = np.full(x.shape, np.nan)
        cid = connect_direct()
        try:
            for mesh in meshes:
                shape = p.createCollisionShape(
                    p.GEOM_MESH,
                    vertices=np.asarray(mesh.vertices, dtype=np.float64).tolist(),
                    indices=np.asarray(mesh.faces, dtype=np.int64).ravel().tolist(),
                    flags=p.GEOM_FORCE_CONCAVE_TRIMESH,
                    physicsClientId=cid,
                )
                p.createMultiBody(baseMass=0, baseCollisionShapeIndex=shape, physicsClientId=cid)
            # pybullet silently drops the last ray of a batch of exactly MAX_... rays
            batch = p.MAX_RAY_INTERSECTION_BATCH_SIZE - 1
            for i in range(0, len(x), batch):
                chunk_from, chunk_to = froms[i : i + batch], tos[i : i + batch]
                # numpy rows are accepted as sequences; cheaper than .tolist() on big batches
                hits = p.rayTestBatch(
                    chunk_from, chunk_to, numThreads=self.num_threads, physicsClientId=cid
                )
                if len(hits) != len(chunk_from):
                    raise RuntimeError(
                        f"rayTestBatch returned {len(hits)} results for {len(chunk_from)} rays"
                    )
                body, _, fraction, _, _ = zip(*hits, strict=True)
                body_a, fraction_a = np.asarray(body), np.asarray(fraction, dtype=np.float64)
                z[i : i + batch] = np.where(
                    body_a >= 0, z_top - fraction_a * (z_top - z_bottom), np.nan
                )
        finally:
            p.disconnect(physicsClientId=cid)
        return grid.with_data(z.reshape(grid.shape))
