"""A World's meshes as static geoms in a MuJoCo model (``sim=mujoco``).

MuJoCo collides a mesh geom as its convex hull, so a terrain mesh (an open surface: a
ground quad, a ramp, a fractal's 48,000 triangles) cannot go in as it is: its hull would
fill every valley. The choice here:

- **terrain as one height field** (``hfield``), sampled by casting rays straight down onto
  the terrain meshes on a grid of ``resolution`` metres; where every sample is at one height,
  a plane instead (exact, and one contact per foot where a height field makes several).
  MuJoCo collides a height field exactly (as the prisms under its grid's triangles), in one
  geom, with a broad phase that only looks at the cells under a link; the built-in terrains
  are height fields anyway (planes, a ramp, a fractal grid), so the only error is at a crease
  between samples, where the surface is cut across one cell. Decomposing the terrain into
  convex pieces instead (a prism under every triangle) is exact but makes the fractal 48,000
  geoms;
- **convex obstacles as mesh geoms**, one each (boxes, platforms, terraces, tilted cinder
  blocks: every built-in obstacle is convex, so its hull is itself, vertical faces and
  all);
- a **non-convex obstacle** (a ``world=mesh`` scene, say) is sampled into the height field
  with the terrain: its top surface is kept, an overhang is filled in below.

Every world geom gets ``contype=1, conaffinity=2``; the robot's geoms get the opposite, so the
robot collides with the world and not with itself (as in the pybullet replay, which loads the
URDF without self-collision) and the world's geoms do not collide with each other.
"""

from __future__ import annotations

import mujoco
import numpy as np
import trimesh

from quadnav.world.world import World

WORLD_CONTYPE, WORLD_CONAFFINITY = 1, 2  # the robot's geoms: contype 2, conaffinity 1


def height_samples(
    meshes: list[trimesh.Trimesh], resolution: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The top surface of ``meshes`` on a grid: ``xs`` (ncol,), ``ys`` (nrow,), ``z`` (nrow, ncol).

    The grid covers the meshes' (x, y) bounds with a spacing of at most ``resolution``;
    a grid point that no mesh lies under gets the lowest sampled height.
    """
    mesh = meshes[0] if len(meshes) == 1 else trimesh.util.concatenate(meshes)
    (xmin, ymin, zmin), (xmax, ymax, zmax) = mesh.bounds
    xs = np.linspace(xmin, xmax, max(2, int(np.ceil((xmax - xmin) / resolution - 1e-9)) + 1))
    ys = np.linspace(ymin, ymax, max(2, int(np.ceil((ymax - ymin) / resolution - 1e-9)) + 1))
    gx, gy = np.meshgrid(xs, ys)
    # rays start a hair inside the bounds, so the outline's own edges are hit, not missed
    inset_x = np.clip(gx.ravel(), xmin + 1e-7, xmax - 1e-7)
    inset_y = np.clip(gy.ravel(), ymin + 1e-7, ymax - 1e-7)
    origins = np.column_stack([inset_x, inset_y, np.full(gx.size, zmax + 1.0)])
    directions = np.tile([0.0, 0.0, -1.0], (gx.size, 1))
    locations, index_ray, _ = mesh.ray.intersects_location(origins, directions, multiple_hits=False)
    z = np.full(gx.size, np.nan)
    z[index_ray] = locations[:, 2]
    if np.all(np.isnan(z)):
        z[:] = zmin
    z[np.isnan(z)] = np.nanmin(z)
    return xs, ys, z.reshape(gx.shape)


def add_world(
    spec,
    world: World,
    resolution: float = 0.02,
    base_m: float = 0.5,
    friction: tuple[float, float, float] = (1.0, 0.0, 0.0),
) -> dict[str, int]:
    """Add ``world``'s terrain (one height field) and obstacles (mesh geoms) to ``spec``.

    ``spec`` is a ``mujoco.MjSpec``; ``base_m`` is the height field's solid depth below its
    lowest point; ``friction`` the geoms' (sliding, torsional, rolling) friction. Returns the
    number of geoms by kind (``plane`` or ``hfield``, ``mesh``) for the record.
    """
    convex = {name: m for name, m in world.obstacles.items() if _is_convex(m)}
    ground = [*world.terrain, *(m for name, m in world.obstacles.items() if name not in convex)]
    xs, ys, z = height_samples(ground, resolution)
    z0, relief = float(z.min()), float(z.max() - z.min())
    common = {
        "contype": WORLD_CONTYPE,
        "conaffinity": WORLD_CONAFFINITY,
        "friction": list(friction),
    }
    centre = [(xs[0] + xs[-1]) / 2, (ys[0] + ys[-1]) / 2, z0]
    if relief <= 1e-9:  # level ground: a plane is exact and touches a foot at one point
        spec.worldbody.add_geom(
            name="terrain", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 1], pos=centre, **common
        )
    else:
        spec.add_hfield(
            name="terrain",
            size=[(xs[-1] - xs[0]) / 2, (ys[-1] - ys[0]) / 2, relief, base_m],
            nrow=len(ys),
            ncol=len(xs),
            userdata=((z - z0) / relief).ravel().tolist(),
        )
        spec.worldbody.add_geom(
            name="terrain",
            type=mujoco.mjtGeom.mjGEOM_HFIELD,
            hfieldname="terrain",
            pos=centre,
            **common,
        )
    for i, (name, mesh) in enumerate(convex.items()):
        mesh_name = f"obstacle_{i}"
        spec.add_mesh(
            name=mesh_name,
            uservert=np.asarray(mesh.vertices, dtype=np.float64).ravel().tolist(),
            userface=np.asarray(mesh.faces, dtype=np.int32).ravel().tolist(),
        )
        spec.worldbody.add_geom(
            name=f"obstacle/{name}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh_name, **common
        )
    return {"plane" if relief <= 1e-9 else "hfield": 1, "mesh": len(convex)}


def _is_convex(mesh: trimesh.Trimesh) -> bool:
    """Closed and convex: MuJoCo's hull of it is the mesh itself."""
    return bool(mesh.is_watertight and mesh.is_convex and mesh.volume > 0)
