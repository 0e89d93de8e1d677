"""The report-like worlds against the real robot and collision backends: the robot stands
at start and goal without touching anything, and a foot put into a block is a collision."""

from __future__ import annotations

import numpy as np
import pytest
from omegaconf import OmegaConf

from quadnav.app.config import build
from quadnav.collision.base import CollisionChecker
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from quadnav.paths import CONF_DIR
from tests.world.worlds_from_conf import make_world, world_generator

WORLDS = ("blocks", "terraces", "fractal", "cinder_blocks")
BACKENDS = ("pybullet", "fcl")


@pytest.fixture(scope="module")
def robot():
    from quadnav.robot.model import RobotModel

    model = RobotModel("robosimian")
    yield model
    model.close()


def checker(name: str, robot, world) -> CollisionChecker:
    cfg = OmegaConf.load(CONF_DIR / "collision" / f"{name}.yaml")
    return build(cfg, CollisionChecker, "collision", robot=robot, world=world)


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("name", WORLDS)
def test_the_robot_stands_clear_at_start_and_goal(robot, name, backend):
    world = make_world(name, seed=1)
    height = TrimeshHeightMapper(0.02).build(world)
    coll = checker(backend, robot, world)
    try:
        for x, y, yaw in (world.start, world.goal):
            ground = float(height.value_at(x, y))
            torso = robot.nominal_torso(x, y, yaw, ground_z=ground)
            feet = robot.foot_positions(torso, robot.nominal_q())
            assert np.allclose(feet[:, 2], ground, atol=0.06)  # the feet on the pad
            report = coll.check(torso, robot.nominal_q(), np.ones(4, bool))
            assert not report.env_collision and not report.self_collision, (x, y, report)
    finally:
        coll.close()


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_foot_inside_a_block_collides(robot, backend):
    gen = world_generator("blocks", seed=1)
    world = gen.build()
    # the block nearest the middle, robot placed so its front-left foot stands at the
    # block's centre on the floor (z = 0), i.e. inside it
    block = min(gen.blocks(), key=lambda b: np.hypot(b.x - 5.0, b.y - 2.0))
    q = robot.nominal_q()
    probe = robot.foot_positions(robot.nominal_torso(0.0, 0.0, 0.0), q)[0]
    torso = robot.nominal_torso(block.x - probe[0], block.y - probe[1], 0.0)
    assert np.allclose(robot.foot_positions(torso, q)[0, :2], (block.x, block.y))
    coll = checker(backend, robot, world)
    try:
        report = coll.check(torso, q, np.ones(4, bool))
        assert report.env_collision
        assert any("limb1" in link for link in report.env_links), report.env_links
    finally:
        coll.close()
