"""``heightmap=pointcloud``: the height map from a point cloud instead of the ground truth.

The cloud comes from a file (PLY via trimesh, ASCII XYZ/PCD text, NPY) or from a simulated
depth camera (``maps/depth_camera.py``) looking at the World in a pybullet DIRECT client.
Points are binned to the grid (a per-cell max, robust percentile, or the point nearest the
cell centre), small holes are filled from their nearest observed cell, and large unseen
regions stay NaN, which the cost map treats as untraversable.
"""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import trimesh
from scipy import ndimage

from quadnav.bullet import connect_direct
from quadnav.bullet import pybullet as p
from quadnav.errors import ConfigError, InputError
from quadnav.maps.depth_camera import (
    CameraIntrinsics,
    back_project,
    look_at,
    overhead_views,
    path_views,
    render_depth,
)
from quadnav.maps.grid_map import GridMap
from quadnav.maps.height import HeightMapper
from quadnav.sim.pybullet_world import load_world
from quadnav.world.world import World

log = logging.getLogger(__name__)

SOURCES = ("camera", "file")
REDUCERS = ("max", "percentile", "nearest")
LAYOUTS = ("overhead", "path")
VIEW_MARGIN_M = 0.05  # overhead views cover the region plus this margin (metres)


def read_point_cloud(path: str | Path, nan_policy: str = "raise") -> np.ndarray:
    """The ``(n, 3)`` points of a PLY (any trimesh can read), XYZ/PCD ASCII text or NPY file.

    Raises InputError for a missing or unreadable file, no points, or (``nan_policy=raise``)
    non-finite coordinates; ``nan_policy=drop`` drops those points instead.
    """
    path = Path(path)
    if not path.is_file():
        raise InputError(f"heightmap.path={path}: no such file")
    suffix = path.suffix.lower()
    try:
        if suffix == ".npy":
            points = np.load(path, allow_pickle=False)
        elif suffix in (".xyz", ".txt", ".csv", ".pts", ".pcd"):
            points = _read_text(path)
        else:
            loaded = trimesh.load(path, process=False)
            points = np.asarray(getattr(loaded, "vertices", np.empty((0, 3))))
    except InputError:
        raise
    except Exception as exc:  # trimesh and numpy raise many types for a malformed file
        raise InputError(f"heightmap.path={path}: cannot read it as a point cloud ({exc})") from exc
    points = np.asarray(points, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] < 3:
        raise InputError(
            f"heightmap.path={path}: expected an (n, 3) array of x y z, got shape {points.shape}"
        )
    points = points[:, :3]
    bad = ~np.all(np.isfinite(points), axis=1)
    if bad.any():
        if nan_policy == "raise":
            raise InputError(
                f"heightmap.path={path}: {int(bad.sum())} of {len(points)} points have NaN or inf "
                "coordinates; clean the file or set heightmap.nan_policy=drop"
            )
        points = points[~bad]
    if len(points) == 0:
        raise InputError(f"heightmap.path={path}: the point cloud has no (finite) points")
    return points


def _read_text(path: Path) -> np.ndarray:
    """x y z per line; ``#`` comments; an ASCII PCD header is skipped up to its DATA line."""
    lines = path.read_text().splitlines()
    if path.suffix.lower() == ".pcd":
        data_at = next((i for i, line in enumerate(lines) if line.upper().startswith("DATA")), None)
        if data_at is None or "ascii" not in lines[data_at].lower():
            raise InputError(f"heightmap.path={path}: only ASCII PCD files are read (DATA ascii)")
        lines = lines[data_at + 1 :]
    rows = [
        line.replace(",", " ")
        for line in lines
        if line.strip() and not line.lstrip().startswith("#")
    ]
    if not rows:
        return np.empty((0, 3))
    return np.loadtxt(rows, ndmin=2)


def bin_points(
    points: np.ndarray,
    grid: GridMap,
    reduce: str = "max",
    percentile: float = 95.0,
    min_points: int = 1,
) -> tuple[np.ndarray, np.ndarray]:
    """Per-cell heights ``(ny, nx)`` (NaN where unobserved) and point counts on ``grid``.

    One sort groups the points by cell (and by z, or by distance to the cell centre for
    ``nearest``); each cell's statistic is then picked by index, without a Python loop.
    """
    ny, nx = grid.shape
    inside = grid.contains(points[:, 0], points[:, 1])
    pts = points[inside]
    heights = np.full(ny * nx, np.nan)
    if len(pts) == 0:
        return heights.reshape(ny, nx), np.zeros((ny, nx), dtype=np.int64)
    fx = (pts[:, 0] - grid.origin[0]) / grid.resolution
    fy = (pts[:, 1] - grid.origin[1]) / grid.resolution
    ix = np.clip(np.rint(fx).astype(np.int64), 0, nx - 1)
    iy = np.clip(np.rint(fy).astype(np.int64), 0, ny - 1)
    cell = iy * nx + ix
    key = np.hypot(fx - ix, fy - iy) if reduce == "nearest" else pts[:, 2]
    order = np.lexsort((key, cell))
    cell, z = cell[order], pts[order, 2]
    starts = np.flatnonzero(np.r_[True, cell[1:] != cell[:-1]])
    counts = np.diff(np.r_[starts, len(cell)])
    if reduce == "max":
        pick = starts + counts - 1
    elif reduce == "percentile":
        pick = starts + np.floor(percentile / 100.0 * (counts - 1) + 0.5).astype(np.int64)
    else:  # nearest
        pick = starts
    ok = counts >= min_points
    heights[cell[starts[ok]]] = z[pick[ok]]
    count_map = np.zeros(ny * nx, dtype=np.int64)
    count_map[cell[starts]] = counts
    return heights.reshape(ny, nx), count_map.reshape(ny, nx)


def fill_small_holes(
    heights: np.ndarray, max_hole_cells: int, max_gap_cells: int = 0
) -> tuple[np.ndarray, int]:
    """Fill NaN islands of at most ``max_hole_cells`` cells, and NaN strips at most
    ``max_gap_cells`` wide between observed cells, from their nearest observed cell.

    The strips are a depth camera's along every height edge: the pixels within the normal's
    baseline of a depth jump have a steep normal and are dropped, so each riser leaves an
    unseen line a few cells wide across the whole map. It touches the border and is larger
    than any island, yet it lies between two observed levels and left unknown cuts the map
    in two (the body planner then found the goal cut off on every terrace layout). A strip
    is what the observed cells' morphological closing (a square ``max_gap_cells + 1`` cells
    a side) covers: it bridges gaps up to that width and does not grow into a wider unseen
    region. The nearest side errs high where it errs (the band lies mostly in the riser's
    shadow, on the lower side): the safe side for a limb's clearance. Larger unseen regions,
    and islands touching the map border (outside the sensor's view rather than holes in
    it), stay NaN. Returns the map and the cells filled.
    """
    unseen = np.isnan(heights)
    if (max_hole_cells <= 0 and max_gap_cells <= 0) or not unseen.any() or unseen.all():
        return heights, 0
    fill = np.zeros_like(unseen)
    if max_hole_cells > 0:
        labels, n = ndimage.label(unseen)
        sizes = np.bincount(labels.ravel(), minlength=n + 1)
        border = np.unique(np.r_[labels[0], labels[-1], labels[:, 0], labels[:, -1]])
        small = sizes <= max_hole_cells
        small[0] = False
        small[border] = False
        fill |= small[labels]
    if max_gap_cells > 0:
        # padded by repeating the edge: a strip that runs off the map is closed up to the
        # border, and an unseen region along the border is not taken for a gap
        g = int(max_gap_cells)
        padded = np.pad(~unseen, g + 1, mode="edge")
        closed = ndimage.binary_closing(padded, structure=np.ones((g + 1, g + 1), dtype=bool))
        fill |= unseen & closed[g + 1 : -(g + 1), g + 1 : -(g + 1)]
    if not fill.any():
        return heights, 0
    _, (iy, ix) = ndimage.distance_transform_edt(unseen, return_distances=True, return_indices=True)
    out = heights.copy()
    out[fill] = heights[iy[fill], ix[fill]]
    return out, int(fill.sum())


class PointCloudHeightMapper(HeightMapper):
    """Builds the height map from a point cloud file or a simulated depth camera.

    ``build(world, rng)`` returns the ``height`` GridMap over ``world.region``; the camera's
    noise and dropout draw from ``rng`` (the runner's seeded generator). Raises InputError
    when the file is unusable or no point falls inside the region (a camera that sees
    nothing of it). ``metrics()`` gives ``map_rmse_m`` against a ray-cast map of the same
    world over the observed cells, and ``observed_fraction``.
    """

    def __init__(
        self,
        resolution: float = 0.02,
        source: str = "camera",
        path: str | None = None,
        nan_policy: str = "raise",
        reduce: str = "max",
        percentile: float = 95.0,
        min_points: int = 1,
        max_hole_cells: int = 16,
        max_gap_cells: int = 4,
        noise_sigma: float = 0.0,
        dropout: float = 0.0,
        max_surface_slope_deg: float = 80.0,
        normal_baseline_px: int = 2,
        camera: dict | None = None,
        layout: str = "overhead",
        view_height_m: float = 3.0,
        overlap: float = 0.2,
        pitch_deg: float = 45.0,
        spacing_m: float = 1.0,
        views: list | None = None,
        compare: bool = True,
        seed: int = 0,
    ) -> None:
        super().__init__(resolution)
        _one_of("source", source, SOURCES)
        _one_of("reduce", reduce, REDUCERS)
        _one_of("layout", layout, LAYOUTS)
        _one_of("nan_policy", nan_policy, ("raise", "drop"))
        if source == "file" and not path:
            raise ConfigError("heightmap.path=null: source=file needs the point cloud file's path")
        if not 0.0 <= percentile <= 100.0:
            raise ConfigError(f"heightmap.percentile={percentile}: must be in [0, 100]")
        if min_points < 1:
            raise ConfigError(f"heightmap.min_points={min_points}: must be >= 1")
        if noise_sigma < 0.0:
            raise ConfigError(f"heightmap.noise_sigma={noise_sigma}: must be >= 0 (metres)")
        if not 0.0 <= dropout < 1.0:
            raise ConfigError(f"heightmap.dropout={dropout}: must be in [0, 1)")
        if not 0.0 <= overlap < 1.0:
            raise ConfigError(f"heightmap.overlap={overlap}: must be in [0, 1)")
        for key, value in (("view_height_m", view_height_m), ("spacing_m", spacing_m)):
            if not value > 0.0:
                raise ConfigError(f"heightmap.{key}={value}: must be > 0 (metres)")
        self.views = [self._parse_view(i, v) for i, v in enumerate(views or [])]
        self.source, self.path, self.nan_policy = source, path, nan_policy
        self.reduce, self.percentile, self.min_points = reduce, float(percentile), int(min_points)
        if int(max_hole_cells) < 0 or int(max_gap_cells) < 0:
            raise ConfigError(
                f"heightmap.max_hole_cells={max_hole_cells}, max_gap_cells={max_gap_cells}: "
                "must be >= 0 (0 fills none)"
            )
        self.max_hole_cells, self.max_gap_cells = int(max_hole_cells), int(max_gap_cells)
        self.noise_sigma, self.dropout = float(noise_sigma), float(dropout)
        if not 0.0 < max_surface_slope_deg <= 90.0:
            raise ConfigError(
                f"heightmap.max_surface_slope_deg={max_surface_slope_deg}: must be in (0, 90]"
            )
        self.max_surface_slope_deg = float(max_surface_slope_deg)
        if int(normal_baseline_px) < 1:
            raise ConfigError(
                f"heightmap.normal_baseline_px={normal_baseline_px}: must be >= 1 pixel"
            )
        self.normal_baseline_px = int(normal_baseline_px)
        self.camera = CameraIntrinsics(**(camera or {}))
        self.layout, self.view_height_m, self.overlap = layout, float(view_height_m), float(overlap)
        self.pitch_deg, self.spacing_m = float(pitch_deg), float(spacing_m)
        self.compare, self.seed = bool(compare), int(seed)
        self._metrics: dict[str, float] = {}

    @staticmethod
    def _parse_view(i: int, view) -> tuple:
        values = np.asarray(view, dtype=np.float64).ravel()
        if values.shape != (6,) or not np.all(np.isfinite(values)):
            raise ConfigError(
                f"heightmap.views[{i}]={view}: must be "
                "[eye_x, eye_y, eye_z, target_x, target_y, target_z]"
            )
        return look_at(values[:3], values[3:])

    # ---- the stage ------------------------------------------------------------------------
    def build(self, world: World, rng: np.random.Generator | None = None) -> GridMap:
        rng = rng if rng is not None else np.random.default_rng(self.seed)
        self.check_region(world.region)  # before anything is allocated
        grid = GridMap.from_region(world.region, self.resolution, name="height")
        if self.source == "file":
            points, n_views = read_point_cloud(self.path, self.nan_policy), 0
            what = f"heightmap.path={self.path}"
        else:
            points, n_views = self.camera_points(world, rng)
            layout = "heightmap.views" if self.views else f"layout={self.layout}"
            what = f"the depth camera ({n_views} views, {layout})"
        heights, counts = bin_points(points, grid, self.reduce, self.percentile, self.min_points)
        observed = np.isfinite(heights)
        if not observed.any():
            raise InputError(
                f"{what}: none of its {len(points)} points lie inside "
                f"world.region={list(world.region)}"
            )
        heights, n_filled = fill_small_holes(heights, self.max_hole_cells, self.max_gap_cells)
        height = grid.with_data(heights)
        self._metrics = {
            "observed_fraction": float(observed.mean()),
            "map_points": int(len(points)),
            "map_views": n_views,
            "map_filled_cells": n_filled,
        }
        if self.compare:
            self._metrics.update(
                compare_maps(height, reference_height_map(world, self.resolution), observed)
            )
        return height

    def metrics(self) -> dict[str, float]:
        return dict(self._metrics)

    # ---- the simulated depth camera ---------------------------------------------------------
    def camera_views(self, world: World) -> list:
        if self.views:
            return self.views
        top = float(max(m.bounds[1, 2] for m in world.terrain)) if world.terrain else 0.0
        if self.layout == "overhead":
            # reach a little past the region: border pixels have no normal and are dropped
            xmin, ymin, xmax, ymax = world.region
            m = VIEW_MARGIN_M
            region = (xmin - m, ymin - m, xmax + m, ymax + m)
            return overhead_views(region, top, self.view_height_m, self.camera, self.overlap)
        return path_views(
            world.start, world.goal, top, self.view_height_m, self.pitch_deg, self.spacing_m
        )

    def camera_points(self, world: World, rng: np.random.Generator) -> tuple[np.ndarray, int]:
        """Render every view of ``world`` in a fresh DIRECT client; return the world points."""
        views = self.camera_views(world)
        client = connect_direct()
        try:
            load_world(client, world)
            clouds = []
            for view in views:
                depth, seg, world_to_eye = render_depth(client, view, self.camera)
                clouds.append(
                    back_project(
                        depth,
                        seg >= 0,
                        world_to_eye,
                        self.camera,
                        self.noise_sigma,
                        self.dropout,
                        rng,
                        self.max_surface_slope_deg,
                        self.normal_baseline_px,
                    )
                )
        finally:
            p.disconnect(physicsClientId=client)
        return np.concatenate(clouds) if clouds else np.empty((0, 3)), len(views)


def reference_height_map(world: World, resolution: float) -> GridMap:
    """The ground-truth (ray-cast) height map the sensed one is compared with."""
    from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper  # the default backend

    return TrimeshHeightMapper(resolution=resolution).build(world)


def compare_maps(sensed: GridMap, truth: GridMap, observed: np.ndarray) -> dict[str, float]:
    """RMSE and max error of ``sensed`` against ``truth`` over ``observed`` cells (both finite)."""
    both = observed & np.isfinite(truth.data) & np.isfinite(sensed.data)
    if not both.any():
        return {"map_rmse_m": float("nan"), "map_max_err_m": float("nan")}
    err = sensed.data[both] - truth.data[both]
    return {
        "map_rmse_m": float(np.sqrt(np.mean(err**2))),
        "map_max_err_m": float(np.max(np.abs(err))),
    }


def _one_of(key: str, value: str, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise ConfigError(f"heightmap.{key}={value}: must be one of {', '.join(allowed)}")
