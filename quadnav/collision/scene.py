"""What the three collision backends share: the robot's collision objects, a cheap broad
phase, and the rules that turn distances into a CollisionReport.

Every backend sees the same geometry: one object per URDF collision primitive (boxes,
cylinders, spheres, convex hulls of meshes), posed from ``RobotModel.link_matrices``, and
the World's meshes (terrain, then obstacles). The broad phase is numpy:

- self: bounding spheres of the object pairs that may collide (not adjacent, not allowed);
- environment: a conservative height bound of the world on a coarse grid; an object
  whose bounding sphere clears it by more than ``distance_horizon`` cannot be closer.

Only the survivors go to the backend's exact (mesh / primitive) queries, so the answers
stay exact while a walking robot's torso and upper limbs cost one vectorised test.

Rules: a self-collision is a pair penetrating (signed distance < 0). A link is in
environment collision when its signed distance to the world is below ``contact_margin``
(touching counts), except a stance foot, which may sink up to ``stance_tolerance`` into
the ground (a swing foot touching the ground *is* a collision).
"""

from __future__ import annotations

from abc import abstractmethod

import numpy as np
import trimesh

from quadnav.collision.base import CollisionChecker, CollisionReport
from quadnav.errors import ConfigError
from quadnav.robot.model import RobotModel
from quadnav.robot.transforms import matrix_to_quat
from quadnav.robot.urdf import Shape
from quadnav.world.world import World

FINE_CELL = 0.05  # metres: the height bound's cell for check_batch's broad phase
_EPS = 1e-4  # metres: the batched broad phase errs this far toward asking the backend
_CACHE_MOVE = 2e-3  # metres: a planted foot's known distance is reused while it moved less


def cover_spheres(shape: Shape) -> tuple[np.ndarray, np.ndarray]:
    """Spheres whose union holds ``shape``: centres ``(k, 3)`` in the shape frame, radii ``(k,)``.

    A long link's single bounding sphere reaches far past its surface (a shin's hangs
    down to the ground); slices along the longest axis, each in its own sphere, stay close
    to it, so the environment broad phase excludes far more. Spheres are themselves.
    """
    if shape.kind == "sphere":
        return np.zeros((1, 3)), np.array([shape.size[0]])
    if shape.kind == "cylinder":  # along its z axis
        rho, length = float(shape.size[0]), float(shape.size[1])
        k = int(np.clip(np.ceil(length / max(2.0 * rho, 1e-9)), 1, 8))
        z = -0.5 * length + (np.arange(k) + 0.5) * length / k
        centres = np.column_stack([np.zeros(k), np.zeros(k), z])
        return centres, np.full(k, float(np.hypot(rho, 0.5 * length / k)))
    if shape.kind == "box":
        lo, hi = -0.5 * np.asarray(shape.size, dtype=np.float64), 0.5 * np.asarray(shape.size)
    else:  # a convex hull lies in its bounding box
        lo, hi = np.asarray(shape.mesh.bounds[0]), np.asarray(shape.mesh.bounds[1])
    ext = hi - lo
    axis = int(np.argmax(ext))
    second = float(np.sort(ext)[-2])
    k = int(np.clip(np.ceil(ext[axis] / max(second, 1e-9)), 1, 8))
    piece = ext.copy()
    piece[axis] = ext[axis] / k
    centres = np.tile(0.5 * (lo + hi), (k, 1))
    centres[:, axis] = lo[axis] + (np.arange(k) + 0.5) * piece[axis]
    return centres, np.full(k, 0.5 * float(np.linalg.norm(piece)))


class HeightBound:
    """Upper bound of the world's height on a grid: max z of the triangles over each cell."""

    def __init__(self, meshes: list[trimesh.Trimesh], cell: float) -> None:
        tris = np.concatenate([m.triangles for m in meshes]) if meshes else np.zeros((0, 3, 3))
        if len(tris) == 0:
            self.origin, self.cell, self.grid = np.zeros(2), cell, np.full((1, 1), -np.inf)
            return
        lo, hi = tris[:, :, :2].min(axis=1), tris[:, :, :2].max(axis=1)
        self.origin = lo.min(axis=0)
        self.cell = cell
        shape = np.ceil((hi.max(axis=0) - self.origin) / cell).astype(int) + 1
        grid = np.full((shape[1], shape[0]), -np.inf)
        i0 = np.floor((lo - self.origin) / cell).astype(int)
        i1 = np.floor((hi - self.origin) / cell).astype(int)
        zmax = tris[:, :, 2].max(axis=1)
        # most triangles cover one or a few cells; loop over the covered span sizes. The few
        # large ones (a flat ground of two triangles, box faces on a fine grid) are written
        # one by one, so the span loop stays short
        span = i1 - i0
        big = np.any(span > 8, axis=1)
        for t in np.flatnonzero(big):
            cells = grid[i0[t, 1] : i1[t, 1] + 1, i0[t, 0] : i1[t, 0] + 1]
            np.maximum(cells, zmax[t], out=cells)
        small = ~big
        if np.any(small):
            i0s, spans, zs = i0[small], span[small], zmax[small]
            for dx in range(int(spans[:, 0].max()) + 1):
                for dy in range(int(spans[:, 1].max()) + 1):
                    sel = (spans[:, 0] >= dx) & (spans[:, 1] >= dy)
                    np.maximum.at(grid, (i0s[sel, 1] + dy, i0s[sel, 0] + dx), zs[sel])
        self.grid = grid
        self._dilated: dict[int, np.ndarray] = {0: grid}

    def max_near(self, xy: np.ndarray, radius: np.ndarray) -> np.ndarray:
        """Upper bound of the world's height within ``radius`` of points ``xy``, vectorised:
        ``xy (..., n, 2)``, ``radius (n,)`` -> ``(..., n)``.

        The grid max-filtered by ``k = ceil(radius / cell)`` cells, read at the point's cell:
        that window holds every cell the square ``xy ± radius`` touches (a point outside the
        grid reads the nearest edge cell, whose window still holds the square's cells inside
        the grid), so the bound is conservative like ``max_over``.
        """
        xy = np.asarray(xy, dtype=np.float64)
        radius = np.broadcast_to(np.asarray(radius, dtype=np.float64), xy.shape[-2:-1])
        ny, nx = self.grid.shape
        ix = np.clip(np.floor((xy[..., 0] - self.origin[0]) / self.cell).astype(int), 0, nx - 1)
        iy = np.clip(np.floor((xy[..., 1] - self.origin[1]) / self.cell).astype(int), 0, ny - 1)
        ks = np.ceil(radius / self.cell - 1e-12).astype(int)
        out = np.empty(xy.shape[:-1])
        for k in np.unique(ks):
            sel = ks == k
            out[..., sel] = self._dilate(int(k))[iy[..., sel], ix[..., sel]]
        return out

    def _dilate(self, k: int) -> np.ndarray:
        if k not in self._dilated:
            from scipy.ndimage import maximum_filter

            # outside the grid there is no world (-inf), so the edges are not extended
            self._dilated[k] = maximum_filter(
                self.grid, size=2 * k + 1, mode="constant", cval=-np.inf
            )
        return self._dilated[k]

    def max_over(self, xy: np.ndarray, radius: np.ndarray) -> np.ndarray:
        """Upper bound of the world's height over the squares ``xy ± radius`` (n,)."""
        ny, nx = self.grid.shape
        lo = np.clip(
            np.floor((xy - radius[:, None] - self.origin) / self.cell).astype(int),
            0,
            [nx - 1, ny - 1],
        )
        hi = np.clip(
            np.floor((xy + radius[:, None] - self.origin) / self.cell).astype(int),
            0,
            [nx - 1, ny - 1],
        )
        out = np.empty(len(xy))
        for k in range(len(xy)):  # few objects get here: the caller pre-filters by the global max
            out[k] = self.grid[lo[k, 1] : hi[k, 1] + 1, lo[k, 0] : hi[k, 0] + 1].max()
        # outside the grid there is no world: keep the clipped bound (conservative)
        return out


class SceneChecker(CollisionChecker):
    """A CollisionChecker whose backend answers exact per-object queries (see module doc).

    Parameters (all backends): ``stance_tolerance`` (m) how deep a stance foot may be in
    the ground; ``distance_horizon`` (m) how far signed distances are computed (farther
    is reported as +inf); ``height_cell`` (m) the broad phase's grid cell;
    ``contact_margin`` (m) a link nearer the world than this touches it.
    """

    name = "scene"
    wants_quats = False  # _set_poses takes quaternions (check_batch converts them in bulk)

    def __init__(
        self,
        robot: RobotModel,
        world: World,
        stance_tolerance: float = 0.02,
        distance_horizon: float = 0.1,
        height_cell: float = 0.25,
        contact_margin: float = 1e-3,
    ) -> None:
        group = f"collision ({self.name})"
        if not stance_tolerance >= 0:
            raise ConfigError(
                f"{group}: stance_tolerance={stance_tolerance}: must be >= 0 (metres)"
            )
        if not distance_horizon >= 0:
            raise ConfigError(
                f"{group}: distance_horizon={distance_horizon}: must be >= 0 (metres)"
            )
        if not contact_margin >= 0:
            raise ConfigError(f"{group}: contact_margin={contact_margin}: must be >= 0 (metres)")
        if not height_cell > 0:
            raise ConfigError(f"{group}: height_cell={height_cell}: must be > 0 (metres)")
        self.robot, self.world = robot, world
        self.stance_tolerance = float(stance_tolerance)
        self.horizon = max(float(distance_horizon), float(contact_margin))
        self.contact_margin = float(contact_margin)
        self.objects: list[tuple[int, Shape]] = [
            (i, shape) for i, shapes in enumerate(robot.link_shapes()) for shape in shapes
        ]
        self.obj_link = np.array([i for i, _ in self.objects])
        self.obj_local = np.array([s.origin for _, s in self.objects])
        self.obj_radius = np.array([s.bounding_radius for _, s in self.objects])
        # bounding-sphere centres in the object frames (a hull piece's is off its origin)
        self.obj_centre = np.array([[*s.bounding_centre, 1.0] for _, s in self.objects])
        by_link: dict[int, list[int]] = {}
        for k, link in enumerate(self.obj_link):
            by_link.setdefault(int(link), []).append(k)
        pairs = [
            (a, b) for i, j in robot.self_collision_pairs for a in by_link[i] for b in by_link[j]
        ]
        self.obj_pairs = np.array(pairs, dtype=int).reshape(-1, 2)
        self.meshes = world.meshes
        self.height = HeightBound(self.meshes, float(height_cell))
        self.world_top = (
            float(np.max([m.bounds[1, 2] for m in self.meshes])) if self.meshes else -np.inf
        )
        self.mesh_bounds = np.array([m.bounds for m in self.meshes]).reshape(-1, 2, 3)
        self.obj_sphere = np.array([s.kind == "sphere" for _, s in self.objects])
        self.face_normals = [np.asarray(m.face_normals) for m in self.meshes]
        self.foot_links = set(int(i) for i in robot.foot_index)
        self.limb_of_foot = {int(i): k for k, i in enumerate(robot.foot_index)}
        # for check_batch: a finer height bound (the broad phase decides most ticks there),
        # and which limb's foot each object belongs to (-1: not a foot)
        self.fine_height = (
            HeightBound(self.meshes, min(float(height_cell), FINE_CELL))
            if float(height_cell) > FINE_CELL
            else self.height
        )
        self.obj_foot_limb = np.array(
            [self.limb_of_foot.get(int(link), -1) for link in self.obj_link], dtype=int
        )
        covers = [cover_spheres(shape) for _, shape in self.objects]
        self.cover_obj = np.concatenate([np.full(len(r), k) for k, (_, r) in enumerate(covers)])
        self.cover_start = np.cumsum([0] + [len(r) for _, r in covers])[:-1]
        self.cover_local = np.concatenate(
            [np.column_stack([c, np.ones(len(c))]) for c, _ in covers]
        )[:, :, None]
        self.cover_radius = np.concatenate([r for _, r in covers])

    # ----- what a backend implements ----------------------------------------------------

    @abstractmethod
    def _set_poses(
        self, idx: np.ndarray, poses: np.ndarray, quats: np.ndarray | None = None
    ) -> None:
        """Move objects ``idx`` to world transforms ``poses (len(idx), 4, 4)``; ``quats``
        (xyzw, ``(len(idx), 4)``) are their rotations when the caller has them already."""

    @abstractmethod
    def _pair_depths(self, pairs: np.ndarray) -> np.ndarray:
        """Penetration depth (>0) of each object pair ``(m, 2)``; 0 where they do not touch."""

    @abstractmethod
    def _world_distances(self, idx: np.ndarray, meshes: list[np.ndarray]) -> np.ndarray:
        """Signed distance of each object in ``idx`` to the world (negative: penetration);
        +inf beyond ``self.horizon``. ``meshes[n]`` lists the world meshes (indices into
        ``self.meshes``) whose bounds come within the horizon of object ``idx[n]``."""

    def signed_by_normal(
        self, centre: np.ndarray, distance: float, mesh_index: int, face: int, nearest: np.ndarray
    ) -> float:
        """Sign an unsigned point-to-mesh ``distance``: negative when ``centre`` lies behind
        the nearest triangle ``face`` of world mesh ``mesh_index`` (inside / below the ground)."""
        normal = self.face_normals[mesh_index][face]
        return -distance if float(np.dot(centre - nearest, normal)) < 0 else distance

    # ----- the check --------------------------------------------------------------------

    def object_poses(self, torso: np.ndarray, q: np.ndarray) -> np.ndarray:
        return self.robot.link_matrices(torso, q)[self.obj_link] @ self.obj_local

    def check_batch(
        self, torsos: np.ndarray, qs: np.ndarray, stances: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """``check``'s verdicts for ``n`` configurations at once (see ``CollisionChecker``).

        One batched FK poses every object of every tick; a numpy broad phase then settles
        most of them without the backend, conservatively, so the verdicts are ``check``'s:

        - self: the object pairs' bounding spheres overlap (as in ``check``);
        - environment: an object whose cover spheres (``cover_spheres``) all clear the
          world's height bound within their radius (plus the margin) by more than
          ``contact_margin`` cannot touch it (``check`` asks the backend up to
          ``distance_horizon``, for distances this does not report);
        - a stance foot's sphere that is above all world geometry within its radius plus
          the horizon, sunk at most ``stance_tolerance`` into it, is excused for sure
          (no world point above its centre is in the backends' query range, so they sign
          its distance positive and it is at least ``-stance_tolerance``).

        Only ticks with survivors run the backend's exact queries, on the survivors alone.
        """
        torsos = np.asarray(torsos, dtype=np.float64).reshape(-1, 7)
        n = len(torsos)
        stances = np.asarray(stances, dtype=bool).reshape(n, 4)
        self_col = np.zeros(n, dtype=bool)
        env_col = np.zeros(n, dtype=bool)
        if n == 0:
            return self_col, env_col
        mats = self.robot.link_matrices_batch(torsos, qs)
        poses = mats[:, self.obj_link] @ self.obj_local  # (n, n_obj, 4, 4)
        centres = (poses @ self.obj_centre[:, :, None])[..., :3, 0]
        a, b = self.obj_pairs[:, 0], self.obj_pairs[:, 1]
        gap = (
            np.linalg.norm(centres[:, a] - centres[:, b], axis=-1)
            - self.obj_radius[a]
            - self.obj_radius[b]
        )
        self_mask = gap < 0  # (n, n_pairs)
        r = self.obj_radius
        bottom = centres[..., 2] - r
        margin = self.contact_margin
        # environment: each object's cover spheres against the height bound
        cover = (poses[:, self.cover_obj] @ self.cover_local)[..., :3, 0]  # (n, n_cover, 3)
        rc = self.cover_radius
        top = self.fine_height.max_near(cover[..., :2], rc + margin + _EPS)
        near_cover = cover[..., 2] - rc - top <= margin + _EPS
        near = np.logical_or.reduceat(near_cover, self.cover_start, axis=1)  # (n, n_obj)
        # rotations as quaternions, for backends that want them: one vectorised conversion
        quats = matrix_to_quat(poses[..., :3, :3]) if self.wants_quats else None
        foot = self.obj_foot_limb >= 0
        if np.any(foot):
            limb = np.where(foot, self.obj_foot_limb, 0)
            # planted foot spheres (a sphere's distance is what the backends sign exactly)
            planted = stances[:, limb] & foot & self.obj_sphere & (r > self.stance_tolerance)
            wide = self.fine_height.max_near(centres[..., :2], r + self.horizon + _EPS)
            excused = planted & (wide <= bottom + self.stance_tolerance - _EPS)
            near &= ~excused
        else:
            planted = np.zeros_like(near)
        # a planted foot barely moves: its exact distance, once asked, bounds the next ticks'
        # (a distance is 1-Lipschitz in the sphere's centre), so it is asked again only
        # when the centre has moved or the bound no longer proves the foot excused
        known: dict[int, tuple[np.ndarray, float]] = {}
        for i in np.flatnonzero(self_mask.any(axis=1) | near.any(axis=1)):
            objs = np.flatnonzero(near[i])
            if known and len(objs):
                keep = np.ones(len(objs), dtype=bool)
                for n_o, o in enumerate(objs):
                    ref = known.get(int(o)) if planted[i, o] else None
                    if ref is None:
                        continue
                    moved = float(np.linalg.norm(centres[i, o] - ref[0]))
                    if moved <= _CACHE_MOVE and ref[1] - moved >= -self.stance_tolerance + _EPS:
                        keep[n_o] = False
                objs = objs[keep]
            pairs = self.obj_pairs[self_mask[i]]
            if not len(objs) and not len(pairs):
                continue
            report = self._narrow(
                poses[i], centres[i], pairs, objs, stances[i], None if quats is None else quats[i]
            )
            self_col[i], env_col[i] = report.self_collision, report.env_collision
            for o, d in report.extras["object_env_distance"].items():
                if planted[i, o]:
                    known[o] = (centres[i, o].copy(), min(d, self.horizon))
        return self_col, env_col

    def check(self, torso: np.ndarray, q: np.ndarray, stance: np.ndarray) -> CollisionReport:
        stance = np.asarray(stance, dtype=bool).reshape(4)
        poses = self.object_poses(torso, q)
        centres = (poses @ self.obj_centre[:, :, None])[:, :3, 0]
        # self broad phase: bounding spheres
        a, b = self.obj_pairs[:, 0], self.obj_pairs[:, 1]
        gap = (
            np.linalg.norm(centres[a] - centres[b], axis=1)
            - self.obj_radius[a]
            - self.obj_radius[b]
        )
        self_cand = self.obj_pairs[gap < 0]
        # environment broad phase: global top first, then the height grid
        clearance = centres[:, 2] - self.obj_radius - self.world_top
        near = np.flatnonzero(clearance <= self.horizon)
        if len(near):
            local = (
                centres[near, 2]
                - self.obj_radius[near]
                - self.height.max_over(centres[near, :2], self.obj_radius[near])
            )
            near = near[local <= self.horizon]
        return self._narrow(poses, centres, self_cand, near, stance)

    def _narrow(
        self,
        poses: np.ndarray,
        centres: np.ndarray,
        self_cand: np.ndarray,
        near: np.ndarray,
        stance: np.ndarray,
        quats: np.ndarray | None = None,
    ) -> CollisionReport:
        """The backend's exact queries on the broad phase's survivors: object pairs
        ``self_cand (m, 2)`` and objects ``near`` the world, for one configuration
        (``quats``: every object's rotation as a quaternion, if already known)."""
        moved = np.union1d(self_cand.reshape(-1), near)
        if len(moved):
            self._set_poses(moved, poses[moved], None if quats is None else quats[moved])
        self_pairs: set[tuple[str, str]] = set()
        names = self.robot.link_names
        depth_self = self._pair_depths(self_cand) if len(self_cand) else np.zeros(0)
        for (oa, ob), d in zip(self_cand, depth_self, strict=True):
            if d > 0:
                la, lb = sorted((int(self.obj_link[oa]), int(self.obj_link[ob])))
                self_pairs.add((names[la], names[lb]))
        link_dist: dict[int, float] = {}
        obj_dist: dict[int, float] = {}
        if len(near):
            # which meshes' bounding boxes each near object's sphere (plus the horizon) reaches
            reach = (self.obj_radius[near] + self.horizon)[:, None, None]
            c = centres[near][:, None, :]
            hit = np.all(
                (c + reach >= self.mesh_bounds[None, :, 0])
                & (c - reach <= self.mesh_bounds[None, :, 1]),
                axis=-1,
            )
            meshes = [np.flatnonzero(row) for row in hit]
            for o, d in zip(near, self._world_distances(near, meshes), strict=True):
                link = int(self.obj_link[o])
                obj_dist[int(o)] = float(d)
                link_dist[link] = min(link_dist.get(link, np.inf), float(d))
        env_links, min_env = [], np.inf
        for link, d in sorted(link_dist.items()):
            excused = (
                link in self.foot_links
                and stance[self.limb_of_foot[link]]
                and d >= -self.stance_tolerance
            )
            if excused:
                continue
            min_env = min(min_env, d)
            if (
                d < self.contact_margin
            ):  # touching (within the margin) counts: swing feet must clear
                env_links.append(names[link])
        return CollisionReport(
            self_pairs=tuple(sorted(self_pairs)),
            env_links=tuple(env_links),
            min_env_distance=float(min_env),
            extras={
                "link_env_distance": {names[k]: v for k, v in link_dist.items()},
                "self_depth": float(depth_self.max()) if len(depth_self) else 0.0,
                "object_env_distance": obj_dist,  # per queried object index
            },
        )
