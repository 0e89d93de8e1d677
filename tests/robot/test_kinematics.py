"""FK and IK known answers for every robot."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.robot.transforms import quat_to_matrix, yaw_quat

ROBOTS = ("robosimian", "laikago", "a1")


@pytest.mark.parametrize("name", ROBOTS)
def test_nominal_fk_puts_feet_at_base_state(models, name):
    m = models(name)
    torso = m.nominal_torso(0.0, 0.0, 0.0)
    feet = m.foot_positions(torso, m.nominal_q())
    np.testing.assert_allclose(feet[:, :2], m.spec.base_state, atol=1e-6)
    np.testing.assert_allclose(feet[:, 2], 0.0, atol=1e-6)  # soles on the ground
    assert np.all(m.nominal_q() > m.lower) and np.all(m.nominal_q() < m.upper)


@pytest.mark.parametrize("name", ROBOTS)
def test_nominal_torso_moves_and_turns_the_base_state(models, name):
    m = models(name)
    yaw = 0.7
    torso = m.nominal_torso(2.0, -1.0, yaw, ground_z=0.3)
    assert torso[2] == pytest.approx(0.3 + m.spec.nominal_height)
    feet = m.foot_positions(torso, m.nominal_q())
    c, s = np.cos(yaw), np.sin(yaw)
    expected = m.spec.base_state @ np.array([[c, s], [-s, c]]) + [2.0, -1.0]
    np.testing.assert_allclose(feet[:, :2], expected, atol=1e-6)
    np.testing.assert_allclose(feet[:, 2], 0.3, atol=1e-6)


def test_contract_shapes(models):
    m = models("robosimian")
    n = len(m.joint_names)
    assert n == 28 and m.lower.shape == m.upper.shape == (n,)
    assert m.link_names[0] == m.spec.torso_link
    assert [len(m.limb_joints(limb)) for limb in (1, 2, 3, 4)] == [7, 7, 7, 7]
    assert m.joint_names[m.limb_joints(3)[0]].startswith("limb3_")
    torso = m.nominal_torso(0, 0, 0)
    poses = m.link_poses(torso, m.nominal_q())
    assert poses.shape == (len(m.link_names), 7)
    np.testing.assert_allclose(poses[0], torso, atol=1e-12)
    assert m.foot_orientations(torso, m.nominal_q()).shape == (4, 4)


def _random_reachable(m, rng, n):
    """FK of postures near the nominal one with the torso jiggled: targets known reachable."""
    base = m.nominal_torso(0.0, 0.0, 0.0)
    for _ in range(n):
        q = np.clip(m.nominal_q() + rng.uniform(-0.3, 0.3, m.nominal_q().size), m.lower, m.upper)
        torso = base.copy()
        torso[:3] += rng.uniform(-0.05, 0.05, 3)
        torso[3:] = yaw_quat(rng.uniform(-0.5, 0.5))
        yield torso, q


@pytest.mark.parametrize("name", ROBOTS)
def test_ik_round_trip_recovers_targets(models, name):
    m = models(name)
    rng = np.random.default_rng(7)
    for torso, q in _random_reachable(m, rng, 40):
        feet = m.foot_positions(torso, q)
        quats = m.foot_orientations(torso, q)
        res = m.ik(torso, feet, foot_quats=quats)
        assert res.ok, (res.residual, res.iterations)
        np.testing.assert_allclose(m.foot_positions(torso, res.q), feet, atol=1e-3)
        assert np.all(res.q >= m.lower) and np.all(res.q <= m.upper)
        if m.spec.foot_orientation:
            got = quat_to_matrix(m.foot_orientations(torso, res.q))
            np.testing.assert_allclose(got, quat_to_matrix(quats), atol=1e-2)


def test_robosimian_reaches_displaced_feet_level(models):
    """The gait's envelope: each foot 0.25 m from its base state, torso at nominal height."""
    m = models("robosimian")
    torso = m.nominal_torso(0.0, 0.0, 0.0)
    base = m.foot_positions(torso, m.nominal_q())
    for angle in np.linspace(0, 2 * np.pi, 8, endpoint=False):
        feet = base.copy()
        feet[:, :2] += 0.25 * np.array([np.cos(angle), np.sin(angle)])
        res = m.ik(torso, feet)
        assert res.ok, (angle, res.residual)
        # feet stay level (the default orientation)
        levels = quat_to_matrix(m.foot_orientations(torso, res.q))
        np.testing.assert_allclose(levels[:, :, 2], np.tile([0, 0, 1.0], (4, 1)), atol=1e-2)


@pytest.mark.parametrize("name", ROBOTS)
def test_unreachable_target_fails_without_raising(models, name):
    m = models(name)
    torso = m.nominal_torso(0.0, 0.0, 0.0)
    feet = m.foot_positions(torso, m.nominal_q())
    feet[0, 0] += 3.0
    res = m.ik(torso, feet)
    assert not res.ok
    assert res.residual > 1.0
    assert np.all(res.q >= m.lower) and np.all(res.q <= m.upper)
    nan = m.ik(torso, np.full((4, 3), np.nan))
    assert not nan.ok


def test_seeded_ik_tracks_in_few_iterations(models):
    m = models("robosimian")
    torso = m.nominal_torso(0.0, 0.0, 0.0)
    feet = m.foot_positions(torso, m.nominal_q())
    q = m.nominal_q()
    for _k in range(10):  # the torso creeping forward, IK seeded with the previous answer
        torso[0] += 0.01
        res = m.ik(torso, feet, seed=q)
        assert res.ok and res.iterations <= 4
        q = res.q
