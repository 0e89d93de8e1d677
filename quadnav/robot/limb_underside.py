"""The underside of each limb in stance: what a planted leg needs free above the ground.

A stance foot stands on its foothold, but its shin, knee and ankle stand in the air beside
it, leaning out towards the knee. Beside a box or a block face the foothold can be clear
while the shin is not: on the obstacle and blocks worlds every environment collision of a
walk was a stance shin against a face (``limb3_shin`` 2 cm into a box 0.15 m from its
foot). So the step planner also asks, of each foothold it considers, whether the terrain
around it stays below the limb that will stand there.

What it asks against is sampled once per robot. The torso stands at its nominal pose over
flat ground; each limb's foot is put, by IK, at its base-state position and at offsets
from it that cover where the foot sits relative to the torso while it is planted (the
torso moves past a planted foot by about a step length, and sideways into each support
triangle). The limb's collision shapes, its foot excepted, are covered with surface points
``spacing`` apart; only the lowest point over each ``spacing`` square of the ground is
kept, over all the sampled postures. The result, per limb, is a small height field in the
torso's heading frame, relative to the point under the foot: the terrain near a foothold
must stay below it. A heading turn leaves heights unchanged, so one field serves every yaw.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import trimesh

if TYPE_CHECKING:
    from quadnav.robot.model import RobotModel
    from quadnav.robot.urdf import Shape

SPACING = 0.02  # metres between surface points, and the ground squares they are kept per
# where a planted foot sits relative to its base-state position during its stance, as
# fractions of the step length (along the heading) and of the step length (across it)
ALONG = (-0.75, 0.0, 0.75)
ACROSS = (-0.5, 0.0, 0.5)
# the underside is kept up to this fraction of the nominal torso height above the foot's
# ground: higher up (robosimian's thigh at 0.44 m) a limb rides with the torso, whose height
# the gait chooses for all four feet (over a terrace a foot's thigh stands well above it)
TOP = 0.6


@dataclass(frozen=True, eq=False)
class LimbUnderside:
    """Per limb (index 0..3), the lowest points of its links in stance.

    ``xy[i] (k, 2)``: horizontal offsets from the foot, in the torso's heading frame;
    ``z[i] (k,)``: the height of the lowest link surface over that offset, above the ground
    the foot stands on. Heights run from ``min_height`` (below it sit the ankle and the
    foot's own sphere, which the cost map's edge keep-out already keeps off faces) to
    ``max_height`` (above it the limb rides with the torso).
    """

    xy: tuple[np.ndarray, ...]
    z: tuple[np.ndarray, ...]
    min_height: float
    max_height: float

    def world_points(self, limb_index: int, foot: np.ndarray, yaw: np.ndarray):
        """Where limb ``limb_index``'s underside lies for feet ``foot (n, 3)`` (ground
        points) at headings ``yaw (n,)``: ``xy (n, k, 2)`` and ``z (n, k)``."""
        u, h = self.xy[limb_index], self.z[limb_index]
        c, s = np.cos(yaw)[:, None], np.sin(yaw)[:, None]
        x = foot[:, 0, None] + c * u[None, :, 0] - s * u[None, :, 1]
        y = foot[:, 1, None] + s * u[None, :, 0] + c * u[None, :, 1]
        return np.stack([x, y], axis=-1), foot[:, 2, None] + h[None, :]


def _surface_points(shape: Shape, spacing: float) -> np.ndarray:
    """Points on ``shape``'s surface at most ``spacing`` apart, in the shape frame."""
    if shape.kind == "box":
        mesh = trimesh.creation.box(extents=shape.size)
    elif shape.kind == "cylinder":
        sections = int(np.clip(np.ceil(2 * np.pi * shape.size[0] / spacing), 8, 64))
        mesh = trimesh.creation.cylinder(
            radius=shape.size[0], height=shape.size[1], sections=sections
        )
    elif shape.kind == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=shape.size[0])
    else:
        mesh = shape.mesh
    vertices, _ = trimesh.remesh.subdivide_to_size(mesh.vertices, mesh.faces, max_edge=spacing)
    return np.asarray(vertices, dtype=np.float64)


def limb_underside(model: RobotModel, spacing: float = SPACING) -> LimbUnderside:
    """Sample every limb's underside (see the module docstring); a few IK solves and FKs."""
    spec = model.spec
    base = np.asarray(spec.base_state, dtype=np.float64)
    dl = float(spec.step_length)
    offsets = np.array([(a * dl, b * dl) for a in ALONG for b in ACROSS])
    torso = model.nominal_torso(0.0, 0.0, 0.0)
    # the points of every limb link's shapes, in their link frames (the foot left out)
    feet = {int(i) for i in model.foot_index}
    # each link's limb index 0..3 (-1: the torso and what is fixed to it)
    limb_of = [model.chains.link_limb[name][0] for name in model.link_names]
    local: dict[int, np.ndarray] = {}
    for k, shapes in enumerate(model.link_shapes()):
        if k in feet or limb_of[k] < 0 or not shapes:
            continue
        pts = [
            (s.origin @ np.column_stack([p, np.ones(len(p))]).T).T[:, :3]
            for s in shapes
            for p in (_surface_points(s, spacing),)
        ]
        local[k] = np.concatenate(pts)
    rel: list[list[np.ndarray]] = [[] for _ in range(4)]
    q_seed = model.nominal_q()
    for off in offsets:
        targets = np.column_stack([base + off, np.zeros(4)])
        result = model.ik(torso, targets, seed=q_seed)
        if not result.ok:  # beyond this robot's reach: its stance never goes there
            continue
        mats = model.link_matrices(torso, result.q)
        for k, pts in local.items():
            li = limb_of[k]
            world = pts @ mats[k, :3, :3].T + mats[k, :3, 3]
            foot = targets[li]
            rel[li].append(world - foot)
    foot_r = float(spec.foot_radius)
    min_height = 2.0 * foot_r
    max_height = TOP * float(spec.nominal_height)
    xy_out, z_out = [], []
    for li in range(4):
        if not rel[li]:
            xy_out.append(np.zeros((0, 2)))
            z_out.append(np.zeros(0))
            continue
        pts = np.concatenate(rel[li])
        pts = pts[(pts[:, 2] >= min_height) & (pts[:, 2] <= max_height)]
        cells = np.floor(pts[:, :2] / spacing).astype(np.int64)
        # the lowest point per ground square: sort by cell, then by height, keep each first
        order = np.lexsort((pts[:, 2], cells[:, 1], cells[:, 0]))
        cells, pts = cells[order], pts[order]
        first = np.ones(len(cells), dtype=bool)
        first[1:] = np.any(cells[1:] != cells[:-1], axis=1)
        xy_out.append((cells[first] + 0.5) * spacing)
        z_out.append(pts[first, 2])
    return LimbUnderside(tuple(xy_out), tuple(z_out), min_height, max_height)
