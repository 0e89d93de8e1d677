"""The crawl on terraces, beside block faces and on ramps (issue 15), with known answers.

Hand-made footstep plans, so the gait is tested on its own (no body or step planner).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quadnav.collision.pybullet_backend import PybulletChecker
from quadnav.gait.crawl import CrawlGait
from quadnav.gait.hand_plan import straight_crawl
from quadnav.gait.swing import swing_arc
from quadnav.planning.steps.base import FootstepPlan
from tests.gait.gait_worlds import world_and_maps


def walk(robot, world, maps, plan, **gait):
    collision = PybulletChecker(robot, world)
    try:
        return CrawlGait(**gait).run(plan, maps, robot, collision)
    finally:
        collision.close()


def assert_clean(motion):
    assert motion.ik_ok.all(), f"{np.count_nonzero(~motion.ik_ok)} IK-failure ticks"
    assert not motion.self_collision.any()
    assert not motion.env_collision.any(), f"{np.count_nonzero(motion.env_collision)} ticks"
    assert motion.stability_margin.min() > 0


@pytest.fixture(scope="module")
def terrace():
    return world_and_maps("step", step_height=0.3, step_x=2.0)


def test_terrace_fixed_torso_height_fails_and_the_chosen_height_walks_it(robot, terrace):
    world, maps = terrace
    # front feet already on the 0.3 m terrace, the back feet below it: 0.1675 m steps put
    # every foothold 8 cm from the edge (1.34 m stance = 8 steps)
    start = (2.0 + 0.08375 - 0.67, world.start[1], 0.0)
    plan = straight_crawl(maps.height, robot.spec.base_state, start, 0.67, step=0.1675)
    assert np.ptp(plan.stances[..., 2]) == pytest.approx(0.3, abs=1e-6)
    # the report's height (terrain under the torso + 0.65 m) leaves the low limbs beyond reach
    fixed = walk(robot, world, maps, plan, torso_height="terrain", cspace_planner="none")
    assert np.count_nonzero(~fixed.ik_ok) > 20
    chosen = walk(robot, world, maps, plan, cspace_planner="none")
    assert_clean(chosen)

    # the report's torso rose to 0.70+ m above the mean foot height (the diagnosis: fails
    # there, ~0.61 m walks); the chosen one stays near the nominal 0.65 m above them
    def above_feet(m):
        return m.torso[:, 2] - m.feet[:, :, 2].mean(axis=1)

    assert above_feet(fixed).max() > 0.7
    assert above_feet(chosen).max() < 0.69


def test_foot_beside_a_block_face_lifts_clear_of_it(robot):
    h, r = 0.2, float(robot.spec.foot_radius)
    world, maps = world_and_maps("step", step_height=h, step_x=2.0)
    base = robot.spec.base_state
    # the front right foot stands 4.5 cm from the face (its sphere touches it, as a foothold
    # 5 cm from an edge does) and steps up onto the block
    torso = np.array([2.0 - 0.045 - base[1, 0], 1.5])
    initial = np.column_stack([torso + base, np.zeros(4)])
    after = initial.copy()
    after[1] = [2.0 + 0.13, initial[1, 1], h]
    plan = FootstepPlan(
        initial=initial,
        legs=np.array([2]),
        stances=after[None],
        indices=np.full((2, 4), -1),
        cost=0.0,
        expansions=0,
        search_s=0.0,
    )
    motion = walk(robot, world, maps, plan, cspace_planner="none", settle=False)
    assert_clean(motion)

    def face_distance(sole: np.ndarray) -> np.ndarray:
        """Sphere centre to the block {x >= 2, z <= h} (positive outside it)."""
        c = sole + np.array([0.0, 0.0, r])
        dx, dz = 2.0 - c[:, 0], c[:, 2] - h
        return np.where(dx > 0, np.hypot(dx, np.maximum(dz, 0.0)), np.maximum(dz, 0.0))

    # the foot never got deeper into the face than it stood (0.5 cm) ...
    feet = motion.feet[:, 1]
    assert face_distance(feet).min() >= 0.045 - 1e-6
    # ... where the report's arc, sideways from the start, cuts into it once airborne
    t = np.linspace(0.0, 1.0, 101)
    old = swing_arc(initial[1], after[1], 0.12, t)
    airborne = old[:, 2] > 0.01
    assert face_distance(old[airborne]).min() < 0.045 - 0.01


@pytest.mark.parametrize("yaw_deg", [0.0, 30.0])
def test_ramp_start_of_15_degrees_is_walked_cleanly(robot, yaw_deg):
    world, maps = world_and_maps("ramp", slope_deg=15.0, yaw_deg=yaw_deg)
    plan = straight_crawl(maps.height, robot.spec.base_state, world.start, 0.35)
    # the feet start 0.3-0.36 m apart in height: the report's 0.30 m spread rule refused it
    assert np.ptp(plan.initial[:, 2]) > 0.3
    fixed = walk(robot, world, maps, plan, torso_height="terrain")
    assert np.count_nonzero(~fixed.ik_ok) > 20
    motion = walk(robot, world, maps, plan)
    assert_clean(motion)
    assert motion.flags == ()


@pytest.mark.parametrize(
    "shift_clean, failures, walked, back",
    [
        (True, 1, 10, 0),  # a swing failed: re-plan from this step's stance
        (False, 1, 10, 1),  # the shift failed: the stance is the trouble, one step back
        (True, 3, 10, 2),  # the third failure of the same step: two steps back
        (False, 3, 10, 3),
        (False, 1, 1, 0),  # the first step: nowhere further back to go
        (True, 9, 4, 3),
    ],
)
def test_the_closed_loop_replans_further_back_when_a_stance_keeps_failing(
    shift_clean, failures, walked, back
):
    # on terraces a stance across three treads failed its shift; re-planning that step's
    # landing again and again (the new plans kept the stance) spent all ten re-plans
    from quadnav.gait.crawl import replan_start

    assert replan_start(shift_clean, failures, walked) == back


@pytest.mark.parametrize(
    "slope_deg, limit, tilt_deg",
    [
        (59.3, 0.6, math.degrees(0.6)),  # a block's corner: clipped to 34 deg
        (59.3, None, 59.3),  # the report's: normal to whatever the map says
        (10.0, 0.6, 10.0),  # a real slope: normal to it
    ],
)
def test_a_foot_on_a_blocks_edge_is_not_turned_past_its_tilt_limit(slope_deg, limit, tilt_deg):
    # at a 0.23 m block's corner the height map's gradient tilts 59 deg; a limb asked to turn
    # its foot that far failed its IK for 100+ ticks (blocks seed 6)
    from types import SimpleNamespace

    from quadnav.maps.grid_map import GridMap

    g = math.tan(math.radians(slope_deg)) / math.sqrt(2.0)
    grad = GridMap.from_region((0, 0, 1, 1), 0.1, fill=0.0, layers=("x", "y"), name="gradient")
    grad.data[..., 0], grad.data[..., 1] = g, -g
    maps = SimpleNamespace(gradient=grad)
    quat = CrawlGait(max_foot_tilt_rad=limit)._foot_quat(
        maps, np.array([0.5, 0.5, 0.0]), 0.3, np.eye(3)
    )
    sole_normal = Rotation.from_quat(quat).apply([0.0, 0.0, 1.0])
    assert math.degrees(math.acos(sole_normal[2])) == pytest.approx(tilt_deg, abs=1e-6)
    # it still leans the way the ground falls
    assert sole_normal[0] < 0 < sole_normal[1]
