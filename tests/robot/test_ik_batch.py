"""RobotModel.ik_batch (a phase's IK in one batched solve) against sequential ik."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.robot.transforms import yaw_quat


def _reachable_sequence(m, rng, n=40):
    """Feet and foot orientations from FK of postures drifting around the nominal one,
    the torso moving and turning slowly: known reachable targets, tick by tick."""
    q = m.nominal_q()
    torsos, feet, quats = [], [], []
    for k in range(n):
        torso = m.nominal_torso(0.004 * k, -0.002 * k, 0.01 * k)
        torso[2] += 0.02 * np.sin(0.2 * k)
        q = np.clip(q + rng.normal(0.0, 0.01, q.shape), m.lower, m.upper)
        torsos.append(torso)
        feet.append(m.foot_positions(torso, q))
        quats.append(m.foot_orientations(torso, q))
    return np.array(torsos), np.array(feet), np.array(quats)


def _sequential(m, torsos, feet, quats, seed):
    out, q = [], seed
    for t, f, o in zip(torsos, feet, quats, strict=True):
        res = m.ik(t, f, o, seed=q)
        out.append(res)
        if res.ok:
            q = res.q
    return out


@pytest.mark.parametrize("robot", ["robosimian", "a1"])
def test_ik_batch_matches_sequential_ik(models, robot):
    m = models(robot)
    torsos, feet, quats = _reachable_sequence(m, np.random.default_rng(1))
    quats = quats if m.spec.foot_orientation else None
    seq = _sequential(m, torsos, feet, quats if quats is not None else [None] * len(feet), None)
    q, ok, residual = m.ik_batch(torsos, feet, quats)
    assert q.shape == (len(torsos), len(m.joint_names)) and ok.shape == residual.shape
    np.testing.assert_array_equal(ok, [r.ok for r in seq])
    assert ok.all() and np.all(residual < m.settings.tolerance)
    for i in range(len(torsos)):  # the answers reach the same targets
        np.testing.assert_allclose(m.foot_positions(torsos[i], q[i]), feet[i], atol=2e-4)
        if quats is not None:
            dots = np.abs(np.sum(m.foot_orientations(torsos[i], q[i]) * quats[i], axis=1))
            assert np.all(dots > 1 - 1e-5)
    assert np.all(q >= m.lower - 1e-12) and np.all(q <= m.upper + 1e-12)
    # consecutive postures stay as close as tick-by-tick solving leaves them
    seq_q = np.array([r.q for r in seq])
    assert np.abs(np.diff(q, axis=0)).max() <= 1.5 * np.abs(np.diff(seq_q, axis=0)).max() + 1e-3


def test_ik_batch_level_feet_default_and_seed(models):
    """Without foot_quats the feet are kept level (turned by the torso's yaw), as in ik."""
    m = models("robosimian")
    torsos = np.array([m.nominal_torso(0.0, 0.0, yaw) for yaw in (0.0, 0.2, -0.3)])
    base = m.foot_positions(m.nominal_torso(0.0, 0.0, 0.0), m.nominal_q())
    feet = np.array([base + [0.02 * k, 0.0, 0.01 * k] for k in range(3)])
    q, ok, _ = m.ik_batch(torsos, feet, seed=m.nominal_q())
    for i in range(3):
        single = m.ik(torsos[i], feet[i], seed=m.nominal_q())
        assert ok[i] and single.ok
        np.testing.assert_allclose(
            m.foot_orientations(torsos[i], q[i]),
            m.foot_orientations(torsos[i], single.q),
            atol=2e-3,
        )


def test_ik_batch_failures_are_flagged_not_raised(models):
    m = models("robosimian")
    torso = m.nominal_torso(0.0, 0.0, 0.0)
    good = m.foot_positions(torso, m.nominal_q())
    far = good.copy()
    far[0, 0] += 5.0  # far out of reach
    bad = good.copy()
    bad[2, 1] = np.nan
    torsos = np.array([torso] * 4)
    torsos[3, 3:] = yaw_quat(0.1)
    q, ok, residual = m.ik_batch(torsos, np.array([good, far, bad, good]))
    np.testing.assert_array_equal(ok, [True, False, False, True])
    assert residual[1] > 1.0 and residual[2] == np.inf
    assert np.all(np.isfinite(q))
    empty = m.ik_batch(np.zeros((0, 7)), np.zeros((0, 4, 3)))
    assert empty[0].shape == (0, len(m.joint_names)) and empty[1].shape == (0,)


def test_link_matrices_batch_equals_one_by_one(models):
    m = models("laikago")
    rng = np.random.default_rng(4)
    qs = rng.uniform(m.lower, m.upper, (5, len(m.joint_names)))
    torsos = np.array([m.nominal_torso(*rng.normal(size=3)) for _ in range(5)])
    batch = m.link_matrices_batch(torsos, qs)
    for i in range(5):
        np.testing.assert_allclose(batch[i], m.link_matrices(torsos[i], qs[i]), atol=1e-12)
