"""Known answers for ``LimbChains`` itself: the skew matrix, the link table, the IK's seed
clipping and its iteration count (issue 19's kinematics survivors)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quadnav.errors import InputError
from quadnav.robot.kinematics import LimbChains, _skew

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


def _fresh_chains(m) -> LimbChains:
    """The model's chains built again, here (the fixture's model is built once a session)."""
    return LimbChains(m.urdf, [limb.joints for limb in m.spec.limbs], list(m.spec.foot_links))


@pytest.mark.parametrize("name", ROBOTS)
def test_link_table_torso_and_feet(models, name):
    m = models(name)
    chains = _fresh_chains(m)
    limb, k, tail = chains.link_limb[m.spec.torso_link]
    assert (limb, k) == (-1, 0)
    np.testing.assert_array_equal(tail, np.eye(4))
    for i, foot in enumerate(m.spec.foot_links):
        limb, k, tail = chains.link_limb[foot]
        assert (limb, k) == (i, chains.n)
        np.testing.assert_allclose(tail, chains.tails[i], atol=1e-12)
        # the foot link's fixed tail: from the last joint's frame to the foot's
        frames = chains.frames(m.nominal_q().reshape(4, -1))
        np.testing.assert_allclose(frames[i, chains.n] @ tail, chains.feet(frames)[i], atol=1e-12)
    for link, (limb, k, _tail) in chains.link_limb.items():
        if k == 0:  # on the torso, by fixed joints only
            assert limb == -1, link
        else:
            assert 0 <= limb < 4 and 0 < k <= chains.n, link
    if name == "a1":  # its toes hang off the calves by a fixed joint: a tail that is no identity
        assert not np.allclose(chains.tails, np.eye(4))


@pytest.mark.parametrize("name", ROBOTS)
def test_frame_zero_is_the_torso_and_the_rest_chain_up(models, name):
    m = models(name)
    chains = _fresh_chains(m)
    q = m.nominal_q().reshape(4, -1) + 0.1
    frames = chains.frames(q)
    assert frames.shape == (4, chains.n + 1, 4, 4)
    np.testing.assert_array_equal(frames[:, 0], np.broadcast_to(np.eye(4), (4, 4, 4)))
    batch = chains.frames(np.stack([q, q - 0.2]))
    assert batch.shape == (2, 4, chains.n + 1, 4, 4)
    np.testing.assert_allclose(batch[0], frames, atol=1e-14)


def test_a_link_moved_by_joints_of_no_one_limb_is_refused(models):
    m = models("a1")
    limbs = [list(limb.joints) for limb in m.spec.limbs]
    limbs[0][0], limbs[0][1] = limbs[0][1], limbs[0][0]  # limb 1's first two joints swapped
    with pytest.raises(
        InputError,
        match=r"^urdf .+: link FL_\w+ is moved by joints \(.*\), which are not one limb's$",
    ):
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


def _staggered(m):
    """40 stances of the nominal feet: 30 seeded at the answer (0 iterations) and 10 seeded
    with the thigh joints 0.25 k rad off (k = 1..10; max_step caps each step at 0.4 rad, so
    the 10 take between 2 and 11 iterations)."""
    qn = m.nominal_q().reshape(4, -1)
    q0 = np.broadcast_to(qn, (40, 4, m.chains.n)).copy()
    for k in range(1, 11):
        q0[29 + k, :, 1] += 0.25 * k
    return np.broadcast_to(_feet(m, qn), (40, 4, 3)), q0


def test_iterations_used_is_the_slowest_robot_of_a_shrinking_batch(models):
    """A batch of more than 8 robots drops the robots that have converged (the solve loops
    several times); each robot moves as it would alone, and the count is the total, the
    iterations its slowest robot needed."""
    m = models("a1")
    settings = dataclasses.replace(m.settings, max_iterations=200)
    targets, q0 = _staggered(m)
    alone = [_solve(m, targets[i], q0[i], settings) for i in range(40)]
    its = np.array([a[3] for a in alone])
    assert np.all(its[:30] == 0) and len(set(its[30:])) >= 8  # staggered
    assert all(a[1].max() < settings.tolerance for a in alone)
    q, perr, _, it = _solve(m, targets, q0, settings)
    assert it == its.max()
    np.testing.assert_allclose(q, np.stack([a[0] for a in alone]), atol=1e-12)
    np.testing.assert_allclose(perr, np.stack([a[1] for a in alone]), atol=1e-12)


@pytest.mark.parametrize("cap", [3, 6, 9])
def test_the_iteration_budget_is_a_hard_cap(models, cap):
    """With max_iterations below the slowest robot's need, the batch stops at exactly the
    cap, and the robots solved are exactly those that need no more than the cap alone."""
    m = models("a1")
    targets, q0 = _staggered(m)
    free = dataclasses.replace(m.settings, max_iterations=200)
    its = np.array([_solve(m, targets[i], q0[i], free)[3] for i in range(40)])
    assert its.max() > cap
    _, perr, _, it = _solve(m, targets, q0, dataclasses.replace(free, max_iterations=cap))
    assert it == cap
    solved = np.all(perr < free.tolerance, axis=-1)
    np.testing.assert_array_equal(solved, its <= cap)


def test_one_seed_for_many_stances_and_many_seeds_for_one(models):
    m = models("a1")
    lower, upper = _limits(m)
    qn = m.nominal_q().reshape(4, -1)
    q_goal = np.clip(qn + np.random.default_rng(4).uniform(-0.2, 0.2, (5, 4, 3)), lower, upper)
    targets = _feet(m, q_goal)
    q, perr, rerr, _ = _solve(m, targets, qn, m.settings)  # one seed (4, n), 5 stances
    assert q.shape == (5, 4, 3) and perr.shape == rerr.shape == (5, 4)
    np.testing.assert_allclose(_feet(m, q), targets, atol=m.settings.tolerance)
    seeds = np.clip(qn + np.linspace(-0.3, 0.3, 6)[:, None, None], lower, upper)
    q, perr, rerr, _ = _solve(m, targets[0], seeds, m.settings)  # 6 seeds, one stance
    assert q.shape == (6, 4, 3) and perr.shape == rerr.shape == (6, 4)
    np.testing.assert_allclose(_feet(m, q), np.broadcast_to(targets[0], (6, 4, 3)), atol=1e-4)
    q, perr, rerr, _ = _solve(m, targets[0], qn, m.settings)  # one and one
    assert q.shape == (4, 3) and perr.shape == rerr.shape == (4,)


def test_errors_reported_are_the_distance_and_the_sine_of_the_angle_off(models):
    """With no iteration allowed, the errors are the seed's: each foot's distance from its
    target, and the sine of its angle off the target orientation (2 past 90 degrees, where
    a sine would understate it)."""
    m = models("robosimian")
    q0 = m.nominal_q().reshape(4, -1)
    foot = m.chains.feet(m.chains.frames(q0))
    offsets = np.array([[0.0, 0.0, 0.0], [0.03, 0.0, 0.0], [0.0, -0.02, 0.01], [0.0, 0.0, 0.05]])
    angles = np.array([0.0, 0.3, np.radians(75.0), np.radians(120.0)])
    axes = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.6, 0.8, 0.0], [0.0, 1.0, 0.0]])
    turn = Rotation.from_rotvec(axes * angles[:, None]).as_matrix()
    rotations = turn @ foot[:, :3, :3]
    _, perr, rerr, it = _solve(
        m,
        foot[:, :3, 3] + offsets,
        q0,
        dataclasses.replace(m.settings, max_iterations=0),
        rotations,
    )
    assert it == 0
    np.testing.assert_allclose(perr, np.linalg.norm(offsets, axis=1), atol=1e-12)
    np.testing.assert_allclose(rerr, [0.0, math.sin(0.3), math.sin(angles[2]), 2.0], atol=1e-12)


def _fd_jacobian(chains, q, h=1e-6):
    """``(4, 6, n)``: the feet's linear and angular velocity per joint, by central differences
    of FK (the angular part from dR R^T)."""
    n = chains.n
    jac = np.zeros((4, 6, n))
    foot = chains.feet(chains.frames(q))
    for k in range(n):
        dq = np.zeros((4, n))
        dq[:, k] = h
        plus, minus = chains.feet(chains.frames(q + dq)), chains.feet(chains.frames(q - dq))
        jac[:, :3, k] = (plus[:, :3, 3] - minus[:, :3, 3]) / (2 * h)
        w = (plus[:, :3, :3] - minus[:, :3, :3]) / (2 * h) @ np.swapaxes(foot[:, :3, :3], -1, -2)
        jac[:, 3:, k] = np.stack([w[:, 2, 1], w[:, 0, 2], w[:, 1, 0]], axis=-1)
    return jac


@pytest.mark.parametrize("name", ROBOTS)
def test_the_jacobian_is_the_derivative_of_fk(models, name):
    m = models(name)
    chains = m.chains
    q = m.nominal_q().reshape(4, -1) + np.random.default_rng(6).uniform(-0.3, 0.3, (4, chains.n))
    frames = chains.frames(q)
    fpos = chains.feet(frames)[:, :3, 3]
    expected = _fd_jacobian(chains, q)
    got = chains.jacobian(frames, fpos, orientation=True)
    assert got.shape == (4, 6, chains.n)
    np.testing.assert_allclose(got, expected, atol=1e-7)
    got = chains.jacobian(frames, fpos, orientation=False)
    assert got.shape == (4, 3, chains.n)
    np.testing.assert_allclose(got, expected[:, :3], atol=1e-7)
    batch = chains.jacobian(frames[None], fpos[None], orientation=True)
    assert batch.shape == (1, 4, 6, chains.n)


def _expected_step(m, q0, targets, rotations, settings):
    """One damped-least-squares step from ``q0``, computed here from FK by finite differences:
    dq = J^T (J J^T + d^2 min(1, |e| / 0.05) I)^-1 e on the weighted rows (orientation rows and
    errors times orientation_weight; |e| of the unweighted errors), plus for a redundant limb
    the pull towards the nominal posture projected on J's null space; scaled so no joint moves
    more than max_step; clipped to the limits; a converged limb stays."""
    chains = m.chains
    lower, upper = _limits(m)
    foot = chains.feet(chains.frames(q0))
    jac = _fd_jacobian(chains, q0)
    q1 = q0.copy()
    for i in range(4):
        ep = targets[i] - foot[i, :3, 3]
        if rotations is None:
            rows, e, err = slice(0, 3), ep, np.linalg.norm(ep)
            done = ep @ ep < settings.tolerance**2
        else:
            rv = Rotation.from_matrix(rotations[i] @ foot[i, :3, :3].T).as_rotvec()
            angle = np.linalg.norm(rv)
            er = rv * (math.sin(angle) / angle) if angle > 0 else rv
            rows = slice(0, 6)
            e = np.concatenate([ep, settings.orientation_weight * er])
            err = math.sqrt(ep @ ep + er @ er)  # metres and radians, unweighted
            done = ep @ ep < settings.tolerance**2 and er @ er < settings.angle_tolerance**2
        if done:
            continue
        w = np.ones(6)
        w[3:] = settings.orientation_weight
        j = (jac[i] * w[:, None])[rows]
        damp = settings.damping**2 * min(1.0, err / 0.05)
        a_inv = np.linalg.inv(j @ j.T + damp * np.eye(len(e)))
        dq = j.T @ a_inv @ e
        if chains.n > len(e):
            pull = settings.null_gain * (m.nominal_q().reshape(4, -1)[i] - q0[i])
            dq += pull - j.T @ a_inv @ j @ pull
        dq *= min(1.0, settings.max_step / np.abs(dq).max())
        q1[i] = np.clip(q0[i] + dq, lower[i], upper[i])
    return q1


def _one_step_case(m):
    """A seed off the nominal posture by a different amount in each limb: limb 1 a little
    (damping below its cap), limb 2 more (foot > 5 cm off: the cap), limb 3 so far its
    step is cut to max_step, limb 4 at the answer (converged: it stays)."""
    qn = m.nominal_q().reshape(4, -1)
    lower, upper = _limits(m)
    n = m.chains.n
    off = np.zeros((4, n))
    off[0] = 0.03 * np.cos(np.arange(n))
    off[1] = 0.15 * np.cos(np.arange(n) + 1.0)
    off[2, 1] = 1.2
    return np.clip(qn + off, lower, upper), _feet(m, qn), qn


@pytest.mark.parametrize("name", ROBOTS)
def test_one_iteration_is_one_damped_least_squares_step(models, name):
    m = models(name)
    q0, targets, _ = _one_step_case(m)
    settings = dataclasses.replace(m.settings, max_iterations=1)
    q1, _, _, it = _solve(m, targets, q0, settings)
    assert it == 1
    np.testing.assert_allclose(q1, _expected_step(m, q0, targets, None, settings), atol=1e-7)
    assert np.abs(q1[2] - q0[2]).max() == pytest.approx(settings.max_step, abs=1e-12)
    np.testing.assert_array_equal(q1[3], q0[3])


def test_one_iteration_with_orientations_weights_the_rotation_rows(models):
    m = models("robosimian")
    q0, targets, qn = _one_step_case(m)
    rotations = m.chains.feet(m.chains.frames(qn))[:, :3, :3]
    settings = dataclasses.replace(m.settings, max_iterations=1)
    q1, _, _, it = _solve(m, targets, q0, settings, rotations)
    assert it == 1
    np.testing.assert_allclose(q1, _expected_step(m, q0, targets, rotations, settings), atol=1e-7)


def test_chains_need_a_foot_link_per_limb(models):
    m = models("a1")
    with pytest.raises(ValueError, match="zip"):
        LimbChains(m.urdf, [limb.joints for limb in m.spec.limbs], list(m.spec.foot_links)[:3])


def test_a_limb_is_done_when_both_errors_are_under_their_tolerances(models):
    """Every foot at its target; limb 1's orientation 0.02 rad off (over the 1e-3 rad
    angle_tolerance: it takes a step), limb 2's 5e-4 rad off (under it: it stays)."""
    m = models("robosimian")
    q0 = np.clip(m.nominal_q().reshape(4, -1) + 0.05, *_limits(m))
    foot = m.chains.feet(m.chains.frames(q0))
    turn = Rotation.from_rotvec([[0.0, 0.02, 0.0], [5e-4, 0.0, 0.0], [0, 0, 0], [0, 0, 0]])
    rotations = turn.as_matrix() @ foot[:, :3, :3]
    settings = dataclasses.replace(m.settings, max_iterations=1)
    assert settings.angle_tolerance == 1e-3
    q1, _, rerr, it = _solve(m, foot[:, :3, 3], q0, settings, rotations)
    assert it == 1
    assert np.abs(q1[0] - q0[0]).max() > 1e-3  # stepped
    np.testing.assert_array_equal(q1[1:], q0[1:])  # done: not moved
    np.testing.assert_allclose(
        q1, _expected_step(m, q0, foot[:, :3, 3], rotations, settings), atol=1e-7
    )
    assert rerr[0] < 1e-3 and rerr[1] == pytest.approx(math.sin(5e-4), rel=1e-6)
