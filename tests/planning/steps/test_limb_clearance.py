"""Limb clearance: the step planner's check that a planted limb clears the faces beside its
foot, against the real collision checker on a real box."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from scipy.spatial.transform import Rotation

from quadnav.collision.pybullet_backend import PybulletChecker
from quadnav.maps.grid_map import GridMap
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from quadnav.planning.steps.limb_clearance import LimbClearance
from quadnav.robot.limb_underside import ACROSS, ALONG, PITCHES
from quadnav.robot.model import RobotModel
from quadnav.world.world import World

BOX_HEIGHT = 0.3  # metres: a block that a foot stands beside, taller than the lowest shin


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel("robosimian")


@pytest.fixture(scope="module")
def box_world() -> World:
    ground = trimesh.creation.box(extents=(6.0, 6.0, 0.1))
    ground.apply_translation((0.0, 0.0, -0.05))
    box = trimesh.creation.box(extents=(0.4, 0.4, BOX_HEIGHT))
    box.apply_translation((0.0, 0.0, BOX_HEIGHT / 2))
    return World("box", [ground], (-3.0, -3.0, 3.0, 3.0), (-2, 0, 0), (2, 0, 0), {"box": box})


def _placements(robot: RobotModel, pitches=(0.0,)):
    """Foot 1 at distances from the box's faces all round it, with the robot at two headings
    and the torso at each stance posture the underside covers (the foot off its base-state
    place by ``limb_underside.ALONG`` x ``ACROSS`` step lengths), pitched along its heading
    by each of ``pitches`` (+ nose up) with foot 1 on the plane the torso is parallel to:
    ``(foot (3,), yaw, pitch, torso (7,), gap)``."""
    dl = robot.spec.step_length
    offsets = [(a * dl, b * dl) for a in ALONG for b in ACROSS]
    for yaw in (0.0, 2.0):
        c, s = np.cos(yaw), np.sin(yaw)
        for angle in np.linspace(0.0, 2 * np.pi, 8, endpoint=False):
            for gap in (0.06, 0.1, 0.16, 0.35):
                # a point this far outside the square box, in direction `angle`
                d = np.array([np.cos(angle), np.sin(angle)])
                foot_xy = d * (0.2 / np.max(np.abs(d)) + gap)
                for off in offsets:
                    b = robot.spec.base_state[0] + off
                    torso_xy = foot_xy - np.array([c * b[0] - s * b[1], s * b[0] + c * b[1]])
                    for pitch in pitches:
                        # the plane through the foot rises tan(pitch) per metre ahead: under
                        # the torso's centre it is b[0] tan(pitch) below the foot
                        ground = -b[0] * np.tan(pitch)
                        torso = robot.nominal_torso(*torso_xy, yaw, ground_z=ground)
                        torso[3:] = Rotation.from_euler("ZY", [yaw, -pitch]).as_quat()
                        yield np.array([*foot_xy, 0.0]), yaw, pitch, torso, gap


def test_a_limb_that_touches_the_box_is_never_cleared(robot, box_world):
    """Truth from pybullet: limb 1 (its links above the ankle) touching the box at any of
    the stance postures the underside covers. The check may refuse more (the height map's
    cells, the union of the postures), never less."""
    height = TrimeshHeightMapper(resolution=0.02).build(box_world)
    clearance = LimbClearance(height, robot.reach.underside, margin=0.0)
    checker = PybulletChecker(robot, box_world)
    touched, cleared, far_cleared, far = 0, 0, 0, 0
    try:
        for foot, yaw, _, torso, gap in _placements(robot):
            feet = robot.foot_positions(torso, robot.nominal_q())  # the other feet anywhere
            feet[0] = foot
            ik = robot.ik(torso, feet)
            assert ik.ok
            links = checker.check(torso, ik.q, np.ones(4, dtype=bool)).env_links
            hit = any(
                link.startswith("limb1_") and link not in ("limb1_foot", "limb1_ankle")
                for link in links
            )
            ok = bool(clearance.ok(0, foot[None], np.array([yaw]))[0])
            touched += hit
            cleared += ok
            assert not (hit and ok), f"limb 1 touches the box yet is cleared: gap {gap}, yaw {yaw}"
            if gap >= 0.35:
                far += 1
                far_cleared += ok
    finally:
        checker.close()
    # not vacuous: the shin does touch the box at some placements, and far from it the
    # check clears (nothing within the underside's reach is taller than its points there)
    assert touched >= 10, touched
    assert far_cleared == far
    assert cleared > touched


def test_a_pitched_limb_that_touches_the_box_is_never_cleared(robot, box_world):
    """The same truth with the torso pitched 0.35 rad nose up and down (a terrace climbed or
    descended, the torso tilted to the plane of its feet): the check at the torso's pitch
    never clears a limb that touches the box, and the level torso's field would have
    cleared some of those (a knee drops over its foot as the torso pitches)."""
    height = TrimeshHeightMapper(resolution=0.02).build(box_world)
    clearance = LimbClearance(height, robot.reach.underside, margin=0.0)
    checker = PybulletChecker(robot, box_world)
    touched, missed_level = 0, 0
    pitched = (PITCHES[0], PITCHES[-1])
    try:
        for foot, yaw, pitch, torso, _ in _placements(robot, pitched):
            feet = robot.foot_positions(torso, robot.nominal_q())  # the other feet anywhere
            feet[0] = foot
            ik = robot.ik(torso, feet)
            if not ik.ok:  # beyond limb 1's reach at this pitch: no stance goes there
                continue
            links = checker.check(torso, ik.q, np.ones(4, dtype=bool)).env_links
            hit = any(
                link.startswith("limb1_") and link not in ("limb1_foot", "limb1_ankle")
                for link in links
            )
            ok = bool(clearance.ok(0, foot[None], np.array([yaw]), None, np.array([pitch]))[0])
            assert not (hit and ok), f"limb 1 touches the box yet is cleared at pitch {pitch}"
            touched += hit
            missed_level += hit and bool(clearance.ok(0, foot[None], np.array([yaw]))[0])
    finally:
        checker.close()
    assert touched >= 10, touched
    assert missed_level > 0  # the pitch matters


def test_the_lean_turns_with_the_heading():
    """laikago's lower legs lean back from the foot to the knee behind it: a 0.15 m wall
    8 cm behind a foot blocks that limb, and the same wall in front of it (the robot turned
    round) does not."""
    laikago = RobotModel("laikago")
    under = laikago.reach.underside
    grid = GridMap.from_region((-1.0, -1.0, 1.0, 1.0), 0.02, fill=0.0, name="height")
    gx, _ = grid.mesh_xy()
    height = grid.with_data(np.where(gx < -0.08, 0.15, 0.0))
    clearance = LimbClearance(height, under, margin=0.0)
    foot = np.zeros((1, 3))
    # the known shape: below the wall's top, the leg reaches more than 8 cm behind the foot
    # and not 2 cm ahead of it
    level = int(under.level_of(np.zeros(1))[0])  # the foot on the plane of the feet
    pitch = int(under.pitch_of(np.zeros(1))[0])  # the torso level
    xy, z = under.xy[0][level][pitch], under.z[0][level][pitch]
    low = z < 0.15
    assert xy[low, 0].min() < -0.1 and xy[low, 0].max() < 0.02
    assert not clearance.ok(0, foot, np.array([0.0]))[0]
    assert clearance.ok(0, foot, np.array([np.pi]))[0]


def test_flat_ground_clears_every_limb_at_any_heading(robot):
    grid = GridMap.from_region((-1.0, -1.0, 1.0, 1.0), 0.02, fill=0.2, name="height")
    clearance = LimbClearance(grid, robot.reach.underside, margin=0.02)
    feet = np.column_stack([np.zeros(8), np.zeros(8), np.full(8, 0.2)])
    for limb in range(4):
        assert clearance.ok(limb, feet, np.linspace(-np.pi, np.pi, 8)).all()


def test_a_foot_below_the_others_has_its_thigh_higher(robot):
    """On a terrace the crawl stands a foot below the plane of the feet with the torso high
    over it: the limb's far points (the thigh, towards the hip) rise by about that offset,
    and a tread 0.45 m above the foot, from 0.3 m out, is clear of it only there (its
    thigh is 0.40 m up at nominal, 0.65 m with the foot 0.26 m below the plane)."""
    under = robot.reach.underside
    levels = under.levels
    level_torso = int(under.pitch_of(np.zeros(1))[0])
    far = [
        float(np.mean(z[level_torso][np.hypot(*xy[level_torso].T) > 0.25]))
        for xy, z in zip(under.xy[0], under.z[0], strict=True)
    ]
    rise = np.diff(far) / np.diff(levels)  # metres of thigh height per metre of foot offset
    assert np.all(rise < -0.6) and np.all(rise > -1.2)
    grid = GridMap.from_region((-1.0, -1.0, 1.0, 1.0), 0.02, fill=0.0, name="height")
    gx, gy = grid.mesh_xy()
    tread = np.where(np.hypot(gx, gy) > 0.3, 0.45, 0.0)  # all round: any heading
    clearance = LimbClearance(grid.with_data(tread), under, margin=0.0)
    foot = np.zeros((1, 3))
    assert clearance.ok(0, foot, np.zeros(1), np.array([levels[0]]))[0]
    assert not clearance.ok(0, foot, np.zeros(1), np.array([0.0]))[0]


def test_the_prefilter_never_changes_the_answer(robot, box_world):
    """The rings' one-lookup pass is only a shortcut: on rough ground (a box, a slope,
    noise) every foothold gets the answer of the point-by-point check."""
    height = TrimeshHeightMapper(resolution=0.02).build(box_world)
    gx, gy = height.mesh_xy()
    rng = np.random.default_rng(3)
    rough = np.nan_to_num(height.data) + 0.12 * gx + rng.normal(0.0, 0.01, gx.shape)
    height = height.with_data(rough)
    clearance = LimbClearance(height, robot.reach.underside, margin=0.02)
    xy = rng.uniform(-1.0, 1.0, size=(600, 2))
    feet = np.column_stack([xy, height.value_at(xy[:, 0], xy[:, 1])])
    yaw = rng.uniform(-np.pi, np.pi, 600)
    offset = rng.uniform(-0.3, 0.3, 600)
    pitch = rng.uniform(-0.4, 0.4, 600)
    clearance_slow = LimbClearance(height, robot.reach.underside, margin=0.02)
    clearance_slow.passed[:] = False  # every foothold checked point by point
    for limb in range(4):
        fast = clearance.ok(limb, feet, yaw, offset, pitch)
        slow = clearance_slow.ok(limb, feet, yaw, offset, pitch)
        assert (fast == slow).all()
        assert 0 < slow.sum() < len(slow)  # both answers occur
