"""A World's meshes as static bodies in a pybullet client (depth camera, physics replay).

Meshes are written to temporary OBJ files and loaded by file name: pybullet caps the size
of meshes passed as vertex lists, and a fractal terrain has hundreds of thousands of
triangles. Terrain is loaded as a concave triangle mesh (``GEOM_FORCE_CONCAVE_TRIMESH``),
so the robot stands on the actual surface and not on its convex hull.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import trimesh

from quadnav.bullet import pybullet as p
from quadnav.world.world import World


def load_mesh(
    client: int, mesh: trimesh.Trimesh, path: Path, lateral_friction: float | None = None
) -> int:
    """Add ``mesh`` as a static body with collision and visual shapes; return its body id."""
    mesh.export(path)
    col = p.createCollisionShape(
        p.GEOM_MESH, fileName=str(path), flags=p.GEOM_FORCE_CONCAVE_TRIMESH, physicsClientId=client
    )
    vis = p.createVisualShape(p.GEOM_MESH, fileName=str(path), physicsClientId=client)
    body = p.createMultiBody(
        baseMass=0.0, baseCollisionShapeIndex=col, baseVisualShapeIndex=vis, physicsClientId=client
    )
    if lateral_friction is not None:
        p.changeDynamics(body, -1, lateralFriction=float(lateral_friction), physicsClientId=client)
    return body


def load_world(client: int, world: World, lateral_friction: float | None = None) -> list[int]:
    """Add every terrain and obstacle mesh of ``world``; return the body ids (terrain first)."""
    bodies = []
    with tempfile.TemporaryDirectory(prefix="quadnav_pb_") as tmp:
        for i, mesh in enumerate(world.meshes):
            bodies.append(load_mesh(client, mesh, Path(tmp) / f"mesh_{i}.obj", lateral_friction))
    return bodies
