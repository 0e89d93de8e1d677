"""FCL backend (``collision=fcl``): python-fcl primitives for the robot, BVH meshes for the world.

Robot objects are fcl Box / Cylinder / Sphere / Convex (mesh hulls), so self and swing
distances are exact GJK/EPA answers; world meshes are BVH models built once. Penetration
depth comes from contacts, positive distances from ``fcl.distance``.
"""

from __future__ import annotations

import fcl
import numpy as np

from quadnav.collision.scene import SceneChecker
from quadnav.robot.urdf import Shape


def fcl_geometry(shape: Shape):
    if shape.kind == "box":
        return fcl.Box(*shape.size)
    if shape.kind == "cylinder":
        return fcl.Cylinder(shape.size[0], shape.size[1])
    if shape.kind == "sphere":
        return fcl.Sphere(shape.size[0])
    mesh = shape.mesh
    faces = np.column_stack([np.full(len(mesh.faces), 3), mesh.faces]).reshape(-1)
    return fcl.Convex(
        np.asarray(mesh.vertices, dtype=np.float64), len(mesh.faces), faces.astype(np.int32)
    )


def fcl_mesh(mesh) -> fcl.BVHModel:
    model = fcl.BVHModel()
    model.beginModel(len(mesh.vertices), len(mesh.faces))
    model.addSubModel(
        np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces, dtype=np.int32)
    )
    model.endModel()
    return model


class FclChecker(SceneChecker):
    name = "fcl"

    def __init__(self, robot, world, **params) -> None:
        super().__init__(robot, world, **params)
        self.objs = [
            fcl.CollisionObject(fcl_geometry(shape), fcl.Transform()) for _, shape in self.objects
        ]
        self.world_objs = [fcl.CollisionObject(fcl_mesh(m), fcl.Transform()) for m in self.meshes]
        self._creq = fcl.CollisionRequest(num_max_contacts=8, enable_contact=True)
        self._dreq = fcl.DistanceRequest()
        self._preq = fcl.DistanceRequest(enable_nearest_points=True)
        self._probe = fcl.CollisionObject(
            fcl.Sphere(1e-7), fcl.Transform()
        )  # a point, for centre distances

    def _set_poses(
        self, idx: np.ndarray, poses: np.ndarray, quats: np.ndarray | None = None
    ) -> None:
        for k, t in zip(idx, poses, strict=True):
            self.objs[k].setTransform(fcl.Transform(t[:3, :3], t[:3, 3]))

    def _depth(self, o1, o2) -> float:
        res = fcl.CollisionResult()
        if not fcl.collide(o1, o2, self._creq, res):
            return 0.0
        return max([c.penetration_depth for c in res.contacts] + [1e-9])

    def _pair_depths(self, pairs: np.ndarray) -> np.ndarray:
        return np.array([self._depth(self.objs[a], self.objs[b]) for a, b in pairs])

    def _world_distances(self, idx: np.ndarray, meshes: list[np.ndarray]) -> np.ndarray:
        """Exact signed distances for spheres (the centre's distance to the nearest triangle,
        signed by its normal, minus the radius); for other shapes exact when apart and
        ``-1e-9`` ("touching, depth unknown") when penetrating, because FCL's
        primitive-vs-BVH penetration depths are unreliable."""
        out = np.full(len(idx), np.inf)
        for n, k in enumerate(idx):
            obj = self.objs[k]
            if self.obj_sphere[k]:
                centre = obj.getTranslation()
                self._probe.setTranslation(centre)
                d = np.inf
                for m in meshes[n]:
                    w = self.world_objs[m]
                    res = fcl.DistanceResult()
                    # mesh first: python-fcl reports b1 / nearest_points[0] for it (world frame,
                    # the world objects sit at the identity)
                    dist = (
                        fcl.distance(w, self._probe, self._preq, res) + 1e-7
                    )  # + the probe's radius
                    d = min(
                        d,
                        self.signed_by_normal(
                            centre, dist, m, res.b1, np.asarray(res.nearest_points[0])
                        ),
                    )
                d -= self.obj_radius[k]
            elif any(self._depth(obj, self.world_objs[m]) > 0 for m in meshes[n]):
                d = -1e-9
            else:
                worlds = [self.world_objs[m] for m in meshes[n]]
                d = min(
                    (fcl.distance(obj, w, self._dreq, fcl.DistanceResult()) for w in worlds),
                    default=np.inf,
                )
            out[n] = d if d <= self.horizon else np.inf
        return out
