"""Small hand-made TerrainMaps for the body planners, and the real built-in worlds' maps."""

from __future__ import annotations

import numpy as np
import pytest
from omegaconf import OmegaConf

from quadnav.maps.grid_map import GridMap
from quadnav.maps.scatter import build_scatter
from quadnav.maps.terrain import TerrainMaps, terrain_maps

# robosimian's base state (robots/robosimian/robot.yaml), limb order FL, FR, BR, BL
BASE = np.array([[0.67, 0.61], [0.67, -0.61], [-0.67, -0.61], [-0.67, 0.61]])
REGION = (0.0, 0.0, 10.0, 6.0)
START, GOAL = (1.5, 3.0, 0.0), (8.5, 3.0, 0.0)


def make_maps(height: np.ndarray, cost: np.ndarray, region, resolution: float) -> TerrainMaps:
    h = GridMap.from_region(region, resolution, name="height").with_data(height)
    c = h.with_data(cost, name="cost")
    gy, gx = np.gradient(np.nan_to_num(height), resolution)
    g = h.with_data(np.stack([gx, gy], axis=-1), name="gradient", layers=("x", "y"))
    return TerrainMaps(h, g, c, build_scatter(h, c))


def field(region=REGION, resolution=0.05):
    grid = GridMap.from_region(region, resolution)
    x, y = grid.mesh_xy()
    return x, y


@pytest.fixture
def flat_maps() -> TerrainMaps:
    x, _ = field()
    return make_maps(np.zeros_like(x), np.zeros_like(x), REGION, 0.05)


def box_world(boxes, region=REGION, resolution=0.05) -> TerrainMaps:
    """Zero-cost floor with 0.8 m boxes (cx, cy, half_x, half_y): flat tops cost 0, like the
    cost model's output (edges steeper than its cut-off are ignored by the slope heuristic)."""
    x, y = field(region, resolution)
    h = np.zeros_like(x)
    for cx, cy, hx, hy in boxes:
        h[(np.abs(x - cx) <= hx) & (np.abs(y - cy) <= hy)] = 0.8
    return make_maps(h, np.zeros_like(x), region, resolution)


@pytest.fixture
def obstacle_maps() -> TerrainMaps:
    # a 1.5 m box across the straight start -> goal line (as conf/world/obstacle.yaml's box_a)
    return box_world([(4.0, 2.6, 0.75, 0.75)])


@pytest.fixture
def walled_maps() -> TerrainMaps:
    """A 4 x 4 m world whose goal sits inside a closed ring of 0.8 m wall."""
    region = (0.0, 0.0, 4.0, 4.0)
    x, y = field(region)
    ring = np.maximum(np.abs(x - 3.0), np.abs(y - 2.0))
    h = np.where((ring > 0.7) & (ring < 0.85), 0.8, 0.0)
    return make_maps(h, np.zeros_like(x), region, 0.05)


def real_world_maps(name: str):
    """(World, TerrainMaps) of a built-in world with the default height mapper and cost model."""
    from quadnav.app.config import build
    from quadnav.maps.cost import CostModel
    from quadnav.maps.height import HeightMapper
    from quadnav.paths import CONF_DIR
    from quadnav.world.world import WorldGenerator

    def option(group: str, opt: str):
        root = OmegaConf.create(
            {"seed": 0, group: OmegaConf.load(CONF_DIR / group / f"{opt}.yaml")}
        )
        return root[group]

    world = build(option("world", name), WorldGenerator, "world").build()
    height = build(option("heightmap", "trimesh"), HeightMapper, "heightmap").build(
        world, np.random.default_rng(0)
    )
    return world, terrain_maps(height, build(option("costmap", "report"), CostModel, "costmap"))


def feet_heights(maps: TerrainMaps, poses: np.ndarray) -> np.ndarray:
    """Nearest-cell height under each foot of each pose: (n, 4)."""
    c, s = np.cos(poses[:, 2:3]), np.sin(poses[:, 2:3])
    fx = poses[:, :1] + c * BASE[:, 0] - s * BASE[:, 1]
    fy = poses[:, 1:2] + s * BASE[:, 0] + c * BASE[:, 1]
    ix, iy = maps.height.world_to_cell(fx, fy)
    return maps.height.data[iy, ix]
