"""OMPL's body planner on the same worlds: valid, seeded, and failing cleanly."""

from __future__ import annotations

import math

import numpy as np
import pytest
from body_worlds import BASE, GOAL, REGION, START, feet_heights, real_world_maps
from omegaconf import OmegaConf

from quadnav.app.config import build
from quadnav.errors import ConfigError, StageFailure
from quadnav.paths import CONF_DIR
from quadnav.planning.body.base import BodyPlanner
from quadnav.planning.body.ompl_planner import OmplBodyPlanner, OmplBodyPlannerConfig


def assert_valid(maps, path, start, goal):
    trav = OmplBodyPlannerConfig().traversability(maps, BASE)  # the planner's own test
    p = path.poses
    assert np.all(np.isfinite(trav.cost(p[:, 0], p[:, 1], p[:, 2])))
    np.testing.assert_allclose(p[0], start, atol=1e-9)
    np.testing.assert_allclose(p[-1], goal, atol=1e-9)
    assert np.max(np.linalg.norm(np.diff(p[:, :2], axis=0), axis=1)) <= 0.1 + 1e-6
    assert np.isfinite(path.cost)


def test_option_file_builds():
    root = OmegaConf.create(
        {"seed": 3, "body": OmegaConf.load(CONF_DIR / "planner/body/ompl.yaml")}
    )
    planner = build(root.body, BodyPlanner, "planner/body")
    assert isinstance(planner, OmplBodyPlanner) and planner.cfg.seed == 3
    with pytest.raises(ConfigError, match="planner.body.planner=FMTx"):
        OmplBodyPlanner(planner="FMTx")


def test_flat_world(flat_maps):
    path = OmplBodyPlanner(seed=1).plan(flat_maps, REGION, BASE, START, GOAL)
    assert_valid(flat_maps, path, START, GOAL)
    assert path.length_m < 7.0 * 1.1  # simplified: close to the straight line


@pytest.mark.parametrize("planner", ["RRTConnect", "RRTstar"])
def test_obstacle_world_goes_around(obstacle_maps, planner):
    kw = {"time_limit_s": 2.0} if planner != "RRTConnect" else {}
    path = OmplBodyPlanner(planner=planner, seed=2, **kw).plan(
        obstacle_maps, REGION, BASE, START, GOAL
    )
    assert_valid(obstacle_maps, path, START, GOAL)
    assert np.all(feet_heights(obstacle_maps, path.poses) < 0.2)


def test_same_seed_same_path(obstacle_maps):
    a = OmplBodyPlanner(seed=5).plan(obstacle_maps, REGION, BASE, START, GOAL)
    b = OmplBodyPlanner(seed=5).plan(obstacle_maps, REGION, BASE, START, GOAL)
    np.testing.assert_array_equal(a.poses, b.poses)


def test_walled_goal_is_no_body_path(walled_maps):
    with pytest.raises(StageFailure, match="time_limit_s=0.2") as info:
        OmplBodyPlanner(time_limit_s=0.2).plan(
            walled_maps, (0.0, 0.0, 4.0, 4.0), BASE, (1.0, 2.0, 0.0), (3.0, 2.0, 0.0)
        )
    assert info.value.status == "no_body_path"


def test_invalid_goal(obstacle_maps):
    with pytest.raises(StageFailure) as info:
        OmplBodyPlanner().plan(obstacle_maps, REGION, BASE, START, (4.0, 2.0, 0.0))
    assert info.value.status == "invalid_goal"


@pytest.mark.parametrize("name", ["flat", "obstacle"])
def test_built_in_worlds(name):
    world, maps = real_world_maps(name)
    path = OmplBodyPlanner(seed=0).plan(maps, world.region, BASE, world.start, world.goal)
    assert_valid(maps, path, world.start, world.goal)
    assert np.all(feet_heights(maps, path.poses) < np.nanmin(maps.height.data) + 0.2)
    straight = math.dist(world.start[:2], world.goal[:2])
    if name == "flat":  # simplified to the straight line
        assert path.length_m == pytest.approx(straight, rel=1e-6)
    else:  # around box_a (7.63 m at seed 0), and simplified: no wandering
        assert straight * 1.02 < path.length_m < straight * 1.25
