"""sim=pybullet: a standing robot stands, an unstable one falls, and the measures add up."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.app.config import build
from quadnav.errors import ConfigError, InputError
from quadnav.gait.base import Motion
from quadnav.robot.model import RobotModel
from quadnav.sim.base import NoSimulator, Simulator
from quadnav.sim.pybullet_replay import PybulletSimulator, foot_slip, interpolate_joints, tilt_deg
from quadnav.world.flat import FlatWorld

DT = 0.05  # motion ticks (s): coarse, the replay interpolates to 240 Hz


@pytest.fixture(scope="module")
def robot():
    model = RobotModel("robosimian")
    yield model
    model.close()


@pytest.fixture(scope="module")
def world():
    return FlatWorld("flat", [0.0, 0.0, 4.0, 3.0], None, None).build()


def make_motion(robot, torso: np.ndarray, joints: np.ndarray, stance: np.ndarray) -> Motion:
    n = len(torso)
    return Motion(
        dt=DT,
        torso=torso,
        joints=joints,
        feet=np.stack([robot.foot_positions(t, q) for t, q in zip(torso, joints, strict=True)]),
        stance=stance,
        ik_ok=np.ones(n, bool),
        self_collision=np.zeros(n, bool),
        env_collision=np.zeros(n, bool),
        stability_margin=np.zeros(n),
        step_index=np.zeros(n, int),
        joint_names=robot.joint_names,
    )


def standing(robot, world, seconds: float = 1.0) -> Motion:
    n = int(round(seconds / DT)) + 1
    torso = np.tile(robot.nominal_torso(*world.start), (n, 1))
    return make_motion(robot, torso, np.tile(robot.nominal_q(), (n, 1)), np.ones((n, 4), bool))


def tipping(robot, world, shift: float = 0.28, lift: float = 0.3, tuck: float = 0.2) -> Motion:
    """Shift the torso towards the front-left foot (all feet down), then lift that foot.

    The centre of mass then lies well outside the triangle of the other three feet: a
    motion that must fall. The lifted foot is also drawn in, as a swing would.
    """
    t0 = robot.nominal_torso(*world.start)
    feet0 = robot.foot_positions(t0, robot.nominal_q())
    shift_ticks, lift_ticks, hold_ticks = 20, 10, 20
    torsos, joints, stance = [], [], []
    seed = robot.nominal_q()
    towards = np.array([1.0, 1.0]) / np.sqrt(2.0)
    for k in range(shift_ticks + lift_ticks + hold_ticks):
        a = min(k / shift_ticks, 1.0)
        b = float(np.clip((k - shift_ticks) / lift_ticks, 0.0, 1.0))
        torso = t0.copy()
        torso[:2] += a * shift * towards
        feet = feet0.copy()
        feet[0, 2] += b * lift
        feet[0, :2] -= b * tuck * towards
        seed = robot.ik(torso, feet, seed=seed).q  # the foot stops where the limb's reach ends
        torsos.append(torso)
        joints.append(seed)
        stance.append([b == 0.0, True, True, True])
    return make_motion(robot, np.array(torsos), np.array(joints), np.array(stance))


def quick(**kw) -> PybulletSimulator:
    return PybulletSimulator(settle_s=0.25, hold_s=0.25, **kw)


# ---- physics ------------------------------------------------------------------------------
def test_standing_still_in_the_nominal_posture_does_not_fall(robot, world):
    motion = standing(robot, world)
    result = quick().replay(motion, world, robot)
    assert result["sim_fell"] is False and result["sim_fall_reason"] is None
    assert result["sim_torso_err_m"] < 0.005
    assert result["sim_foot_slip_m"] < 0.002
    assert result["sim_max_tilt_deg"] < 0.5
    assert result["sim_unplanned_load"] == pytest.approx(0.0, abs=1e-6)
    # the goal is 2.8 m ahead: standing still gets nowhere near it
    assert result["sim_goal_err_m"] == pytest.approx(world.goal[0] - world.start[0], abs=0.01)
    trace = result["trace"]
    n = len(trace["t"])
    assert trace["torso"].shape == (n, 7) and trace["feet"].shape == (n, 4, 3)
    assert trace["t"][-1] == pytest.approx(motion.duration_s + 0.25)
    assert trace["contacts"].all()
    # the four feet carry the robot's weight between them
    assert trace["contact_force"][-1].sum() == pytest.approx(trace["weight_n"], rel=0.02)


def test_torso_outside_the_support_triangle_falls(robot, world):
    motion = tipping(robot, world)
    full = quick(stop_on_fall=False).replay(motion, world, robot)
    assert full["sim_fell"] is True
    # robosimian is wide: it tips over onto its lifted leg long before it tilts 20 degrees
    assert "unplanned_support" in full["sim_fall_reason"]
    assert full["sim_unplanned_load"] > 0.25
    assert full["sim_torso_err_m"] > 0.05
    stopped = quick().replay(motion, world, robot)
    assert stopped["sim_fell"] is True
    assert stopped["sim_duration_s"] < full["sim_duration_s"]


def test_the_same_motion_without_the_lift_stands(robot, world):
    """Control for the test above: the shift alone, all four feet down, is stable."""
    motion = tipping(robot, world, lift=0.0, tuck=0.0)
    stance = np.ones_like(motion.stance)
    motion = make_motion(robot, motion.torso, motion.joints, stance)
    result = quick().replay(motion, world, robot)
    assert result["sim_fell"] is False
    assert result["sim_foot_slip_m"] < 0.01


# ---- the measures' maths --------------------------------------------------------------------
def test_fall_checks_known_answers(robot):
    sim = PybulletSimulator()
    n = 5
    plan = np.tile([0.0, 0.0, 0.65, 0.0, 0.0, 0.0, 1.0], (n, 1))
    torso = plan.copy()
    angle = np.radians([0.0, 10.0, 19.0, 21.0, 40.0])
    torso[:, 3] = np.sin(angle / 2)  # roll about x
    torso[:, 6] = np.cos(angle / 2)
    torso[4, 2] = 0.3  # below half the nominal height above the ground
    np.testing.assert_allclose(tilt_deg(torso[:, 3:7], plan[:, 3:7]), np.degrees(angle), atol=1e-9)
    stance = np.ones((n, 4), bool)
    checks = sim.fall_checks(torso, plan, stance, np.zeros((n, 4)), np.zeros(n), 1000.0, robot)
    assert checks["tilt"].tolist() == [False, False, False, True, True]
    assert checks["low"].tolist() == [False, False, False, False, True]
    assert not checks["unplanned_support"].any()


def test_foot_slip_is_travel_within_each_stance_phase():
    t = np.arange(10) * 0.1
    feet = np.zeros((10, 4, 3))
    stance = np.ones((10, 4), bool)
    feet[:, 0, 0] = np.r_[
        0, 0, 0.01, 0.01, 0.01, 0.5, 1.0, 1.0, 1.02, 1.02
    ]  # two phases, a jump between
    feet[:, 0, 1] = np.r_[0, 0, 0, -0.01, 0, 0, 0, 0, 0, 0]
    stance[5, 0] = False  # the swing that carries it from 0.01 to 1.0
    assert foot_slip(feet, stance, t) == pytest.approx(0.02)
    # the grace period skips the first sample of each phase
    assert foot_slip(feet, stance, t, grace_s=0.1) == pytest.approx(0.02)
    feet[6, 0, 0] = 0.9  # touch-down bounce on the first sample
    assert foot_slip(feet, stance, t) == pytest.approx(0.12)
    assert foot_slip(feet, stance, t, grace_s=0.1) == pytest.approx(0.02)
    stance[:, 0] = False  # a foot never in stance does not slip
    assert foot_slip(feet[:, :1], stance[:, :1], t) == 0.0


def test_joint_targets_are_interpolated_between_ticks(robot, world):
    motion = standing(robot, world, seconds=0.1)  # 3 ticks
    joints = motion.joints.copy()
    joints[:, 0] = [0.0, 0.5, 1.0]
    motion = make_motion(robot, motion.torso, joints, motion.stance)
    q, qd = interpolate_joints(motion, np.array([0.0, 0.025, 0.05, 0.075, 0.1, 0.2]))
    np.testing.assert_allclose(q[:, 0], [0.0, 0.25, 0.5, 0.75, 1.0, 1.0])
    np.testing.assert_allclose(qd[:, 0], [10.0, 10.0, 10.0, 10.0, 0.0, 0.0])


# ---- bad input and the option files --------------------------------------------------------
def test_bad_motions_are_input_errors(robot, world):
    motion = standing(robot, world, seconds=0.1)
    wrong = Motion(**{**motion.__dict__, "joints": motion.joints[:, :5]})
    with pytest.raises(InputError, match="5 joints per tick"):
        PybulletSimulator().replay(wrong, world, robot)
    broken = motion.joints.copy()
    broken[1, 3] = np.nan
    with pytest.raises(InputError, match="NaN"):
        PybulletSimulator().replay(Motion(**{**motion.__dict__, "joints": broken}), world, robot)


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"time_step": 0.0}, "sim.time_step"),
        ({"time_step": 0.1}, "sim.time_step"),
        ({"lateral_friction": -1.0}, "sim.lateral_friction"),
        ({"settle_s": -1.0}, "sim.settle_s"),
        ({"max_force": 0.0}, "sim.max_force"),
        ({"fall_unplanned_load_frac": 2.0}, "sim.fall_unplanned_load_frac"),
    ],
)
def test_bad_parameters_name_the_key(kwargs, key):
    with pytest.raises(ConfigError, match=key):
        PybulletSimulator(**kwargs)


@pytest.mark.parametrize(
    ("option", "cls"), [("pybullet", PybulletSimulator), ("none", NoSimulator)]
)
def test_option_files_build(cfg_factory, option, cls):
    cfg = cfg_factory(f"sim={option}")
    assert type(build(cfg.sim, Simulator, "sim")) is cls
