"""Mesh primitives the built-in worlds are made of: ground quads, boxes, height fields.

All meshes are watertight or single-sided surfaces in world coordinates (metres, z up),
with faces wound so that their normals point up (ray casters do not care, but figures and
collision backends do).
"""

from __future__ import annotations

import numpy as np
import trimesh

# Built-in worlds put vertical faces (box sides, step edges) this far off the multiples of
# 1 cm, so the cell centres of any usual resolution (0.01, 0.02, 0.025, 0.05, 0.1 m ...)
# never lie exactly on a wall, where a downward ray grazes an edge and two ray casters may
# legitimately report the top or the floor.
OFF_LATTICE = 0.0037


def ground_quad(
    region: tuple[float, float, float, float], margin: float, z: float = 0.0
) -> trimesh.Trimesh:
    """A horizontal rectangle covering ``region`` grown by ``margin`` on every side."""
    return height_field_quad(region, margin, lambda x, y: np.full_like(x, z))


def height_field_quad(region, margin: float, height) -> trimesh.Trimesh:
    """A two-triangle rectangle over ``region`` + ``margin`` whose corners sit at ``height(x, y)``.

    Exact for planes (ramps, floors): a plane needs no more than two triangles.
    """
    xmin, ymin, xmax, ymax = region
    xs = np.array([xmin - margin, xmax + margin, xmax + margin, xmin - margin])
    ys = np.array([ymin - margin, ymin - margin, ymax + margin, ymax + margin])
    vertices = np.column_stack([xs, ys, height(xs, ys)])
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    return trimesh.Trimesh(vertices, faces, process=False)


def box(lo: tuple[float, float, float], hi: tuple[float, float, float]) -> trimesh.Trimesh:
    """An axis-aligned box from corner ``lo`` to corner ``hi``."""
    lo_a, hi_a = np.asarray(lo, float), np.asarray(hi, float)
    extents = hi_a - lo_a
    if np.any(extents <= 0):
        raise ValueError(f"box needs lo < hi on every axis, got {lo} and {hi}")
    return trimesh.creation.box(
        extents=extents, transform=trimesh.transformations.translation_matrix((lo_a + hi_a) / 2)
    )


def height_field(xs: np.ndarray, ys: np.ndarray, z: np.ndarray) -> trimesh.Trimesh:
    """A triangulated surface through ``z[iy, ix]`` at the grid points (``xs[ix]``, ``ys[iy]``)."""
    ny, nx = z.shape
    gx, gy = np.meshgrid(xs, ys)
    vertices = np.column_stack([gx.ravel(), gy.ravel(), z.ravel()])
    idx = np.arange(ny * nx).reshape(ny, nx)
    a, b = idx[:-1, :-1].ravel(), idx[:-1, 1:].ravel()  # (ix, iy), (ix+1, iy)
    c, d = idx[1:, 1:].ravel(), idx[1:, :-1].ravel()  # (ix+1, iy+1), (ix, iy+1)
    faces = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    return trimesh.Trimesh(vertices, faces, process=False)


def rectangle_corners(
    centre: tuple[float, float], length: float, width: float, yaw: float
) -> np.ndarray:
    """The four (x, y) corners, counter-clockwise, of a ``length`` x ``width`` rectangle
    centred at ``centre`` whose length runs along heading ``yaw`` (radians)."""
    c, s = np.cos(yaw), np.sin(yaw)
    u = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]], float) * [length / 2, width / 2]
    return np.column_stack([u[:, 0] * c - u[:, 1] * s, u[:, 0] * s + u[:, 1] * c]) + centre


def prism(corners: np.ndarray, z_bottom, z_top) -> trimesh.Trimesh:
    """A closed convex solid over the convex polygon ``corners`` (k, 2), counter-clockwise:
    flat bottom at ``z_bottom``, top vertices at ``z_top`` (a number, or one height per
    corner for a tilted top; the top must be a plane for the solid to be convex).

    A yawed box is a prism over its rectangle; a tilted-top block one with a sloped top.
    """
    corners = np.asarray(corners, float)
    k = len(corners)
    bottom = np.broadcast_to(np.asarray(z_bottom, float), (k,))
    top = np.broadcast_to(np.asarray(z_top, float), (k,))
    if np.any(top <= bottom):
        raise ValueError(f"prism needs its top above its bottom, got {top} and {bottom}")
    vertices = np.vstack([np.column_stack([corners, bottom]), np.column_stack([corners, top])])
    faces = [[0, j + 1, j] for j in range(1, k - 1)]  # bottom, facing down
    faces += [[k, k + j, k + j + 1] for j in range(1, k - 1)]  # top, facing up
    for j in range(k):  # sides, facing out
        n = (j + 1) % k
        faces += [[j, n, k + n], [j, k + n, k + j]]
    return trimesh.Trimesh(vertices, np.array(faces), process=False)


def polygon_distance(point, corners: np.ndarray) -> float:
    """Distance from ``point`` (x, y) to the convex polygon ``corners`` (0 inside)."""
    p = np.asarray(point[:2], float)
    a = np.asarray(corners, float)
    b = np.roll(a, -1, axis=0)
    ab, ap = b - a, p - a
    cross = ab[:, 0] * ap[:, 1] - ab[:, 1] * ap[:, 0]
    if np.all(cross >= 0):  # left of every counter-clockwise edge: inside
        return 0.0
    t = np.clip(np.sum(ap * ab, axis=1) / np.sum(ab * ab, axis=1), 0.0, 1.0)
    return float(np.min(np.linalg.norm(a + t[:, None] * ab - p, axis=1)))


# Map resolutions whose cell centres a built-in world keeps its vertical faces off: the
# lattices of 1 cm (also 2, 5, 10 cm ...) and of 2.5 cm, from the region's corner.
LATTICES = (0.01, 0.025)
# How far a vertical face stays from those cell centres (metres): the two ray casters differ
# within ~7e-5 m of an edge (pybullet's ray test reaches that far past it).
LATTICE_CLEARANCE = 1e-4


def lattice_clearance(
    corners: np.ndarray,
    origin: tuple[float, float] = (0.0, 0.0),
    spacings: tuple[float, ...] = LATTICES,
) -> np.ndarray:
    """How close the edges of polygons ``corners`` (m, k, 2) come to the points
    ``origin + spacing * (i, j)`` of each lattice (m,): the smallest distance from one of
    those cell centres to a vertical face over an edge (a corner's neighbourhood counts for
    its two edges; slightly conservative there)."""
    c = np.asarray(corners, float) - np.asarray(origin, float)
    out = np.full(len(c), np.inf)
    for j in range(c.shape[1]):
        p0, d = c[:, j], c[:, (j + 1) % c.shape[1]] - c[:, j]
        steep = np.abs(d[:, 1]) > np.abs(d[:, 0])  # walk the lattice along the longer axis u
        u0, v0 = np.where(steep, p0[:, 1], p0[:, 0]), np.where(steep, p0[:, 0], p0[:, 1])
        du, dv = np.where(steep, d[:, 1], d[:, 0]), np.where(steep, d[:, 0], d[:, 1])
        lo, hi = np.minimum(u0, u0 + du), np.maximum(u0, u0 + du)
        cos, slope = np.abs(du) / np.hypot(du, dv), dv / du
        for a in spacings:
            first = np.ceil(lo / a)
            n = (np.floor(hi / a) - first + 1).astype(int)
            if n.max(initial=0) <= 0:
                continue
            idx = np.arange(n.max())[None]
            u = (first[:, None] + idx) * a
            v = v0[:, None] + (u - u0[:, None]) * slope[:, None]
            gap = np.abs(v - np.round(v / a) * a) * cos[:, None]
            out = np.minimum(out, np.where(idx < n[:, None], gap, np.inf).min(axis=1))
    return out


def edges_off_lattice(
    corners: np.ndarray,
    origin: tuple[float, float] = (0.0, 0.0),
    spacings: tuple[float, ...] = LATTICES,
    clearance: float = LATTICE_CLEARANCE,
) -> bool:
    """Whether every edge of the polygon ``corners`` (k, 2) keeps ``clearance`` from every
    cell centre of those lattices: no downward ray of such a map grazes a vertical face
    over it (a corner's neighbourhood is covered by its two edges to within ``clearance``)."""
    return bool(lattice_clearance(np.asarray(corners)[None], origin, spacings)[0] >= clearance)
