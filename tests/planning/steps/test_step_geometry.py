"""Known answers for the step planner's geometry: torso, validity, support margin, path."""

from __future__ import annotations

import numpy as np
import pytest
from step_fixtures import BASE, make_reach

from quadnav.planning.steps.path_track import PathTrack
from quadnav.planning.steps.stability import support_margin, triangle_margin
from quadnav.planning.steps.torso_estimate import base_state_feet, estimate_torso
from quadnav.planning.steps.validity import invalid_reasons, kinematically_valid, segments_cross

SQUARE = np.array(BASE)


def test_torso_of_a_rotated_base_state_is_its_pose():
    poses = np.array([[1.0, -2.0, 0.0], [0.5, 0.5, 0.7], [-3.0, 1.0, -2.5]])
    feet = base_state_feet(SQUARE, poses)
    assert feet.shape == (3, 4, 2)
    np.testing.assert_allclose(estimate_torso(feet), poses, atol=1e-12)


def test_torso_yaw_follows_the_back_to_front_vectors():
    feet = SQUARE.copy()
    feet[0] += (0.0, 0.2)  # front left moved left: v_l turns left, v_r unchanged
    yaw = estimate_torso(feet)[2]
    assert yaw == pytest.approx(np.arctan2(0.2, 2 * 1.34))


def test_segments_cross_known_answers():
    a, b = np.array([0.0, 0.0]), np.array([1.0, 1.0])
    assert segments_cross(a, b, np.array([0.0, 1.0]), np.array([1.0, 0.0]))
    assert not segments_cross(a, b, np.array([2.0, 0.0]), np.array([3.0, 0.0]))
    assert segments_cross(a, b, np.array([1.0, 1.0]), np.array([2.0, 0.0]))  # touching counts


def test_base_state_is_valid_and_a_crossed_state_is_not():
    reach = make_reach()
    assert kinematically_valid(SQUARE, reach.pair_distance)
    crossed = SQUARE.copy()
    crossed[[0, 1]] = crossed[[1, 0]]  # front feet swapped: the left and right segments cross
    assert invalid_reasons(crossed, reach.pair_distance)["crossed"]
    assert not kinematically_valid(crossed, reach.pair_distance)
    # the crossing rule rejects it on its own, whatever the distance ranges allow
    anything = np.zeros((4, 4, 2))
    anything[..., 1] = 10.0
    assert kinematically_valid(SQUARE, anything)
    assert not kinematically_valid(crossed, anything)


def test_a_stretched_state_is_rejected_by_distance():
    reach = make_reach()
    stretched = SQUARE.copy()
    stretched[0, 0] += 0.5  # front left 0.5 m ahead: front-back 1.84 m > 1.6 m
    reasons = invalid_reasons(stretched, reach.pair_distance)
    assert reasons["distance"] and not reasons["crossed"]
    assert not kinematically_valid(stretched, reach.pair_distance)
    squeezed = SQUARE.copy()
    squeezed[[0, 3], 1] -= 0.4  # left feet 0.4 m inwards: left-right 0.82 m < 1.0 m
    assert not kinematically_valid(squeezed, reach.pair_distance)


def test_a_mirror_image_stance_is_rejected():
    reach = make_reach()
    mirrored = SQUARE * (1.0, -1.0)  # left feet on the right: no crossing, same distances
    reasons = invalid_reasons(mirrored, reach.pair_distance)
    assert reasons["mirrored"] and not reasons["crossed"] and not reasons["distance"]


def test_validity_is_vectorised():
    reach = make_reach()
    many = np.repeat(SQUARE[None], 5, axis=0)
    many[1, 0, 0] += 0.5
    many[3, [0, 1]] = many[3, [1, 0]]
    np.testing.assert_array_equal(kinematically_valid(many, reach.pair_distance), [1, 0, 1, 0, 1])


def test_triangle_margin_known_answers():
    tri = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]])
    assert triangle_margin(np.array([1.0, 1.0]), tri) == pytest.approx(1.0)  # incentre, inradius 1
    assert triangle_margin(np.array([1.0, -0.5]), tri) == pytest.approx(-0.5)
    assert triangle_margin(np.array([1.0, 1.0]), tri[::-1]) == pytest.approx(
        1.0
    )  # either orientation


def test_square_stance_margin_is_zero_at_the_centre_and_positive_at_the_support_centroid():
    # back right swings: support FL, FR, BL, whose hypotenuse FR-BL passes the centre
    assert support_margin(SQUARE, 3, np.zeros(2)) == pytest.approx(0.0, abs=1e-12)
    centroid = SQUARE[[0, 1, 3]].mean(axis=0)
    altitude = 1.34 * 1.22 / np.hypot(1.34, 1.22)
    assert support_margin(SQUARE, 3, centroid) == pytest.approx(altitude / 3)


def test_path_track_projects_and_clamps():
    track = PathTrack(np.array([[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [2.0, 2.0, np.pi / 2]]))
    assert track.length == pytest.approx(4.0)
    assert track.project(np.array([1.0, 0.3])) == pytest.approx(1.0)
    assert track.project(np.array([2.5, 1.0])) == pytest.approx(3.0)
    np.testing.assert_allclose(track.pose_at(3.0), [2.0, 1.0, np.pi / 4])
    np.testing.assert_allclose(track.pose_at(9.0), [2.0, 2.0, np.pi / 2])
    single = PathTrack(np.array([[1.0, 1.0, 0.3]]))
    np.testing.assert_allclose(single.pose_at(single.project(np.zeros(2)) + 0.2), [1.0, 1.0, 0.3])


def test_torso_can_shift_agrees_with_the_gaits_support_region():
    """Where the check says yes, the crawl's own region (support triangle shrunk by the
    margin, intersected with the five range circles) is non-empty; a landing far out of
    range is refused; and most feasible moves are found (the grid misses only slivers)."""
    from quadnav.gait.support_region import fit_torso_xy_yaw, torso_target
    from quadnav.planning.steps.validity import torso_can_shift

    rng = np.random.default_rng(4)
    base = np.array([[0.67, 0.61], [0.67, -0.61], [-0.67, -0.61], [-0.67, 0.61]])
    radii, margin = np.full(4, 0.3), 0.05
    said, region = [], []
    for _ in range(300):
        feet = base + rng.normal(0.0, 0.08, (4, 2))
        leg = int(rng.integers(1, 5))
        land = feet[leg - 1] + rng.normal(0.0, 0.25, 2)
        after = feet.copy()
        after[leg - 1] = land
        _, yaw = fit_torso_xy_yaw(after, base)
        ok = torso_can_shift(feet, leg, land[None], np.array([yaw]), base, radii, margin)[0]
        z = np.zeros((4, 1))
        target = torso_target(
            np.hstack([feet, z]), np.hstack([after, z]), leg, yaw, base, radii, margin
        )
        said.append(ok)
        region.append(not target.empty)
    said, region = np.array(said), np.array(region)
    assert not np.any(said & ~region)  # never a yes the gait cannot serve
    assert said.sum() >= 0.8 * region.sum() and 0 < region.sum() < len(region)
    far = torso_can_shift(base, 3, base[2:3] + [3.0, 0.0], np.zeros(1), base, radii, margin)
    assert not far[0]


def test_mean_rate_to_go_of_a_path_with_a_costly_end():
    """A 4 m path, 0.1 per metre up to 2.9 m and 1.0 from 3.0 m (linear in between): the
    rest of the path costs 0.1 * 2.9 + 0.055 + 1.0 from the start, 0.1 * 0.9 + 0.055 + 1.0
    from 2 m; beyond 3 m the mean is 1.0, and at the end it is the end's rate."""
    xs = np.round(np.arange(0.0, 4.0001, 0.1), 10)
    track = PathTrack(np.column_stack([xs, np.zeros_like(xs), np.zeros_like(xs)]))
    rate = np.where(xs < 2.95, 0.1, 1.0)
    mean = track.mean_rate_to_go(rate)
    at = {s: float(np.interp(s, track.dense_s, mean)) for s in (0.0, 2.0, 3.5, 4.0)}
    assert at[0.0] == pytest.approx((0.29 + 0.055 + 1.0) / 4.0)
    assert at[2.0] == pytest.approx((0.09 + 0.055 + 1.0) / 2.0)
    assert at[3.5] == pytest.approx(1.0) and at[4.0] == pytest.approx(1.0)


def test_torso_can_shift_refuses_a_move_out_of_3d_reach():
    """A square stance on flat ground, the back-right foot landing 0.2 m further back and
    0.3 m below the others (a foot far below): the 2-D check (circles at nominal height)
    accepts it. In 3-D the torso tilts at most 0.35 rad towards the plane of the five feet,
    the landing stays 0.16 m below that plane and the lifted foot's old place 0.13 m above,
    and their circles shrink (r sqrt(1 - (dz / 0.25)^2): 0.30 -> 0.23 and 0.26 m) until no
    torso point of the support triangle lies in all five. The same landing 0.1 m below the
    others passes both."""
    from quadnav.planning.steps.validity import plane_offsets_moved, torso_can_shift
    from quadnav.robot.reach_model import effective_range_radius

    base = np.array(BASE)
    radii, margin, vrange = np.full(4, 0.3), 0.05, 0.25
    feet = np.column_stack([base, np.zeros(4)])
    land = np.array([[-0.87, -0.61, -0.3], [-0.87, -0.61, -0.1]])
    yaw = np.zeros(2)
    flat2d = torso_can_shift(feet[:, :2], 3, land[:, :2], yaw, base, radii, margin, 0.03)
    in3d = torso_can_shift(feet, 3, land, yaw, base, radii, margin, 0.03, vrange, 0.35)
    assert flat2d.tolist() == [True, True]
    assert in3d.tolist() == [False, True]
    dz = plane_offsets_moved(feet, land[:1], 0.35)[0]
    np.testing.assert_allclose(dz[[2, 4]], [0.129, -0.156], atol=2e-3)
    shrunk = effective_range_radius(radii[[0, 1, 2, 3, 2]], dz, vrange)
    np.testing.assert_allclose(shrunk[[2, 4]], [0.257, 0.234], atol=2e-3)


def test_torso_can_shift_in_3d_agrees_with_the_gaits_support_region():
    """As the 2-D agreement test, on feet up to ~0.2 m off level: the gait's torso_target
    with the same 3-D circles (its plane_offsets of the five feet, the same tilt bound and
    vertical range) is non-empty wherever the check says yes."""
    import inspect

    from quadnav.gait import support_region
    from quadnav.planning.steps.validity import torso_can_shift

    if "vertical_offset" not in inspect.signature(support_region.torso_target).parameters:
        pytest.skip("the gait's torso_target has no 3-D circles yet")
    rng = np.random.default_rng(5)
    base = np.array([[0.67, 0.61], [0.67, -0.61], [-0.67, -0.61], [-0.67, 0.61]])
    radii, margin, vrange, tilt = np.full(4, 0.3), 0.05, 0.25, 0.35
    said, region = [], []
    for _ in range(300):
        feet = np.column_stack([base + rng.normal(0.0, 0.08, (4, 2)), rng.normal(0, 0.1, 4)])
        leg = int(rng.integers(1, 5))
        land = feet[leg - 1] + np.append(rng.normal(0.0, 0.2, 2), rng.normal(0.0, 0.15))
        after = feet.copy()
        after[leg - 1] = land
        _, yaw = support_region.fit_torso_xy_yaw(after[:, :2], base)
        ok = torso_can_shift(
            feet, leg, land[None], np.array([yaw]), base, radii, margin, 0.0, vrange, tilt
        )[0]
        dz = support_region.plane_offsets(np.vstack([feet, land]), tilt)
        target = support_region.torso_target(
            feet, after, leg, yaw, base, radii, margin, vertical_offset=dz, vertical_range=vrange
        )
        said.append(ok)
        region.append(not target.empty)
    said, region = np.array(said), np.array(region)
    assert not np.any(said & ~region)  # never a yes the gait cannot serve
    assert said.sum() >= 0.8 * region.sum() and 0 < region.sum() < len(region)
