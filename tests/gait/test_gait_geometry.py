"""Known answers for the gait's geometry: swing arc, foot orientation, slerp, support region."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from shapely.geometry import Polygon

from quadnav.gait.orientation import (
    REPORT_UPRIGHT,
    foot_rotations,
    slerp,
    surface_normals,
    tilt_to_normal,
)
from quadnav.gait.support_region import (
    fit_torso_xy_yaw,
    polygon_of,
    rot2,
    stability_margins,
    torso_target,
)
from quadnav.gait.swing import ACROSS, LIFT, LOWER, lift_clearance, lifted_arc, swing_arc

BASE = np.array([[0.67, 0.61], [0.67, -0.61], [-0.67, -0.61], [-0.67, 0.61]])


def test_swing_arc_end_points_and_apex_on_flat_ground():
    p0, pf = np.array([0.3, 0.2, 0.0]), np.array([0.475, 0.2, 0.0])
    t = np.linspace(0, 1, 101)
    arc = swing_arc(p0, pf, 0.12, t)
    np.testing.assert_allclose(arc[0], p0, atol=1e-12)
    np.testing.assert_allclose(arc[-1], pf, atol=1e-12)
    assert np.argmax(arc[:, 2]) == 50
    assert arc[50, 2] == pytest.approx(0.12)
    np.testing.assert_allclose(arc[50, :2], [0.3875, 0.2])
    # X, Y linear in t
    np.testing.assert_allclose(np.diff(arc[:, 0]), 0.00175)


def test_swing_arc_is_the_reports_formula_with_h_per_metre():
    p0, pf = np.array([0.0, 0.0, 0.1]), np.array([0.3, 0.4, 0.3])
    t = np.linspace(0, 1, 11)
    h = 0.1
    arc = swing_arc(p0, pf, h, t)
    total = 0.5
    dxy = np.hypot(arc[:, 0] - p0[0], arc[:, 1] - p0[1])
    h_report = 4 * h / total
    z = p0[2] + t * (pf[2] - p0[2]) + h_report * dxy * (total - dxy) / total
    np.testing.assert_allclose(arc[:, 2], z, atol=1e-12)


def test_lifted_arc_goes_straight_up_across_and_straight_down():
    p0, pf = np.array([0.3, 0.2, 0.0]), np.array([0.475, 0.2, 0.1])
    tau = np.linspace(0, 1, 201)
    arc, phase = lifted_arc(p0, pf, 0.12, tau)
    np.testing.assert_allclose(arc[0], p0, atol=1e-12)
    np.testing.assert_allclose(arc[-1], pf, atol=1e-12)
    assert list(np.unique(phase)) == [LIFT, ACROSS, LOWER]
    assert np.all(np.diff(phase) >= 0)  # one lift, one crossing, one descent
    # no sideways motion while lifting or lowering, no height change while crossing
    assert np.abs(arc[phase == LIFT, :2] - p0[:2]).max() < 1e-12
    assert np.abs(arc[phase == LOWER, :2] - pf[:2]).max() < 1e-12
    assert np.abs(arc[phase == ACROSS, 2] - 0.22).max() < 1e-9  # higher foothold + lift
    assert arc[:, 2].max() == pytest.approx(0.22)


def test_lift_clears_the_terrain_within_the_foot_radius_and_is_bounded():
    p0, pf = np.zeros(3), np.array([0.2, 0.0, 0.0])
    # flat: the report's apex, step height above the chord's midpoint
    assert lift_clearance(p0, pf, 0.08, np.zeros(11), 0.05, 0.4) == pytest.approx(0.08)
    # a bump 0.15 m high near the path: crossed 0.05 m above it
    assert lift_clearance(p0, pf, 0.08, np.r_[np.zeros(5), 0.15, np.zeros(5)], 0.05, 0.4) == (
        pytest.approx(0.20)
    )
    # a step down 0.3 m: no first climb of a full step height above the higher foothold
    low = np.array([0.2, 0.0, -0.3])
    assert lift_clearance(p0, low, 0.12, np.zeros(11), 0.05, 0.4) == pytest.approx(0.05)
    # never above max_height
    assert lift_clearance(p0, pf, 0.08, np.full(11, 1.0), 0.05, 0.3) == pytest.approx(0.3)


def test_foot_normal_on_a_plane_of_known_slope():
    slope = np.deg2rad(20.0)
    gx = np.tan(slope)  # h = x tan(20°): the normal leans back, towards -x
    n = surface_normals(gx, 0.0)
    np.testing.assert_allclose(n, [-np.sin(slope), 0.0, np.cos(slope)], atol=1e-12)
    r = tilt_to_normal(gx, 0.0)
    np.testing.assert_allclose(r.apply([0, 0, 1])[0], n, atol=1e-12)
    assert r.magnitude()[0] == pytest.approx(slope)
    # the sole direction that is world -z on flat ground becomes -n on the slope
    upright = Rotation.from_matrix(REPORT_UPRIGHT)
    sole_local = upright.inv().apply([0, 0, -1])
    foot = foot_rotations(gx, 0.0, yaw=0.0)
    np.testing.assert_allclose(foot.apply(sole_local)[0], -n, atol=1e-12)
    # flat ground: R = U (report) up to the heading
    np.testing.assert_allclose(
        foot_rotations(0.0, 0.0, 0.0).as_matrix()[0], REPORT_UPRIGHT, atol=1e-12
    )


def test_report_upright_is_a_rotation():
    assert np.linalg.det(REPORT_UPRIGHT) == pytest.approx(1.0)
    np.testing.assert_allclose(REPORT_UPRIGHT @ [1, 0, 0], [0, 0, 1])


def test_slerp_known_rotations():
    q0 = Rotation.identity().as_quat()
    q1 = Rotation.from_euler("z", 90, degrees=True).as_quat()
    q = slerp(q0, q1, np.array([0.0, 0.5, 1.0]))
    expect = Rotation.from_euler("z", [[0], [45], [90]], degrees=True)
    assert np.all((Rotation.from_quat(q) * expect.inv()).magnitude() < 1e-12)
    # the shortest way round: 350° about x is -10°, half of it is -5°
    q2 = Rotation.from_euler("x", 350, degrees=True).as_quat()
    mid = Rotation.from_quat(slerp(q0, q2, np.array([0.5])))
    assert mid.as_euler("xyz", degrees=True)[0, 0] == pytest.approx(-5.0)


def test_fit_torso_recovers_pose():
    yaw, c = 0.3, np.array([1.0, -2.0])
    feet = BASE @ rot2(yaw).T + c
    xy, got = fit_torso_xy_yaw(feet, BASE)
    np.testing.assert_allclose(xy, c, atol=1e-12)
    assert got == pytest.approx(yaw)


def test_torso_target_inside_support_triangle():
    before = np.column_stack([BASE, np.zeros(4)])
    after = before.copy()
    after[2, 0] += 0.175  # leg 3 steps forward
    target = torso_target(before, after, 3, 0.0, BASE, np.full(4, 0.25), margin=0.05)
    assert not target.empty
    tri = polygon_of(before[[0, 1, 3], :2])
    assert stability_margins(target.xy[None], tri)[0] >= 0.05 - 1e-9
    # the moving foot is back right, so the torso leans front left
    assert target.xy[0] > 0 and target.xy[1] > 0


def test_empty_region_falls_back_and_says_so():
    before = np.column_stack([BASE, np.zeros(4)])
    after = before.copy()
    after[2, 0] += 3.0  # a landing far out of every range circle
    target = torso_target(before, after, 3, 0.0, BASE, np.full(4, 0.2), margin=0.05)
    assert target.empty
    tri = polygon_of(before[[0, 1, 3], :2])
    assert stability_margins(target.xy[None], tri)[0] > 0


def test_stability_margin_sign():
    square = Polygon([(0, 0), (1, 0), (1, 1), (0, 1)])
    m = stability_margins(np.array([[0.5, 0.5], [0.9, 0.5], [1.2, 0.5], [0.5, -0.3]]), square)
    np.testing.assert_allclose(m, [0.5, 0.1, -0.2, -0.3], atol=1e-12)


def test_joint_space_planner_goes_around_a_wall():
    from quadnav.gait.cspace import JointSpacePlanner

    def free(x):  # a wall across the straight line between the end points
        return not (abs(x[0]) < 0.2 and x[1] < 0.6)

    planner = JointSpacePlanner("rrtconnect", time_limit_s=2.0, resolution=0.005)
    path = planner.plan(
        np.array([-0.5, 0.0]), np.array([0.5, 0.0]), -np.ones(2), np.ones(2), free, 60
    )
    assert path is not None and path.shape == (60, 2)
    np.testing.assert_allclose(path[0], [-0.5, 0.0])
    np.testing.assert_allclose(path[-1], [0.5, 0.0])
    dense = np.concatenate(
        [np.linspace(a, b, 20) for a, b in zip(path[:-1], path[1:], strict=True)]
    )
    assert all(free(x) for x in dense)
    assert path[:, 1].max() >= 0.6


def test_rpy_matrices_match_scipy():
    from quadnav.gait.torso_rotation import rpy_matrices

    rpy = np.random.default_rng(0).uniform(-1, 1, (20, 3))
    np.testing.assert_allclose(
        rpy_matrices(rpy), Rotation.from_euler("xyz", rpy).as_matrix(), atol=1e-12
    )


def test_torso_pose_rolls_with_a_side_slope_and_bounds_the_change(robot):
    from quadnav.gait.torso_rotation import TorsoPose, TorsoRotation
    from quadnav.robot.reach_model import reach_band

    band = reach_band(robot)
    roll = 0.45  # the feet lie on a plane rolled 26 deg about the heading
    tilt = Rotation.from_euler("x", roll)
    feet = tilt.apply(np.column_stack([BASE, -0.65 * np.ones(4)]))
    rots = np.broadcast_to(tilt.as_matrix(), (4, 3, 3))
    limbs = np.arange(1, 5)

    def pose(rotation: TorsoRotation, previous=None):
        chooser = TorsoPose(rotation, 0.3, 4.0, 0.1, 0.01, 0.3)  # a target no pose meets
        return chooser.choose(np.zeros(2), 0.0, 0.0, previous, feet, rots, limbs, band)

    _, level, level_slack = pose(TorsoRotation("fixed"))
    np.testing.assert_allclose(level, [0.0, 0.0, 0.0])
    _, rpy, slack = pose(TorsoRotation("optimise", max_change_rad=0.5, smoothness=0.0))
    # the torso rolls most of the way with the feet (the range-ellipsoid model gave about
    # half the roll that was best), and every limb gains reach
    assert 0.25 < rpy[0] < roll and abs(rpy[1]) < 0.02 and abs(rpy[2]) < 0.02
    assert slack > level_slack + 0.04
    # the change per waypoint is bounded
    small = TorsoRotation("optimise", max_change_rad=0.05, smoothness=0.0)
    _, rpy, _ = pose(small, previous=np.zeros(4))
    assert rpy[0] == pytest.approx(0.05)
