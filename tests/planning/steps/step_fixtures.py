"""Hand-made robot, reach and terrain for the step planner's tests (no URDF, no world meshes)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from quadnav.maps.grid_map import GridMap
from quadnav.maps.scatter import build_scatter
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.body.base import BodyPath
from quadnav.robot.spec import LimbSpec, Reach, RobotSpec

# robosimian's base state: feet at (+-0.67, +-0.61) in the torso frame, limbs 1 FL, 2 FR, 3 BR, 4 BL
BASE = ((0.67, 0.61), (0.67, -0.61), (-0.67, -0.61), (-0.67, 0.61))


def make_robot() -> RobotSpec:
    limbs = tuple(
        LimbSpec(
            number=n,
            joints=tuple(f"limb{n}_j{k}" for k in range(7)),
            foot_link=f"limb{n}_foot",
            base_state=BASE[n - 1],
        )
        for n in (1, 2, 3, 4)
    )
    return RobotSpec(
        name="robosimian_test",
        urdf=Path("robosimian.urdf"),
        limbs=limbs,
        foot_radius=0.1,
        nominal_height=0.6,
    )


def make_reach(foot_radius: float = 0.3) -> Reach:
    pair = np.full((4, 4, 2), np.nan)
    ranges = {
        (0, 1): (1.0, 1.5),  # front left - front right (left-right)
        (2, 3): (1.0, 1.5),  # back right - back left (left-right)
        (0, 3): (1.1, 1.6),  # front left - back left (front-back)
        (1, 2): (1.1, 1.6),  # front right - back right (front-back)
        (0, 2): (1.5, 2.2),  # diagonals (base state 1.81)
        (1, 3): (1.5, 2.2),
    }
    for (i, j), r in ranges.items():
        pair[i, j] = pair[j, i] = r
    return Reach(
        pair_distance=pair, foot_radius=np.full(4, foot_radius), range_radius=np.full(4, 0.25)
    )


def flat_maps(
    region=(-1.5, -1.5, 5.5, 1.5),
    resolution: float = 0.05,
    granularity: float = 0.1,
    obstacle=None,
    max_cost=0.9,
) -> TerrainMaps:
    """Flat terrain (z = 0, cost 0); ``obstacle`` (xmin, ymin, xmax, ymax): a 0.5 m box, cost 1."""
    height = GridMap.from_region(region, resolution, fill=0.0, name="height")
    cost = GridMap.from_region(region, resolution, fill=0.0, name="cost")
    if obstacle is not None:
        gx, gy = height.mesh_xy()
        x0, y0, x1, y1 = obstacle
        inside = (gx >= x0) & (gx <= x1) & (gy >= y0) & (gy <= y1)
        height.data[inside] = 0.5
        # the cost model marks the box and a foot radius around it as untraversable
        near = (gx >= x0 - 0.1) & (gx <= x1 + 0.1) & (gy >= y0 - 0.1) & (gy <= y1 + 0.1)
        cost.data[near] = 1.0
    grad = GridMap.from_region(region, resolution, fill=0.0, layers=("x", "y"), name="gradient")
    return TerrainMaps(height, grad, cost, build_scatter(height, cost, granularity, max_cost))


def straight_path(start=(0.0, 0.0, 0.0), goal=(4.0, 0.0, 0.0), n: int = 41) -> BodyPath:
    t = np.linspace(0.0, 1.0, n)[:, None]
    poses = (1 - t) * np.asarray(start) + t * np.asarray(goal)
    return BodyPath(poses=poses, cost=0.0, expansions=0, search_s=0.0)
