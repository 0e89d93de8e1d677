"""The physics replay in the MCAP trace: a second frame tree (sim/...), contacts and errors."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quadnav.io import trace_topics as T
from quadnav.io.trace import sim_ticks, write_trace
from tests.io.synthetic import make_state
from tests.io.test_trace import EVERY, TEXT, check_schemas, read_trace

RATE = 240.0
OFFSET = np.array([0.01, 0.0, -0.02])  # the synthetic simulated torso's error (m): 0.0224 m


def synthetic_sim(motion, hold_s: float = 0.1) -> dict:
    """A replay record as PybulletSimulator returns it: the plan at 240 Hz, shifted by OFFSET."""
    dt = 1.0 / RATE
    t = dt * np.arange(int(np.floor((motion.duration_s + hold_s) / dt)) + 1)
    i = np.clip(np.floor(t / motion.dt + 1e-9).astype(int), 0, motion.n_ticks - 1)
    torso = np.asarray(motion.torso)[i].copy()
    for axis in range(3):
        torso[:, axis] = np.interp(t, motion.times, motion.torso[:, axis]) + OFFSET[axis]
    joints = np.asarray(motion.joints)[i]
    contacts = np.asarray(motion.stance)[i]
    force = np.where(contacts, 100.0, 0.0)
    return {
        "dt": dt,
        "t": t,
        "torso": torso,
        "joints": joints + 0.001,
        "joints_cmd": joints,
        "feet": np.asarray(motion.feet)[i],
        "contacts": contacts,
        "contact_force": force,
        "body_contact_force": np.zeros(len(t)),
        "weight_n": 300.0,
    }


def test_sim_ticks_pick_one_sample_per_motion_tick():
    t = np.arange(0, 241) / RATE  # 1 s at 240 Hz
    idx = sim_ticks(t, 0.05)
    assert len(idx) == 21 and idx[0] == 0 and idx[-1] == 240
    np.testing.assert_allclose(t[idx], 0.05 * np.arange(21), atol=0.5 / RATE)
    assert len(sim_ticks(np.zeros(0), 0.05)) == 0


def test_synthetic_replay_reads_back_as_a_second_robot(tmp_path):
    state = make_state()
    state.sim = {"sim_fell": False, "trace": synthetic_sim(state.motion)}
    summary, msgs, _, metadata = read_trace(
        write_trace(tmp_path / "trace.mcap", state, EVERY, TEXT)
    )
    check_schemas(summary)  # every channel, the sim ones too, has its registered schema
    assert {t for t, _ in T.ALL_TOPICS} == set(msgs)
    assert "quadnav.errors" not in metadata

    rec = state.sim["trace"]
    expected = sim_ticks(rec["t"], state.motion.dt)
    tf = msgs["/sim/tf"]
    assert len(tf) == len(expected) == len(msgs["/sim/metrics"]) == len(msgs["/sim/contacts"])
    times = [t for t, _ in tf]
    assert times == sorted(times) and len(set(times)) == len(times)
    np.testing.assert_allclose(np.array(times) / 1e9, rec["t"][expected], atol=1e-9)

    # the tree: world -> sim/world -> sim/base_link -> sim/<link>; sim torso where the replay was
    k = 4
    edges = {(x.parent_frame_id, x.child_frame_id): x for x in tf[k][1].transforms}
    assert ("world", "sim/world") in edges and ("sim/world", "sim/base_link") in edges
    links = state.robot.link_names[1:]
    assert {("sim/base_link", f"sim/{name}") for name in links} <= set(edges)
    base = edges[("sim/world", "sim/base_link")].translation
    np.testing.assert_allclose([base.x, base.y, base.z], rec["torso"][expected[k], :3])
    assert edges[("sim/world", "sim/base_link")].timestamp.ToNanoseconds() == times[k]
    # a foot frame from forward kinematics: 0.4 m below the torso (StandInRobot)
    foot = edges[("sim/base_link", "sim/foot1")].translation
    assert foot.z == pytest.approx(-0.4)
    # the planned tree is untouched: base_link is still the child of world in /tf
    assert all(x.child_frame_id != "sim/base_link" for x in msgs["/tf"][0][1].transforms)

    # the error against the plan is the offset put in; contacts and forces as recorded
    metrics = [m for _, m in msgs["/sim/metrics"]]
    np.testing.assert_allclose([m["torso_err_m"] for m in metrics], np.linalg.norm(OFFSET))
    assert all(m["tilt_deg"] == pytest.approx(0.0, abs=1e-6) for m in metrics)
    assert metrics[k]["contacts"] == [bool(c) for c in rec["contacts"][expected[k]]]
    assert metrics[k]["contact_force_n"] == [100.0 if c else 0.0 for c in metrics[k]["contacts"]]
    assert metrics[k]["load_frac"] == pytest.approx(sum(metrics[k]["contact_force_n"]) / 300.0)
    assert metrics[k]["joint_err_rad"] == pytest.approx(0.001)
    feet = msgs["/sim/contacts"][k][1].entities
    assert [e.id for e in feet] == [f"sim/foot/{n}" for n in range(1, 5)]
    green = [e.spheres[0].color.g > 0.5 for e in feet]
    assert green == metrics[k]["contacts"]
    meta = {m.key: m.value for m in feet[0].metadata}
    assert meta == {
        "limb": "1",
        "contact": str(metrics[k]["contacts"][0]).lower(),
        "force_n": "100.00" if metrics[k]["contacts"][0] else "0.00",
    }

    # the ghost robot's shapes are locked to the sim/ frames
    (robot,) = msgs["/sim/robot"]
    assert {e.frame_id for e in robot[1].entities} == {"sim/base_link"} | {
        f"sim/{name}" for name in links
    }


def test_sim_trace_without_a_motion_still_writes(tmp_path):
    state = make_state()
    state.sim = {"trace": synthetic_sim(state.motion)}
    state.motion = None  # e.g. a state rebuilt from a pickle without the plan
    summary, msgs, _, metadata = read_trace(
        write_trace(tmp_path / "trace.mcap", state, EVERY, TEXT)
    )
    check_schemas(summary)
    assert len(msgs["/sim/tf"]) > 0 and "quadnav.errors" not in metadata


# ---- a real replay ------------------------------------------------------------------------------
def test_real_standing_replay_in_the_trace(tmp_path):
    """A short pybullet replay of robosimian standing: the sim tree stands where the plan does."""
    from quadnav.robot.model import RobotModel
    from quadnav.sim.pybullet_replay import PybulletSimulator
    from quadnav.world.flat import FlatWorld
    from tests.io.synthetic import RunState
    from tests.sim.test_pybullet_replay import standing

    robot = RobotModel("robosimian")
    try:
        world = FlatWorld("flat", [0.0, 0.0, 4.0, 3.0], None, None).build()
        motion = standing(robot, world, seconds=0.2)  # 5 ticks of 0.05 s
        result = PybulletSimulator(settle_s=0.25, hold_s=0.0).replay(motion, world, robot)
        state = RunState(world=world, robot=robot, motion=motion, sim=result)
        summary, msgs, _, metadata = read_trace(
            write_trace(tmp_path / "trace.mcap", state, EVERY, TEXT)
        )
    finally:
        robot.close()
    check_schemas(summary)
    assert "quadnav.errors" not in metadata
    tf = msgs["/sim/tf"]
    assert len(tf) == motion.n_ticks  # decimated from 240 Hz to the motion's ticks
    times = [t for t, _ in tf]
    assert times == sorted(times)
    assert len(msgs["/tf"]) == motion.n_ticks  # the planned robot, tick for tick
    last = tf[-1][1].transforms
    frames = {x.child_frame_id for x in last}
    assert {f"sim/{name}" for name in robot.link_names[1:]} <= frames
    # standing still: the simulated torso stays within 5 mm of the plan, upright, on four feet
    metrics = [m for _, m in msgs["/sim/metrics"]]
    assert max(m["torso_err_m"] for m in metrics) < 0.005
    assert max(m["tilt_deg"] for m in metrics) < 0.5
    assert metrics[-1]["contacts"] == [True] * 4
    assert metrics[-1]["load_frac"] == pytest.approx(1.0, rel=0.05)
    # the simulated foot frames match the replay's recorded feet (forward kinematics agrees)
    base = next(x for x in last if x.child_frame_id == "sim/base_link")
    torso = np.array(
        [
            *(getattr(base.translation, a) for a in "xyz"),
            *(getattr(base.rotation, a) for a in "xyzw"),
        ]
    )
    foot_link = robot.spec.foot_links[0]
    rel = next(x for x in last if x.child_frame_id == f"sim/{foot_link}").translation
    foot = torso[:3] + Rotation.from_quat(torso[3:]).apply([getattr(rel, a) for a in "xyz"])
    np.testing.assert_allclose(foot, result["trace"]["feet"][-1, 0], atol=2e-3)
