"""check_batch (the batched broad phase) gives check's verdicts, for every backend."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from quadnav.collision.base import CollisionChecker
from quadnav.collision.fcl_backend import FclChecker
from quadnav.collision.pybullet_backend import PybulletChecker
from quadnav.collision.scene import HeightBound, cover_spheres
from quadnav.collision.trimesh_backend import TrimeshChecker
from quadnav.robot.transforms import yaw_quat
from quadnav.world.world import World

BACKENDS = (PybulletChecker, FclChecker, TrimeshChecker)


def bumpy_world() -> World:
    """A terrain sheet of 5 cm bumps (so planted feet sit on slopes) and one block."""
    xs = np.arange(-1.6, 1.6001, 0.05)
    gx, gy = np.meshgrid(xs, xs)
    gz = 0.05 * np.sin(3.0 * gx) * np.cos(2.5 * gy)
    n = len(xs)
    verts = np.column_stack([gx.ravel(), gy.ravel(), gz.ravel()])
    i = np.arange(n - 1)[:, None] * n + np.arange(n - 1)[None, :]
    i = i.ravel()
    faces = np.vstack(
        [np.column_stack([i, i + 1, i + n + 1]), np.column_stack([i, i + n + 1, i + n])]
    )
    sheet = trimesh.Trimesh(verts, faces, process=False)
    block = trimesh.creation.box(extents=(0.3, 0.3, 0.4))
    block.apply_translation((0.95, 0.6, 0.2))
    return World(
        name="bumpy",
        terrain=[sheet],
        region=(-1.6, -1.6, 1.6, 1.6),
        start=(0, 0, 0),
        goal=(1, 0, 0),
        obstacles={"block": block},
    )


def _terrain_z(x, y):
    return 0.05 * np.sin(3.0 * x) * np.cos(2.5 * y)


def _configurations(m, rng):
    """A slow crawl-like sequence (feet planted on the bumps, torso drifting and sinking
    until the feet are pushed in), then random postures: every verdict and the planted-foot
    distance cache are exercised."""
    torsos, qs, stances = [], [], []
    base = np.column_stack([m.spec.base_state, np.zeros(4)])
    feet = base.copy()
    feet[:, 2] = _terrain_z(feet[:, 0], feet[:, 1])
    q = m.nominal_q()
    for k in range(120):
        torso = m.nominal_torso(0.002 * k, 0.0, 0.0)
        torso[2] -= 0.0006 * k  # the last ticks push the planted feet > 2 cm into the ground
        res = m.ik(torso, feet, seed=q)
        q = res.q
        torsos.append(torso)
        qs.append(q)
        stances.append(np.array([True, True, k % 40 < 20, True]))
    for _ in range(100):
        torso = m.nominal_torso(rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3), 0.0)
        torso[2] += rng.uniform(-0.25, 0.05)
        torso[3:] = yaw_quat(rng.uniform(-0.3, 0.3))
        f = base.copy()
        f[:, :2] += torso[:2] + rng.uniform(-0.3, 0.3, (4, 2)) * np.abs(base[:, :2]).max()
        f[:, 2] = _terrain_z(f[:, 0], f[:, 1]) + rng.uniform(-0.05, 0.1, 4)
        q = m.ik(torso, f).q
        limb = m.limb_joints(int(rng.integers(1, 5)))
        q[limb] += rng.uniform(-1.2, 1.2, len(limb))  # sometimes into another limb
        torsos.append(torso)
        qs.append(np.clip(q, m.lower, m.upper))
        stances.append(rng.random(4) < 0.7)
    return np.array(torsos), np.array(qs), np.array(stances)


@pytest.fixture(scope="module")
def configurations(models):
    return _configurations(models("robosimian"), np.random.default_rng(3))


@pytest.fixture(scope="module")
def world():
    return bumpy_world()


@pytest.mark.parametrize("backend", BACKENDS, ids=lambda b: b.name)
def test_batch_verdicts_equal_per_configuration_checks(models, configurations, world, backend):
    m = models("robosimian")
    torsos, qs, stances = configurations
    checker = backend(m, world)
    try:
        reports = [checker.check(t, q, s) for t, q, s in zip(torsos, qs, stances, strict=True)]
        self_col, env_col = checker.check_batch(torsos, qs, stances)
    finally:
        checker.close()
    ref_self = np.array([r.self_collision for r in reports])
    ref_env = np.array([r.env_collision for r in reports])
    np.testing.assert_array_equal(self_col, ref_self)
    np.testing.assert_array_equal(env_col, ref_env)
    # every verdict is exercised: free ticks, self and environment collisions, and the
    # planted sequence both excused (first ticks) and pushed in too deep (last ticks)
    assert ref_self.sum() >= 5 and ref_env.sum() >= 20 and (~ref_self & ~ref_env).sum() >= 50
    assert not ref_env[:10].any() and ref_env[100:120].all()


def test_batch_of_nothing_and_the_default_loop(models, configurations, world):
    m = models("robosimian")
    checker = FclChecker(m, world)
    self_col, env_col = checker.check_batch(np.zeros((0, 7)), np.zeros((0, 28)), np.zeros((0, 4)))
    assert self_col.shape == env_col.shape == (0,)
    torsos, qs, stances = configurations
    sub = slice(100, 160)
    fast = checker.check_batch(torsos[sub], qs[sub], stances[sub])
    # the interface's default (a loop over check) is the reference implementation
    slow = CollisionChecker.check_batch(checker, torsos[sub], qs[sub], stances[sub])
    np.testing.assert_array_equal(fast[0], slow[0])
    np.testing.assert_array_equal(fast[1], slow[1])


def test_max_near_bounds_max_over(world):
    """The batched height bound is conservative: never below the per-object one."""
    rng = np.random.default_rng(0)
    for cell in (0.25, 0.05):
        bound = HeightBound(world.meshes, cell)
        xy = rng.uniform(-3.0, 3.0, (500, 2))  # some outside the grid
        radius = rng.uniform(0.0, 0.6, 500)
        near = bound.max_near(xy, radius)
        assert np.all(near >= bound.max_over(xy, radius))
        # and in a batch of ticks, as check_batch calls it
        batch = bound.max_near(np.stack([xy, xy]), radius)
        np.testing.assert_array_equal(batch[0], near)
        # the block's top is seen from beside it
        top = bound.max_near(np.array([[0.95 + 0.15 + 0.5 * cell, 0.6]]), np.array([cell]))
        assert top[0] == pytest.approx(0.4)


@pytest.mark.parametrize("robot", ["robosimian", "laikago", "a1"])
def test_cover_spheres_hold_their_shapes(models, robot):
    """Every surface point of every collision primitive lies in one of its cover spheres,
    and long links get more than one (tighter than the bounding sphere)."""
    sliced = 0
    for shapes in models(robot).link_shapes():
        for shape in shapes:
            centres, radii = cover_spheres(shape)
            if shape.kind != "mesh":  # (a hull's pieces are boxes, not the hull's own sphere)
                assert np.all(radii <= shape.bounding_radius + 1e-12)
            sliced += len(radii) > 1
            if shape.kind == "sphere":
                continue
            if shape.kind == "box":
                mesh = trimesh.creation.box(extents=shape.size)
            elif shape.kind == "cylinder":
                mesh = trimesh.creation.cylinder(shape.size[0], shape.size[1], sections=64)
            else:
                mesh = shape.mesh
            pts = np.vstack([mesh.vertices, mesh.sample(300, seed=0)])
            gap = np.linalg.norm(pts[:, None] - centres[None], axis=-1) - radii[None]
            assert np.all(gap.min(axis=1) <= 1e-9)
    assert sliced > 0
