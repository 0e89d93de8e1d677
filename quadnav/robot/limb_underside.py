"""The underside of each limb in stance: what a planted leg needs free above the ground.

A stance foot stands on its foothold, but its shin, knee and ankle stand in the air beside
it, leaning out towards the knee. Beside a box or a block face the foothold can be clear
while the shin is not: on the obstacle and blocks worlds every environment collision of a
walk was a stance shin against a face (``limb3_shin`` 2 cm into a box 0.15 m from its
foot). So the step planner also asks, of each foothold it considers, whether the terrain
around it stays below the limb that will stand there.

What it asks against is sampled once per robot. The torso stands over flat ground, level;
each limb's foot is put, by IK, at its base-state position and at offsets from it that
cover where the foot sits relative to the torso while it is planted (the torso moves past
a planted foot by about a step length, and sideways into each support triangle). The
limb's collision shapes, its foot excepted, are covered with surface points ``spacing``
apart; only the lowest point over each ``spacing`` square of the ground is kept, over all
the sampled postures (wider ones for the knee, above ``UPPER``). The result, per limb, is
a small height field in the torso's heading frame, relative to the point under the foot:
the terrain near a foothold must stay below it. A heading turn leaves heights unchanged,
so one field serves every yaw.

How high the torso stands over *this* foot matters too: on a terrace the crawl stands a
foot 0.35 m below the others with the torso well above it, and that foot's thigh rides
high. So the field is sampled at several torso heights, one per ``LEVELS`` offset of the
foot above the plane of the feet (the torso stands its nominal height above that plane),
and the step planner reads the level nearest each foothold's own offset.

And how the torso pitches: climbing a terrace the crawl tilts the torso nose-up by up to
20 degrees towards the plane of its feet, and a rear limb's knee then drops forward, over
its foot: on the terrain suite's terraces a rear shin stood 0.17 m above its foot 0.11 m
ahead of it, where the level torso's field said 0.28 m, and cut 7 cm into the riser in
front (seeds 5 and 7). So each level is sampled at several ``PITCHES`` too, the torso
tilted along its heading and the feet on the plane it is parallel to, and the planner
reads the pitch nearest that of the plane of the step's feet.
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
# higher up the limb (the knee) the field also covers wider postures: a knee leans out
# further than the ankle when the torso strays, and only tall obstacles (a 0.8 m box) reach
# it, so the extra caution costs little on low blocks. Above UPPER * nominal height, the
# postures ALONG x WIDE_ALONG, ACROSS x WIDE_ACROSS count too
UPPER = 0.45
WIDE_ALONG, WIDE_ACROSS = 4.0 / 3.0, 1.5
# the foot's offsets above (+) the plane of the feet the field is sampled at, as fractions
# of the nominal torso height (robosimian: -0.26, -0.13, 0, +0.13, +0.26 m)
LEVELS = (-0.4, -0.2, 0.0, 0.2, 0.4)
# the torso's pitches along its heading the field is sampled at (radians, + nose up: the
# feet's plane rises ahead), up to the gait's default rotation.max_tilt_rad
PITCHES = (-0.35, -0.175, 0.0, 0.175, 0.35)
# the field stops this fraction of the nominal height below the torso: higher up are the
# shoulder and hip, which the torso's own clearance from the terrain covers
BELOW_TORSO = 0.15


@dataclass(frozen=True, eq=False)
class LimbUnderside:
    """Per limb (index 0..3), level and pitch, the lowest points of its links in stance.

    ``levels (L,)``: the foot's offset above the plane of the feet, metres, each a torso
    height over the foot; ``pitches (P,)``: the torso's pitch along its heading (radians,
    + nose up); ``xy[i][l][p] (k, 2)``: horizontal offsets from the foot, in the torso's
    heading frame; ``z[i][l][p] (k,)``: the height of the lowest link surface over that
    offset, above the ground the foot stands on. Heights start at ``min_height``:
    below it sit the ankle and the foot's own sphere, which the cost map's edge keep-out
    already keeps off faces.
    """

    levels: np.ndarray
    pitches: np.ndarray
    xy: tuple[tuple[tuple[np.ndarray, ...], ...], ...]
    z: tuple[tuple[tuple[np.ndarray, ...], ...], ...]
    min_height: float

    def level_of(self, offset: np.ndarray) -> np.ndarray:
        """The index of the level nearest each foot offset ``(n,)`` (m above the plane)."""
        offset = np.asarray(offset, dtype=np.float64)
        return np.abs(offset[:, None] - self.levels[None, :]).argmin(axis=1)

    def pitch_of(self, pitch: np.ndarray) -> np.ndarray:
        """The index of the pitch nearest each torso pitch ``(n,)`` (radians, + nose up)."""
        pitch = np.asarray(pitch, dtype=np.float64)
        return np.abs(pitch[:, None] - self.pitches[None, :]).argmin(axis=1)

    def to_arrays(self) -> dict[str, np.ndarray]:
        """Flat arrays for ``np.savez`` (``from_arrays`` reads them back)."""
        shape = (len(self.z), len(self.levels), len(self.pitches))
        fields = [(self.xy[i][l][p], self.z[i][l][p]) for i, l, p in np.ndindex(shape)]
        return {
            "levels": self.levels,
            "pitches": self.pitches,
            "counts": np.array([len(z) for _, z in fields], dtype=np.int64).reshape(shape),
            "xy": np.concatenate([xy.reshape(-1, 2) for xy, _ in fields]),
            "z": np.concatenate([z for _, z in fields]),
            "min_height": np.array(self.min_height),
        }

    @classmethod
    def from_arrays(cls, data) -> LimbUnderside:
        counts = np.asarray(data["counts"], dtype=np.int64)
        xy, z = np.asarray(data["xy"], dtype=np.float64), np.asarray(data["z"], dtype=np.float64)
        if counts.ndim != 3 or counts.sum() != len(z) or xy.shape != (len(z), 2):
            raise ValueError("the underside's arrays do not match their counts")
        cut = np.cumsum(counts.ravel())[:-1]
        xys, zs = iter(np.split(xy, cut)), iter(np.split(z, cut))
        limbs, levels, pitches = counts.shape

        def nest(parts):  # flat in (limb, level, pitch) order, as to_arrays wrote them
            return tuple(
                tuple(tuple(next(parts) for _ in range(pitches)) for _ in range(levels))
                for _ in range(limbs)
            )

        return cls(
            np.asarray(data["levels"], dtype=np.float64),
            np.asarray(data["pitches"], dtype=np.float64),
            nest(xys),
            nest(zs),
            float(data["min_height"]),
        )

    def world_points(
        self, limb_index: int, level: int, pitch: int, foot: np.ndarray, yaw: np.ndarray
    ):
        """Where limb ``limb_index``'s underside at ``level`` and ``pitch`` (indices) lies
        for feet ``foot (n, 3)`` (ground points) at headings ``yaw (n,)``: ``xy (n, k, 2)``
        and ``z (n, k)``."""
        u, h = self.xy[limb_index][level][pitch], self.z[limb_index][level][pitch]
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


def _lowest_per_square(pts: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """``(xy (k, 2), z (k,))``: the lowest of ``pts (m, 3)`` over each ``spacing`` square."""
    if len(pts) == 0:
        return np.zeros((0, 2)), np.zeros(0)
    cells = np.floor(pts[:, :2] / spacing).astype(np.int64)
    # sort by cell, then by height, and keep each cell's first
    order = np.lexsort((pts[:, 2], cells[:, 1], cells[:, 0]))
    cells, pts = cells[order], pts[order]
    first = np.ones(len(cells), dtype=bool)
    first[1:] = np.any(cells[1:] != cells[:-1], axis=1)
    return (cells[first] + 0.5) * spacing, pts[first, 2]


def limb_underside(model: RobotModel, spacing: float = SPACING) -> LimbUnderside:
    """Sample every limb's underside (see the module docstring); some IK solves and FKs."""
    spec = model.spec
    dl = float(spec.step_length)
    h0 = float(spec.nominal_height)
    offsets = np.array([(a * dl, b * dl) for a in ALONG for b in ACROSS])
    wide = offsets * np.array([WIDE_ALONG, WIDE_ACROSS])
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
    min_height = 2.0 * float(spec.foot_radius)
    levels = np.array(LEVELS) * h0
    pitches = np.array(PITCHES)
    # fields[l][p][li]: limb li's (xy, z) at level l and pitch p
    fields = [
        [_field(model, local, limb_of, offsets, wide, lv, pitch, spacing) for pitch in pitches]
        for lv in levels
    ]
    xy = tuple(tuple(tuple(f[li][0] for f in per) for per in fields) for li in range(4))
    z = tuple(tuple(tuple(f[li][1] for f in per) for per in fields) for li in range(4))
    return LimbUnderside(levels, pitches, xy, z, min_height)


def _field(model, local, limb_of, offsets, wide, level, pitch, spacing):
    """Each limb's lowest points ``[(xy, z)] * 4`` with the foot ``level`` above the plane of
    the feet and the torso pitched ``pitch`` (+ nose up) along its heading, parallel to
    that plane (the feet on it, the torso its nominal height less ``level`` above it)."""
    spec = model.spec
    base = np.asarray(spec.base_state, dtype=np.float64)
    h0 = float(spec.nominal_height)
    min_height = 2.0 * float(spec.foot_radius)
    height = h0 - level  # a foot `level` above the plane: the torso that much nearer it
    # nose up by `pitch`: a rotation about the torso's y axis by -pitch
    torso = np.array([0.0, 0.0, height, 0.0, -np.sin(pitch / 2.0), 0.0, np.cos(pitch / 2.0)])
    rel: list[list[np.ndarray]] = [[] for _ in range(4)]
    q_seed = model.nominal_q()
    for postures, lowest in ((offsets, min_height), (wide, UPPER * h0)):
        for off in postures:
            xy = base + off
            targets = np.column_stack([xy, xy[:, 0] * np.tan(pitch)])  # on the tilted plane
            result = model.ik(torso, targets, seed=q_seed)
            # per limb: a limb that reaches its foot counts even where another does not (a
            # pitched torso's rear limbs reach where its front ones cannot)
            error = np.linalg.norm(model.foot_positions(torso, result.q) - targets, axis=1)
            reached = error < model.settings.tolerance
            mats = model.link_matrices(torso, result.q)
            for k, pts in local.items():
                li = limb_of[k]
                if not reached[li]:  # beyond this limb's reach: its stance never goes there
                    continue
                p = pts @ mats[k, :3, :3].T + mats[k, :3, 3] - targets[li]
                rel[li].append(p[p[:, 2] >= lowest])
    # the torso stands `height` above the plane at every foot's x as at its own centre
    # (both on the plane's slope), so the cut-off below it is the same for each limb
    top = height - BELOW_TORSO * h0
    out = []
    for li in range(4):
        pts = np.concatenate(rel[li]) if rel[li] else np.zeros((0, 3))
        pts = pts[(pts[:, 2] >= min_height) & (pts[:, 2] <= top)]
        out.append(_lowest_per_square(pts, spacing))
    return out
