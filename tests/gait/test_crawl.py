"""The crawl gait on whole (small) worlds with the robosimian model and a real collision backend."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from quadnav.errors import ConfigError
from quadnav.gait.crawl import CrawlGait
from quadnav.gait.hand_plan import straight_crawl
from quadnav.gait.support_region import polygon_of, stability_margins


def collision_checker(robot, world):
    from quadnav.collision.pybullet_backend import PybulletChecker

    return PybulletChecker(robot=robot, world=world)


def test_torso_target_inside_support_triangle_for_every_step_of_the_flat_world(robot, flat):
    world, maps = flat
    plan = straight_crawl(maps.height, robot.spec.base_state, world.start, 7.0)
    gait = CrawlGait()
    points = gait.waypoints(plan, maps, robot)
    assert len(points) == plan.n_steps + 2  # start, one per step, settle
    for point in points[1:-1]:
        stay = [i for i in range(4) if i != point.leg - 1]
        triangle = polygon_of(plan.before(point.step)[stay, :2])
        assert not point.target.empty
        margin = stability_margins(point.centre[None, :2], triangle)[0]
        assert margin >= robot.spec.support_margin - 1e-9, point.step  # gait null: the robot
        # flat ground: the height chosen from the feet stays near the nominal height (a
        # torso shifted towards the support triangle sinks a little to ease the far limb)
        assert point.centre[2] == pytest.approx(robot.spec.nominal_height, abs=0.05)
    # the settle puts the torso back over the final stance, 7 m down the road
    assert points[-1].centre[0] == pytest.approx(world.start[0] + 7.0, abs=1e-6)


@pytest.mark.parametrize("rotation", ["optimise", "fixed"])
def test_flat_crawl_is_feasible_collision_free_and_stable(robot, flat, rotation):
    world, maps = flat
    plan = straight_crawl(maps.height, robot.spec.base_state, world.start, 0.175)  # one cycle
    collision = collision_checker(robot, world)
    try:
        motion = CrawlGait(torso_rotation=rotation).run(plan, maps, robot, collision)
    finally:
        collision.close()
    n = motion.n_ticks
    assert motion.torso.shape == (n, 7) and motion.joints.shape == (n, len(robot.joint_names))
    assert motion.feet.shape == (n, 4, 3) and motion.stance.shape == (n, 4)
    assert motion.ik_ok.all()
    assert not motion.self_collision.any()
    assert not motion.env_collision.any()
    assert motion.stability_margin.min() > 0
    assert motion.flags == ()
    assert set(motion.step_index) == set(range(plan.n_steps))
    # commanded feet are reached: FK of the solved joints puts the soles on the targets
    for i in range(0, n, 97):
        np.testing.assert_allclose(
            robot.foot_positions(motion.torso[i], motion.joints[i]), motion.feet[i], atol=1e-3
        )
    # each foot is in the air for one swing per step, and lands where the plan says
    assert (~motion.stance).sum(axis=0).min() > 0
    np.testing.assert_allclose(motion.feet[-1], plan.stances[-1], atol=1e-9)
    # the swing foot peaks at the step height above flat ground
    assert motion.feet[:, :, 2].max() == pytest.approx(0.12, abs=2e-3)
    # the rotation rate bound holds per tick
    from scipy.spatial.transform import Rotation

    r = Rotation.from_quat(motion.torso[:, 3:])
    rate = (r[1:] * r[:-1].inv()).magnitude() / motion.dt
    assert rate.max() <= 0.5 + 1e-6


def test_infeasible_step_counts_ik_failures_and_does_not_raise(robot, flat):
    world, maps = flat
    plan = straight_crawl(maps.height, robot.spec.base_state, world.start, 0.175)
    # the second step (leg 2) lands 2 m out to the side, far out of reach; the plan ends there
    k = 1
    leg = plan.legs[k]
    stances = plan.stances[: k + 1].copy()
    stances[k, leg - 1, 1] -= 2.0
    plan = dataclasses.replace(
        plan, legs=plan.legs[: k + 1], stances=stances, indices=plan.indices[: k + 2]
    )
    collision = collision_checker(robot, world)
    try:
        gait = CrawlGait(cspace_planner="none", settle=False, swing_duration_s=0.3)
        motion = gait.run(plan, maps, robot, collision)
    finally:
        collision.close()
    failures = ~motion.ik_ok
    assert failures.sum() > 0
    assert failures[motion.step_index < k].sum() == 0  # the steps before it were fine
    # a failed tick takes the solver's best effort: the stance feet stay on their footholds
    # (keeping the previous joints while the torso moved on dragged them through the ground)
    for i in np.flatnonzero(failures)[::25]:
        fk = robot.foot_positions(motion.torso[i], motion.joints[i])
        stay = [j for j in range(4) if j != leg - 1]
        np.testing.assert_allclose(fk[stay], motion.feet[i][stay], atol=2e-3)
    assert any("empty support region" in f for f in motion.flags)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("rate_hz", 0),
        ("step_height", -0.1),
        ("torso_rotation", "spin"),
        ("cspace_planner", "rrt"),
        ("com", "x"),
    ],
)
def test_bad_parameters_name_the_key(key, value):
    with pytest.raises(ConfigError, match=f"gait.{key}={value}"):
        CrawlGait(**{key: value})


def test_per_distance_swing_height_is_a_factor_on_the_step_distance():
    """The report's code: h 4 d (D - d) / D, an apex of h D (0.35 x 0.175 m = 0.061 m), where
    quadnav's default takes step_height as the apex itself (capped by max_step_height)."""
    from quadnav.gait.crawl import CrawlGait
    from quadnav.maps.grid_map import GridMap
    from quadnav.maps.report_cost import ReportCostModel
    from quadnav.maps.terrain import terrain_maps

    flat = terrain_maps(GridMap.from_region((0, 0, 2, 2), 0.02, fill=0.0), ReportCostModel())
    p0, pf = np.array([0.5, 1.0, 0.0]), np.array([0.675, 1.0, 0.0])
    code = CrawlGait(step_height=0.35, swing_height="per_distance")
    assert code._lift(flat, p0, pf, 0.35, 0.05) == pytest.approx(0.35 * 0.175)
    assert CrawlGait(step_height=0.35)._lift(flat, p0, pf, 0.35, 0.05) == pytest.approx(0.3)
    with pytest.raises(ConfigError, match="gait.swing_height='x': must be one of apex"):
        CrawlGait(swing_height="x")
