"""The configuration-space planner on a swing whose straight arc hits an obstacle."""

from __future__ import annotations

import dataclasses

import numpy as np
import trimesh

from quadnav.collision.pybullet_backend import PybulletChecker
from quadnav.gait.crawl import CrawlGait
from quadnav.gait.hand_plan import straight_crawl
from quadnav.maps.gradient import gradient_map
from quadnav.maps.terrain import TerrainMaps
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from quadnav.world.flat import FlatWorld


def bump_world():
    """Flat ground with a thin 0.1 m wall across the back right foot's first step."""
    world = FlatWorld(
        name="bump", region=[0.0, 1.0, 3.0, 5.0], start=[1.5, 3.0, 0.0], goal=[2.5, 3.0, 0.0]
    ).build()
    wall = trimesh.creation.box(extents=[0.03, 0.3, 0.1])
    wall.apply_translation([0.83 + 0.0875, 2.39, 0.05])
    world.obstacles["wall"] = wall
    return world


def test_swing_through_a_wall_is_replanned_in_joint_space(robot):
    world = bump_world()
    # maps without the wall: the arc is not raised over it, so only collision checking sees it
    flat = FlatWorld(
        name="flat", region=list(world.region), start=list(world.start), goal=list(world.goal)
    ).build()
    height = TrimeshHeightMapper(resolution=0.05).build(flat)
    maps = TerrainMaps(height, gradient_map(height), height, None)
    plan = straight_crawl(height, robot.spec.base_state, world.start, 0.175)
    plan = dataclasses.replace(
        plan, legs=plan.legs[:1], stances=plan.stances[:1], indices=plan.indices[:2]
    )
    assert plan.legs[0] == 3
    results = {}
    for cspace in ("none", "ompl"):
        collision = PybulletChecker(robot, world)
        try:
            gait = CrawlGait(cspace_planner=cspace, step_height=0.04, cspace={"time_limit_s": 2.0})
            results[cspace] = gait.run(plan, maps, robot, collision)
        finally:
            collision.close()
    straight, planned = results["none"], results["ompl"]
    assert straight.env_collision.any()
    assert not planned.env_collision.any() and not planned.self_collision.any()
    assert planned.extras["cspace_paths"] == 1
    assert planned.ik_ok.all()
    # the planned swing still lifts off where the plan starts and lands where it ends
    np.testing.assert_allclose(planned.feet[-1], plan.stances[0], atol=1e-3)
