"""The mesh world (``world=mesh``): any mesh file trimesh reads (OBJ, STL, PLY, OFF, GLB ...).

``path`` is resolved against the current directory first, then quadnav's ``worlds/``
folder. The file is the terrain (a scene is flattened into one mesh). ``region`` defaults
to the mesh's xy bounds, shrunk by 1 mm so the border cells' rays hit the surface rather
than graze its boundary edge; ``start`` and ``goal`` default to the middle of the region's
left and right edges, 15 % in.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import trimesh

from quadnav.errors import ConfigError, InputError
from quadnav.paths import WORLDS_DIR
from quadnav.world.generator import RegionWorldGenerator
from quadnav.world.world import Region, World

# how far the default region stays inside the mesh's xy bounds (metres)
BOUNDS_INSET = 1e-3


def resolve_world_path(path: str | Path) -> Path:
    """``path`` if it exists (absolute, or relative to the current dir), else in WORLDS_DIR."""
    p = Path(path).expanduser()
    if p.is_absolute() or p.exists():
        return p
    return WORLDS_DIR / p


def load_mesh(path: Path, key: str = "world.path") -> trimesh.Trimesh:
    """The mesh in ``path`` as one Trimesh; InputError naming ``key`` if unreadable or empty."""
    if not path.is_file():
        raise InputError(f"{key}={path}: no such mesh file")
    try:
        # process=False: trimesh's processing silently drops the faces of non-finite
        # vertices, and the run would plan on the wrong terrain; the check below sees them
        mesh = trimesh.load(path, force="mesh", process=False)
    except Exception as exc:
        raise InputError(
            f"{key}={path}: trimesh cannot read it ({type(exc).__name__}: {exc})"
        ) from exc
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise InputError(f"{key}={path}: holds no triangles")
    bad = ~np.all(np.isfinite(mesh.vertices), axis=1)
    if bad.any():
        raise InputError(
            f"{key}={path}: {int(bad.sum())} vertices with non-finite (NaN or inf) coordinates, "
            f"the first is vertex {int(np.flatnonzero(bad)[0]) + 1}"
        )
    mesh.merge_vertices()  # what processing would have done, now that the vertices are sound
    mesh.remove_unreferenced_vertices()
    return mesh


class MeshFileWorld(RegionWorldGenerator):
    """Terrain from a mesh file; region, start and goal from the config or the mesh's bounds."""

    def __init__(
        self,
        name: str,
        path: str,
        region: Sequence[float] | None = None,
        start: Sequence[float] | None = None,
        goal: Sequence[float] | None = None,
        seed: int = 0,
    ) -> None:
        super().__init__(name, region, start, goal, seed)
        if path is None or not str(path).strip():
            raise ConfigError(
                "world.path: give the mesh file to load (OBJ, STL, PLY, OFF, GLB ...)"
            )
        self.path = resolve_world_path(str(path))
        if not self.path.is_file():  # before any work starts
            raise InputError(
                f"world.path={path}: no such mesh file "
                f"(looked in the current directory and {WORLDS_DIR})"
            )

    def build(self) -> World:
        mesh = load_mesh(self.path)
        region = self.region if self.region is not None else self._mesh_region(mesh)
        start, goal = self._poses(region)
        return World(self.name, [mesh], region, start, goal)

    def _mesh_region(self, mesh: trimesh.Trimesh) -> Region:
        (xmin, ymin, _), (xmax, ymax, _) = mesh.bounds
        d = BOUNDS_INSET
        if not (xmax - xmin > 2 * d and ymax - ymin > 2 * d):
            raise InputError(f"world.path={self.path}: the mesh has no extent in x or y")
        return (float(xmin + d), float(ymin + d), float(xmax - d), float(ymax - d))
