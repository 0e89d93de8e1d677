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
