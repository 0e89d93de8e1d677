"""Known answers for ``LimbChains`` itself: the skew matrix, the link table, the IK's seed
clipping and its iteration count (issue 19's kinematics survivors)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from quadnav.errors import InputError
from quadnav.robot.kinematics import IKSettings, LimbChains, _skew

ROBOTS = ("robosimian", "laikago", "a1")


def _limits(m):
    return m.lower.reshape(4, -1), m.upper.reshape(4, -1)


def _solve(m, targets, q0, settings, rotations=None):
    lower, upper = _limits(m)
    return m.chains.solve(
        targets, rotations, q0, lower, upper, m.nominal_q().reshape(4, -1), settings
    )


def _feet(m, q):
    """``(..., 4, 3)`` foot origins in the torso frame at ``q (..., 4, n)``."""
    return m.chains.feet(m.chains.frames(q))[..., :3, 3]


def test_skew_matrix_is_the_cross_product():
    rng = np.random.default_rng(3)
    a, b = rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    k = _skew(a)
    np.testing.assert_allclose((k @ b[..., None])[..., 0], np.cross(a, b), atol=1e-12)
    np.testing.assert_array_equal(k, -np.swapaxes(k, -1, -2))
    np.testing.assert_array_equal(
        _skew(np.array([1.0, 2.0, 3.0])),
        [[0.0, -3.0, 2.0], [3.0, 0.0, -1.0], [-2.0, 1.0, 0.0]],
    )


@pytest.mark.parametrize("name", ROBOTS)
def test_link_table_torso_and_feet(models, name):
    m = models(name)
    chains = m.chains
    limb, k, tail = chains.link_limb[m.spec.torso_link]
    assert (limb, k) == (-1, 0)
    np.testing.assert_array_equal(tail, np.eye(4))
    for i, foot in enumerate(m.spec.foot_links):
        limb, k, tail = chains.link_limb[foot]
        assert (limb, k) == (i, chains.n)
        np.testing.assert_allclose(tail, chains.tails[i], atol=1e-12)


def test_a_link_moved_by_joints_of_no_one_limb_is_refused(models):
    m = models("a1")
    limbs = [list(limb.joints) for limb in m.spec.limbs]
    limbs[0][0], limbs[0][1] = limbs[0][1], limbs[0][0]  # limb 1's first two joints swapped
    with pytest.raises(InputError, match=r"link FL_\w+ is moved by joints .*not one limb's"):
        LimbChains(m.urdf, [tuple(j) for j in limbs], list(m.spec.foot_links))


@pytest.mark.parametrize("name", ROBOTS)
def test_a_seed_outside_the_limits_is_clipped_before_the_first_step(models, name):
    m = models(name)
    lower, upper = _limits(m)
    q0 = np.where(np.arange(m.chains.n) % 2 == 0, upper + 1.0, lower - 1.0)  # every joint out
    targets = _feet(m, m.nominal_q().reshape(4, -1))
    q, _, _, it = _solve(m, targets, q0, dataclasses.replace(m.settings, max_iterations=0))
    assert it == 0
    np.testing.assert_array_equal(q, np.clip(q0, lower, upper))


@pytest.mark.parametrize("name", ROBOTS)
def test_a_seed_outside_the_limits_still_converges_inside_them(models, name):
    m = models(name)
    lower, upper = _limits(m)
    q_goal = m.nominal_q().reshape(4, -1)
    targets = _feet(m, q_goal)
    # the nominal posture with every joint pushed 0.5 rad past the nearer limit
    q0 = np.where(q_goal - lower < upper - q_goal, lower - 0.5, upper + 0.5)
    q, perr, _, it = _solve(m, targets, q0, dataclasses.replace(m.settings, max_iterations=200))
    assert np.all(q >= lower) and np.all(q <= upper)
    assert np.all(perr < m.settings.tolerance), perr
    np.testing.assert_allclose(_feet(m, q), targets, atol=m.settings.tolerance)
    assert 0 < it < 200


@pytest.mark.parametrize("name", ROBOTS)
def test_an_already_converged_seed_takes_zero_iterations(models, name):
    m = models(name)
    q0 = m.nominal_q().reshape(4, -1)
    targets = _feet(m, q0)
    q, perr, rerr, it = _solve(m, targets, q0, m.settings)
    assert it == 0
    np.testing.assert_array_equal(q, q0)
    np.testing.assert_allclose(perr, 0.0, atol=1e-12)
    np.testing.assert_array_equal(rerr, 0.0)  # no orientation asked
    # with the feet's own orientations too: still nothing to do
    rotations = m.chains.feet(m.chains.frames(q0))[..., :3, :3]
    q, perr, rerr, it = _solve(m, targets, q0, m.settings, rotations)
    assert it == 0
    np.testing.assert_array_equal(q, q0)
    np.testing.assert_allclose(rerr, 0.0, atol=1e-6)


def _far_start(m, rng, n):
    """``n`` reachable targets and seeds 0.3-0.6 rad away from the postures that reach them."""
    lower, upper = _limits(m)
    q_goal = np.clip(
        m.nominal_q().reshape(4, -1) + rng.uniform(-0.2, 0.2, (n, 4, m.chains.n)), lower, upper
    )
    q0 = np.clip(
        q_goal + rng.choice([-1, 1], q_goal.shape) * rng.uniform(0.05, 0.6, (n, 1, 1)), lower, upper
    )
    return _feet(m, q_goal), q0


def test_one_iteration_counts_one_and_moves_the_joints(models):
    m = models("a1")
    targets, q0 = _far_start(m, np.random.default_rng(1), 1)
    q, perr, _, it = _solve(m, targets[0], q0[0], dataclasses.replace(m.settings, max_iterations=1))
    assert it == 1
    assert np.all(np.abs(q - q0[0]).max(axis=-1) > 1e-3)  # every limb stepped
    assert np.all(perr > m.settings.tolerance)  # one step is not enough from this far
    # the step is bounded by max_step per joint
    assert np.abs(q - q0[0]).max() <= m.settings.max_step + 1e-12


def test_iterations_used_is_the_slowest_robot_of_a_shrinking_batch(models):
    """A batch of more than 8 robots is shrunk as they converge (the solve loops several
    times); the count it returns is the total, the iterations its slowest robot needed."""
    m = models("a1")
    settings = dataclasses.replace(m.settings, max_iterations=200)
    targets, q0 = _far_start(m, np.random.default_rng(2), 24)
    alone = [_solve(m, targets[i], q0[i], settings) for i in range(24)]
    its = [a[3] for a in alone]
    assert all(a[1].max() < settings.tolerance for a in alone)
    assert len(set(its)) > 3  # the robots converge at different iterations
    q, perr, _, it = _solve(m, targets, q0, settings)
    assert it == max(its)
    np.testing.assert_allclose(q, np.stack([a[0] for a in alone]), atol=1e-9)
    assert np.all(perr < settings.tolerance)


def test_the_iteration_budget_is_a_hard_cap(models):
    m = models("a1")
    targets, q0 = _far_start(m, np.random.default_rng(2), 24)
    settings = dataclasses.replace(m.settings, max_iterations=200)
    its = sorted(_solve(m, targets[i], q0[i], settings)[3] for i in range(24))
    cap = its[len(its) // 2]  # half the robots need more than this
    q, perr, _, it = _solve(m, targets, q0, dataclasses.replace(settings, max_iterations=cap))
    assert it == cap
    solved = np.all(perr < settings.tolerance, axis=-1)
    assert 0 < solved.sum() < 24


def test_default_settings():
    s = IKSettings()
    assert (s.tolerance, s.angle_tolerance, s.max_iterations) == (1e-4, 1e-3, 60)
    assert (s.damping, s.orientation_weight, s.null_gain, s.max_step) == (0.01, 0.5, 0.2, 0.4)
