"""The three collision backends: known answers and agreement on random configurations."""

from __future__ import annotations

import fcl
import numpy as np
import pytest
import trimesh

from quadnav.app.config import build
from quadnav.collision.base import CollisionChecker
from quadnav.collision.fcl_backend import FclChecker
from quadnav.collision.pybullet_backend import PybulletChecker
from quadnav.collision.trimesh_backend import TrimeshChecker
from quadnav.errors import ConfigError
from quadnav.robot.transforms import yaw_quat
from quadnav.world.world import World

BACKENDS = (PybulletChecker, FclChecker, TrimeshChecker)
ALL_STANCE = np.ones(4, dtype=bool)


def flat_world(obstacle: bool = False) -> World:
    ground = trimesh.creation.box(extents=(8.0, 8.0, 1.0))
    ground.apply_translation((0.0, 0.0, -0.5))
    obstacles = {}
    if obstacle:  # a block beside the robot's front left foot
        block = trimesh.creation.box(extents=(0.3, 0.3, 0.4))
        block.apply_translation((0.95, 0.6, 0.2))
        obstacles["block"] = block
    return World(
        name="flat",
        terrain=[ground],
        region=(-4, -4, 4, 4),
        start=(0, 0, 0),
        goal=(1, 0, 0),
        obstacles=obstacles,
    )


@pytest.fixture(scope="module")
def checkers(models):
    made = {}

    def get(robot: str, backend, obstacle: bool = False) -> CollisionChecker:
        key = (robot, backend.name, obstacle)
        if key not in made:
            made[key] = backend(models(robot), flat_world(obstacle))
        return made[key]

    yield get
    for c in made.values():
        c.close()


@pytest.mark.parametrize("robot", ["robosimian", "laikago", "a1"])
@pytest.mark.parametrize("backend", BACKENDS, ids=lambda b: b.name)
def test_nominal_posture_is_free(models, checkers, robot, backend):
    m = models(robot)
    rep = checkers(robot, backend).check(m.nominal_torso(0, 0, 0.3), m.nominal_q(), ALL_STANCE)
    assert not rep.self_collision, rep.self_pairs
    assert not rep.env_collision, rep.env_links


def _crossed(m, left=(1, 4)):
    """Feet of limbs 1 and 4 moved past each other beside the torso: their shins cross."""
    torso = m.nominal_torso(0, 0, 0)
    feet = m.foot_positions(torso, m.nominal_q())
    y = feet[left[0] - 1, 1] + 0.1
    feet[left[0] - 1] = (-0.05, y, 0.1)
    feet[left[1] - 1] = (0.05, y, 0.1)
    res = m.ik(torso, feet)
    assert res.residual < 5e-3  # near the shoulder-yaw limits; the posture is what matters
    return torso, res.q


@pytest.mark.parametrize("backend", BACKENDS, ids=lambda b: b.name)
def test_crossed_limbs_are_a_self_collision(models, checkers, backend):
    m = models("robosimian")
    torso, q = _crossed(m)
    rep = checkers("robosimian", backend).check(torso, q, np.array([False, True, True, False]))
    assert rep.self_collision
    limbs = {name.split("_")[0] for pair in rep.self_pairs for name in pair}
    assert limbs == {"limb1", "limb4"}
    assert ("limb1_shin", "limb4_shin") in rep.self_pairs


@pytest.mark.parametrize("backend", BACKENDS, ids=lambda b: b.name)
def test_a1_toes_on_one_spot_collide(models, checkers, backend):
    m = models("a1")
    torso = m.nominal_torso(0, 0, 0)
    feet = m.foot_positions(torso, m.nominal_q())
    feet[0, 0] = feet[3, 0] = 0.0  # front left and back left toes meet under the hip line
    res = m.ik(torso, feet)
    assert res.ok
    rep = checkers("a1", backend).check(torso, res.q, ALL_STANCE)
    assert ("FL_toe", "RL_toe") in rep.self_pairs


@pytest.mark.parametrize("robot", ["robosimian", "laikago"])
@pytest.mark.parametrize("backend", BACKENDS, ids=lambda b: b.name)
def test_foot_pushed_into_ground(models, checkers, robot, backend):
    """5 cm deep: a collision unless that foot is in stance; stance feet may sink 2 cm."""
    m = models(robot)
    checker = checkers(robot, backend)
    torso = m.nominal_torso(0, 0, 0)
    feet = m.foot_positions(torso, m.nominal_q())
    for depth, stance_ok in ((0.05, False), (0.01, True)):
        pushed = feet.copy()
        pushed[1, 2] -= depth  # front right foot
        q = m.ik(torso, pushed).q
        foot = m.spec.foot_links[1]
        rep = checker.check(torso, q, ALL_STANCE)
        assert (foot in rep.env_links) is (not stance_ok), (depth, rep.env_links)
        assert rep.extras["link_env_distance"][foot] == pytest.approx(-depth, abs=2e-3)
        swing = checker.check(torso, q, np.array([True, False, True, True]))
        assert foot in swing.env_links
        assert swing.min_env_distance == pytest.approx(-depth, abs=2e-3)


@pytest.mark.parametrize("backend", BACKENDS, ids=lambda b: b.name)
def test_swing_foot_touching_ground_collides_and_lifted_is_free(models, checkers, backend):
    m = models("robosimian")
    checker = checkers("robosimian", backend)
    torso = m.nominal_torso(0, 0, 0)
    stance = np.array([True, True, False, True])
    touching = checker.check(torso, m.nominal_q(), stance)
    assert touching.env_links == ("limb3_foot",)
    feet = m.foot_positions(torso, m.nominal_q())
    feet[2, 2] += 0.05
    lifted = checker.check(torso, m.ik(torso, feet).q, stance)
    assert not lifted.env_collision
    assert lifted.min_env_distance == pytest.approx(0.05, abs=2e-3)


@pytest.mark.parametrize("backend", BACKENDS, ids=lambda b: b.name)
def test_link_against_obstacle(models, checkers, backend):
    m = models("robosimian")
    checker = checkers("robosimian", backend, obstacle=True)
    torso = m.nominal_torso(0, 0, 0)
    feet = m.foot_positions(torso, m.nominal_q())
    feet[0] = (0.82, 0.6, 0.0)  # the front left foot steps into the block's side
    rep = checker.check(torso, m.ik(torso, feet).q, ALL_STANCE)
    assert any(link.startswith("limb1_") for link in rep.env_links)


def _fcl_clearances(fcl_checker: FclChecker, torso, q) -> np.ndarray:
    """Signed distances (GJK/EPA) of every self pair, to skip near-contact configurations."""
    poses = fcl_checker.object_poses(torso, q)
    fcl_checker._set_poses(np.arange(len(poses)), poses)
    req = fcl.DistanceRequest(enable_signed_distance=True)
    objs = fcl_checker.objs
    return np.array(
        [
            fcl.distance(objs[a], objs[b], req, fcl.DistanceResult())
            for a, b in fcl_checker.obj_pairs
        ]
    )


def _random_posture(m, torso, rng) -> np.ndarray:
    """IK of feet scattered around the base state (some below the ground, some lifted),
    then one limb bent at random: realistic postures that still collide now and then."""
    feet = np.column_stack([m.spec.base_state, np.zeros(4)])
    c, s = np.cos(_yaw(torso)), np.sin(_yaw(torso))
    feet[:, :2] = feet[:, :2] @ np.array([[c, s], [-s, c]]) + torso[:2]
    scale = float(np.max(np.abs(m.spec.base_state)))
    feet[:, :2] += rng.uniform(-0.3, 0.3, (4, 2)) * scale
    feet[:, 2] = rng.uniform(-0.06, 0.12, 4)
    q = m.ik(torso, feet).q
    limb = m.limb_joints(int(rng.integers(1, 5)))
    q[limb] += rng.uniform(-0.5, 0.5, len(limb))
    return np.clip(q, m.lower, m.upper)


def _yaw(torso) -> float:
    return 2.0 * float(np.arctan2(torso[5], torso[6]))


@pytest.mark.parametrize("robot", ["robosimian", "a1"])
def test_backends_agree_on_random_configurations(models, checkers, robot):
    m = models(robot)
    rng = np.random.default_rng(11)
    backends = [checkers(robot, b, obstacle=True) for b in BACKENDS]
    ref = backends[1]
    tol = 3e-3
    thresholds = (0.0, ref.contact_margin, -ref.stance_tolerance)
    compared = collided = 0
    n = 300
    for _ in range(n):
        torso = m.nominal_torso(rng.uniform(-0.4, 0.0), rng.uniform(-0.1, 0.1), 0.0)
        torso[2] += rng.uniform(-0.08, 0.08) * m.spec.nominal_height
        torso[3:] = yaw_quat(rng.uniform(-0.3, 0.3))
        q = _random_posture(m, torso, rng)
        stance = rng.random(4) < 0.7
        # a shape wholly inside a mesh touches none of its triangles: fcl and trimesh (and
        # pybullet on concave terrain) query surfaces, only spheres are signed through, so
        # such configurations are out of the comparison (documented in collision/scene.py)
        centres = ref.object_poses(torso, q)[:, :3, 3][~ref.obj_sphere]
        if any(mesh.contains(centres).any() for mesh in ref.meshes):
            continue
        reps = [b.check(torso, q, stance) for b in backends]
        # skip configurations within the tolerance of a verdict's threshold in any backend
        clear = _fcl_clearances(ref, torso, q)
        if np.any(np.abs(clear) < tol):
            continue
        dists = [r.extras["link_env_distance"] for r in reps]
        # pybullet has a penetration depth for every shape (fcl and trimesh only for spheres)
        if any(abs(d - t) < tol for d in dists[0].values() for t in thresholds):
            continue
        compared += 1
        collided += reps[0].self_collision or reps[0].env_collision
        for r in reps[1:]:
            assert r.self_pairs == reps[0].self_pairs
            assert r.env_links == reps[0].env_links
        for link, _d in dists[1].items():
            values = [dd.get(link, np.inf) for dd in dists]
            if all(np.isfinite(values)) and (min(values) >= 0 or link in m.spec.foot_links):
                assert max(values) - min(values) < tol, (link, values)
    assert (
        compared > n // 4 and 0.1 * compared < collided < 0.9 * compared
    )  # both verdicts exercised


def test_built_from_config_and_bad_parameters(cfg_factory, models):
    world = flat_world()
    for name in ("pybullet", "fcl", "trimesh"):
        cfg = cfg_factory(f"collision={name}", "robot=a1")
        checker = build(
            cfg.collision, CollisionChecker, "collision", robot=models("a1"), world=world
        )
        assert checker.stance_tolerance == pytest.approx(0.02)
        checker.close()
    with pytest.raises(ConfigError, match="stance_tolerance=-1"):
        FclChecker(models("a1"), world, stance_tolerance=-1)
