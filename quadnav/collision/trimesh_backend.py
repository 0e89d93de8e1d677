"""trimesh backend (``collision=trimesh``): ``trimesh.collision.CollisionManager`` over meshes.

Every primitive becomes a triangle mesh (32-sided cylinders, level-2 icospheres, hulls),
so answers differ from the primitive backends by the tessellation (a millimetre or two).
Each robot object sits in its own manager (BVH built once); pairs are
``in_collision_other``, world queries ``in_collision_other`` / ``min_distance_other``
against one world manager. Mesh-vs-mesh penetration depth is not available: a sphere's
depth is exact (its centre's signed distance minus the radius: FCL signs it inside
closed meshes; under an open terrain sheet the nearest point above gives the sign), other
shapes report ``-1e-9`` when they penetrate ("touching, depth unknown").
"""

from __future__ import annotations

import numpy as np
import trimesh
from trimesh.collision import CollisionManager

from quadnav.collision.scene import SceneChecker
from quadnav.robot.urdf import Shape


def shape_mesh(shape: Shape) -> trimesh.Trimesh:
    """A primitive as a triangle mesh in its own frame."""
    if shape.kind == "box":
        return trimesh.creation.box(extents=shape.size)
    if shape.kind == "cylinder":
        return trimesh.creation.cylinder(radius=shape.size[0], height=shape.size[1], sections=32)
    if shape.kind == "sphere":
        return trimesh.creation.icosphere(subdivisions=2, radius=shape.size[0])
    return shape.mesh


class TrimeshChecker(SceneChecker):
    name = "trimesh"

    def __init__(self, robot, world, **params) -> None:
        super().__init__(robot, world, **params)
        self.managers = []
        for k, (_, shape) in enumerate(self.objects):
            manager = CollisionManager()
            manager.add_object(str(k), shape_mesh(shape))
            self.managers.append(manager)
        self.world_cm = CollisionManager()
        for k, mesh in enumerate(self.meshes):
            self.world_cm.add_object(f"w{k}", mesh)
        self.probe = CollisionManager()  # a point-sized sphere, for centre distances
        self.probe.add_object("p", trimesh.creation.icosphere(subdivisions=0, radius=1e-7))
        self._centre: dict[int, np.ndarray] = {}

    def _set_poses(
        self, idx: np.ndarray, poses: np.ndarray, quats: np.ndarray | None = None
    ) -> None:
        for k, t in zip(idx, poses, strict=True):
            self.managers[k].set_transform(str(k), t)
            self._centre[int(k)] = t[:3, 3]

    def _pair_depths(self, pairs: np.ndarray) -> np.ndarray:
        hits = [self.managers[a].in_collision_other(self.managers[b]) for a, b in pairs]
        return np.where(hits, 1e-9, 0.0)

    def _world_distances(self, idx: np.ndarray, meshes: list[np.ndarray]) -> np.ndarray:
        out = np.full(len(idx), np.inf)
        for n, k in enumerate(idx):
            if not len(meshes[n]):  # no world mesh's bounds within reach (queried as a whole)
                continue
            manager = self.managers[k]
            if self.obj_sphere[k]:
                centre = self._centre[int(k)]
                t = np.eye(4)
                t[:3, 3] = centre
                self.probe.set_transform("p", t)
                dist, names, data = self.probe.min_distance_other(
                    self.world_cm, return_names=True, return_data=True
                )
                wname = names[1] if names[0] == "p" else names[0]
                if dist < 0:  # FCL signed the distance itself (probe inside a closed mesh)
                    d = dist - 1e-7
                else:
                    # an open surface (terrain sheet) gives unsigned distances: the centre is
                    # under it when the nearest surface point is mostly straight above
                    v = centre - np.asarray(data.point(wname))
                    below = v[2] < -0.5 * float(np.linalg.norm(v))
                    d = (-1.0 if below else 1.0) * (dist + 1e-7)
                d -= self.obj_radius[k]
            elif manager.in_collision_other(self.world_cm):
                d = -1e-9
            else:
                d = manager.min_distance_other(self.world_cm)
            out[n] = d if d <= self.horizon else np.inf
        return out
