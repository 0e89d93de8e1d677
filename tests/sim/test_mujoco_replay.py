"""sim=mujoco: the known answers of the pybullet replay's tests, and a real walk, in MuJoCo."""

from __future__ import annotations

import sys

import mujoco
import numpy as np
import pytest

import quadnav
from quadnav.app.config import build
from quadnav.errors import ConfigError, InputError, MissingDependency
from quadnav.gait.base import Motion
from quadnav.sim.base import Simulator
from quadnav.sim.mujoco_replay import MujocoSimulator
from quadnav.sim.mujoco_world import add_world, height_samples
from quadnav.sim.pybullet_replay import PybulletSimulator
from quadnav.verdict import failure_reasons
from quadnav.world.flat import FlatWorld
from quadnav.world.ramp import RampWorld
from quadnav.world.world import World, WorldGenerator
from tests.sim.test_pybullet_replay import make_motion, standing, tipping


@pytest.fixture(scope="module")
def robot():
    from quadnav.robot.model import RobotModel

    model = RobotModel("robosimian")
    yield model
    model.close()


@pytest.fixture(scope="module")
def world():
    return FlatWorld("flat", [0.0, 0.0, 4.0, 3.0], None, None).build()


def quick(**kw) -> MujocoSimulator:
    return MujocoSimulator(**{"settle_s": 0.25, "hold_s": 0.25, **kw})


# ---- physics: the pybullet replay's known answers --------------------------------------------
def test_standing_still_in_the_nominal_posture_does_not_fall(robot, world):
    motion = standing(robot, world)
    result = quick().replay(motion, world, robot)
    assert result["sim_fell"] is False and result["sim_fall_reason"] is None
    # soft contacts and servos: the torso sits a millimetre lower than planned
    assert result["sim_torso_err_m"] < 0.003
    assert result["sim_foot_slip_m"] < 0.002
    assert result["sim_max_tilt_deg"] < 0.5
    assert result["sim_unplanned_load"] == pytest.approx(0.0, abs=1e-6)
    assert result["sim_goal_err_m"] == pytest.approx(world.goal[0] - world.start[0], abs=0.01)
    trace = result["trace"]
    n = len(trace["t"])
    assert trace["torso"].shape == (n, 7) and trace["feet"].shape == (n, 4, 3)
    assert trace["joints"].shape == trace["joints_cmd"].shape == (n, len(robot.joint_names))
    assert trace["t"][-1] == pytest.approx(motion.duration_s + 0.25)
    assert trace["dt"] == 0.002 and trace["contacts"].all()
    # the four feet carry the robot's weight between them, the rest of it nothing
    assert trace["contact_force"][-1].sum() == pytest.approx(trace["weight_n"], rel=0.02)
    assert trace["weight_n"] == pytest.approx(122.0 * 9.81)  # the URDF's masses
    assert np.all(trace["body_contact_force"] == 0.0)
    # the feet stand where the plan put them (the URDF read by MuJoCo = quadnav's kinematics):
    # the plan's feet are the soles, the trace's the foot links' origins, a radius above
    sole = trace["feet"][-1] - [0.0, 0.0, robot.spec.foot_radius]
    np.testing.assert_allclose(sole, motion.feet[-1], atol=3e-3)


def test_same_keys_as_the_pybullet_replay(robot, world):
    motion = standing(robot, world, seconds=0.1)
    mj = quick(hold_s=0.0).replay(motion, world, robot)
    pb = PybulletSimulator(settle_s=0.25, hold_s=0.0).replay(motion, world, robot)
    assert set(mj) == set(pb)
    assert set(mj["trace"]) == set(pb["trace"])
    for key, value in pb["trace"].items():
        if isinstance(value, np.ndarray):
            assert mj["trace"][key].dtype == value.dtype and mj["trace"][key].ndim == value.ndim


def test_torso_outside_the_support_triangle_falls(robot, world):
    motion = tipping(robot, world)
    full = quick(stop_on_fall=False).replay(motion, world, robot)
    assert full["sim_fell"] is True
    # as in pybullet: robosimian comes to rest on its lifted leg before it tilts 20 degrees
    assert full["sim_fall_reason"] == "unplanned_support"
    assert full["sim_unplanned_load"] > 0.25
    assert full["sim_torso_err_m"] > 0.05
    stopped = quick().replay(motion, world, robot)
    assert stopped["sim_fell"] is True
    assert stopped["sim_duration_s"] < full["sim_duration_s"]


def test_the_same_motion_without_the_lift_stands(robot, world):
    motion = tipping(robot, world, lift=0.0, tuck=0.0)
    motion = make_motion(robot, motion.torso, motion.joints, np.ones_like(motion.stance))
    result = quick().replay(motion, world, robot)
    assert result["sim_fell"] is False
    assert result["sim_foot_slip_m"] < 0.01


# ---- a real walk ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    """The whole pipeline with sim=mujoco: 0.7 m across flat ground (38 s of crawl)."""
    out = tmp_path_factory.mktemp("mujoco_walk")
    overrides = {"sim": "mujoco", "world.goal": [2.2, 3.0, 0.0], "trace.rate_hz": 5}
    return quadnav.run(world="flat", overrides={**overrides, "cache": "off"}, out_dir=out)


def test_a_real_walk_on_flat_ground_is_judged_clean(walk):
    row = walk.row
    assert walk.status == "ok" and row["success"] is True, row.get("message")
    assert row["sim_fell"] is False and row["sim_fall_reason"] is None
    assert row["sim_goal_err_m"] < 0.02  # goal_tolerance_m is 0.2
    assert row["sim_torso_err_m"] < 0.02 and row["sim_foot_slip_m"] < 0.01
    assert row["sim_max_tilt_deg"] < 1.0
    assert row["sim_duration_s"] == pytest.approx(walk.motion.duration_s + 0.5, abs=0.01)
    assert (walk.out_dir / "trace.mcap").stat().st_size > 0


def test_the_same_walk_on_weak_motors_falls(walk, robot):
    """20 N m a joint (the URDF's: 300) cannot hold 122 kg up: the replay collapses."""
    result = MujocoSimulator(max_force=20.0).replay(walk.motion, walk.world, robot)
    assert result["sim_fell"] is True
    assert "low" in result["sim_fall_reason"] or "unplanned_support" in result["sim_fall_reason"]
    assert result["sim_duration_s"] < 3.0  # stop_on_fall: seconds, not the whole walk
    row = {**walk.row, **{k: v for k, v in result.items() if k != "trace"}}
    assert failure_reasons(row, 0.2, True)[0] == "sim_fell"
    # and a replay that stands but is judged against a goal it cannot meet is off goal
    assert failure_reasons({**walk.row, "sim_goal_err_m": 0.3}, 0.2, True) == ["sim_off_goal"]


# ---- the world in MuJoCo --------------------------------------------------------------------
def world_model(world: World) -> mujoco.MjModel:
    spec = mujoco.MjSpec()
    add_world(spec, world)
    return spec.compile()


def mujoco_heights(model: mujoco.MjModel, xy: np.ndarray) -> np.ndarray:
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    geom = np.zeros(1, np.int32)
    top = 5.0
    out = []
    for x, y in xy:
        d = mujoco.mj_ray(
            model, data, np.array([x, y, top]), np.array([0.0, 0.0, -1.0]), None, 1, -1, geom
        )
        out.append(top - d if d >= 0 else np.nan)
    return np.array(out)


def mesh_heights(world: World, xy: np.ndarray) -> np.ndarray:
    mesh = world.combined_mesh()
    origins = np.column_stack([xy, np.full(len(xy), 5.0)])
    loc, idx, _ = mesh.ray.intersects_location(
        origins, np.tile([0.0, 0.0, -1.0], (len(xy), 1)), multiple_hits=False
    )
    z = np.full(len(xy), np.nan)
    z[idx] = loc[:, 2]
    return z


@pytest.mark.parametrize("name", ["step", "ramp", "cinder_blocks", "fractal"])
def test_the_world_in_mujoco_is_the_world(cfg_factory, name):
    """Rays onto the MuJoCo model meet the same surface as rays onto the World's meshes."""
    cfg = cfg_factory(f"world={name}")
    world = build(cfg.world, WorldGenerator, "world").build()
    model = world_model(world)
    kinds = {mujoco.mjtGeom(t).name for t in model.geom_type}
    assert kinds == ({"mjGEOM_PLANE"} if name == "step" else {"mjGEOM_HFIELD"}) | (
        {"mjGEOM_MESH"} if world.obstacles else set()
    )
    assert model.ngeom == 1 + len(world.obstacles)
    rng = np.random.default_rng(0)
    xmin, ymin, xmax, ymax = world.region
    xy = rng.uniform([xmin, ymin], [xmax, ymax], size=(400, 2))
    expected, got = mesh_heights(world, xy), mujoco_heights(model, xy)
    err = np.abs(got - expected)
    # exact on planes and boxes; a height field is cut across one 2 cm cell at a crease
    # (the ramp's top, a block's edge), and follows a fractal's facets within millimetres
    assert np.median(err) < 1e-3
    assert np.mean(err < 0.01) > 0.97


def test_height_samples_of_a_ramp_are_exact():
    world = RampWorld("ramp", [0.0, 0.0, 4.0, 3.0], None, None, slope_deg=10.0).build()
    xs, ys, z = height_samples(world.terrain, 0.1)
    assert np.diff(xs).max() <= 0.1 + 1e-9 and np.diff(ys).max() <= 0.1 + 1e-9
    expected = mesh_heights(world, np.column_stack([np.repeat(xs, len(ys)), np.tile(ys, len(xs))]))
    np.testing.assert_allclose(z.T.ravel(), expected, atol=1e-6)


# ---- bad input, the option file, a missing mujoco -------------------------------------------
def test_bad_motions_are_input_errors(robot, world):
    motion = standing(robot, world, seconds=0.1)
    wrong = Motion(**{**motion.__dict__, "joints": motion.joints[:, :5]})
    with pytest.raises(InputError, match="sim=mujoco: the motion has 5 joints per tick"):
        MujocoSimulator().replay(wrong, world, robot)
    broken = motion.joints.copy()
    broken[1, 3] = np.nan
    with pytest.raises(InputError, match="NaN"):
        MujocoSimulator().replay(Motion(**{**motion.__dict__, "joints": broken}), world, robot)


@pytest.mark.parametrize(
    ("kwargs", "key"),
    [
        ({"time_step": 0.0}, "sim.time_step"),
        ({"time_step": 0.1}, "sim.time_step"),
        ({"kp": -1.0}, "sim.kp"),
        ({"kv": -1.0}, "sim.kv"),
        ({"armature": float("nan")}, "sim.armature"),
        ({"max_force": 0.0}, "sim.max_force"),
        ({"integrator": "verlet"}, "sim.integrator"),
        ({"cone": "round"}, "sim.cone"),
        ({"contact_timeconst": 0.001}, "sim.contact_timeconst"),
        ({"hfield_resolution": 0.0}, "sim.hfield_resolution"),
        ({"fall_unplanned_load_frac": 2.0}, "sim.fall_unplanned_load_frac"),
    ],
)
def test_bad_parameters_name_the_key(kwargs, key):
    with pytest.raises(ConfigError, match=key):
        MujocoSimulator(**kwargs)


def test_option_file_builds(cfg_factory):
    cfg = cfg_factory("sim=mujoco")
    sim = build(cfg.sim, Simulator, "sim")
    assert type(sim) is MujocoSimulator
    assert sim.time_step == 0.002 and sim.kp == 60000.0  # the YAML's values are the defaults


def test_without_mujoco_the_option_is_a_missing_dependency(cfg_factory, monkeypatch):
    cfg = cfg_factory("sim=mujoco")
    monkeypatch.setitem(sys.modules, "mujoco", None)  # import mujoco: ModuleNotFoundError
    for name in ("quadnav.sim.mujoco_replay", "quadnav.sim.mujoco_world"):
        monkeypatch.delitem(sys.modules, name, raising=False)
    with pytest.raises(MissingDependency, match="'mujoco' is not installed"):
        build(cfg.sim, Simulator, "sim")


# ---- the trace ------------------------------------------------------------------------------
def test_a_mujoco_replay_in_the_trace(tmp_path, robot, world):
    """The trace writer takes a MuJoCo replay as it takes pybullet's: one message per motion
    tick on each /sim/... topic (decimated from 500 Hz). Counted, not decoded: the messages'
    encoding is the trace writer's business (tests/io)."""
    from mcap.reader import make_reader

    from quadnav.io.trace import TraceOptions, write_trace
    from tests.io.synthetic import RunState

    motion = standing(robot, world, seconds=0.2)  # 5 ticks of 0.05 s
    result = quick(hold_s=0.0).replay(motion, world, robot)
    state = RunState(world=world, robot=robot, motion=motion, sim=result)
    path = write_trace(tmp_path / "trace.mcap", state, TraceOptions(rate_hz=None), "")
    counts: dict[str, int] = {}
    with open(path, "rb") as f:
        for _, channel, _ in make_reader(f).iter_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
    for topic in ("/sim/tf", "/sim/metrics", "/sim/contacts"):
        assert counts[topic] == motion.n_ticks, topic
    assert counts["/sim/robot"] == 1
