"""pybullet backend (``collision=pybullet``): one body per collision primitive in a DIRECT client.

The robot's primitives become pybullet boxes, cylinders, spheres and convex hulls; each
world mesh one static concave triangle mesh. Queries are ``getClosestPoints`` (signed:
negative ``contactDistance`` is penetration) on the pairs the shared broad phase keeps.
"""

from __future__ import annotations

import numpy as np

from quadnav.bullet import connect_direct
from quadnav.bullet import pybullet as pb
from quadnav.collision.scene import SceneChecker
from quadnav.robot.transforms import matrix_to_quat
from quadnav.robot.urdf import Shape


class PybulletChecker(SceneChecker):
    name = "pybullet"
    wants_quats = True

    def __init__(self, robot, world, **params) -> None:
        super().__init__(robot, world, **params)
        self.client = connect_direct()
        cid = self.client
        self.bodies = [
            pb.createMultiBody(
                baseMass=0, baseCollisionShapeIndex=self._shape(s), physicsClientId=cid
            )
            for _, s in self.objects
        ]
        probe = pb.createCollisionShape(pb.GEOM_SPHERE, radius=1e-6, physicsClientId=cid)
        self.probe = pb.createMultiBody(
            baseMass=0, baseCollisionShapeIndex=probe, physicsClientId=cid
        )
        self._centre: dict[int, np.ndarray] = {}
        self.world_bodies = []
        self.world_convex = []  # convex meshes (boxes, platforms) are solids; others surfaces
        for mesh in self.meshes:
            convex = bool(mesh.is_watertight and mesh.is_convex)
            if convex:
                shape = pb.createCollisionShape(
                    pb.GEOM_MESH, vertices=np.asarray(mesh.vertices).tolist(), physicsClientId=cid
                )
            else:
                shape = pb.createCollisionShape(
                    pb.GEOM_MESH,
                    vertices=np.asarray(mesh.vertices).tolist(),
                    indices=np.asarray(mesh.faces).reshape(-1).tolist(),
                    flags=pb.GEOM_FORCE_CONCAVE_TRIMESH,
                    physicsClientId=cid,
                )
            self.world_bodies.append(
                pb.createMultiBody(baseMass=0, baseCollisionShapeIndex=shape, physicsClientId=cid)
            )
            self.world_convex.append(convex)

    def _shape(self, s: Shape) -> int:
        cid = self.client
        if s.kind == "box":
            return pb.createCollisionShape(
                pb.GEOM_BOX, halfExtents=[v / 2 for v in s.size], physicsClientId=cid
            )
        if s.kind == "cylinder":
            return pb.createCollisionShape(
                pb.GEOM_CYLINDER, radius=s.size[0], height=s.size[1], physicsClientId=cid
            )
        if s.kind == "sphere":
            return pb.createCollisionShape(pb.GEOM_SPHERE, radius=s.size[0], physicsClientId=cid)
        return pb.createCollisionShape(
            pb.GEOM_MESH, vertices=np.asarray(s.mesh.vertices).tolist(), physicsClientId=cid
        )

    def _set_poses(
        self, idx: np.ndarray, poses: np.ndarray, quats: np.ndarray | None = None
    ) -> None:
        if quats is None:
            quats = matrix_to_quat(poses[:, :3, :3])
        for k, t, qu in zip(idx, poses, quats, strict=True):
            pb.resetBasePositionAndOrientation(
                self.bodies[k], t[:3, 3], qu, physicsClientId=self.client
            )
            self._centre[int(k)] = t[:3, 3]

    def _closest(self, a: int, b: int, horizon: float) -> float:
        pts = pb.getClosestPoints(a, b, distance=horizon, physicsClientId=self.client)
        return min((p[8] for p in pts), default=np.inf)

    def _pair_depths(self, pairs: np.ndarray) -> np.ndarray:
        d = np.array([self._closest(self.bodies[a], self.bodies[b], 0.0) for a, b in pairs])
        return np.where(d < 0, -d, 0.0)

    def _world_distances(self, idx: np.ndarray, meshes: list[np.ndarray]) -> np.ndarray:
        """Signed distances. Convex world meshes are solids (GJK/EPA depths). Against a
        concave mesh (a surface), a sphere's distance is its centre's distance minus the
        radius, the centre being under the surface when the nearest point is mostly above
        it: so a foot sunk wholly under the terrain is still seen."""
        out = np.empty(len(idx))
        cid = self.client
        for n, k in enumerate(idx):
            if not self.obj_sphere[k]:
                out[n] = min(
                    (
                        self._closest(self.bodies[k], self.world_bodies[m], self.horizon)
                        for m in meshes[n]
                    ),
                    default=np.inf,
                )
                continue
            centre, r = self._centre[int(k)], self.obj_radius[k]
            pb.resetBasePositionAndOrientation(
                self.probe, centre, (0, 0, 0, 1), physicsClientId=cid
            )
            d = np.inf
            for m in meshes[n]:
                w, convex = self.world_bodies[m], self.world_convex[m]
                if convex:
                    d = min(d, self._closest(self.bodies[k], w, self.horizon))
                    continue
                best, below = np.inf, False
                for p in pb.getClosestPoints(
                    self.probe, w, distance=self.horizon + r, physicsClientId=cid
                ):
                    if p[8] < best:
                        v = centre - np.asarray(p[6])
                        best, below = p[8], v[2] < -0.5 * float(np.linalg.norm(v))
                if np.isfinite(best):
                    d = min(d, (-best if below else best) + 1e-6 - r)  # + the probe radius
            out[n] = d if d <= self.horizon else np.inf
        return out

    def close(self) -> None:
        if self.client is not None and pb.isConnected(physicsClientId=self.client):
            pb.disconnect(physicsClientId=self.client)
        self.client = None
