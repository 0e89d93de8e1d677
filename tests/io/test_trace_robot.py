"""The trace with the real RobotModel: /tf reproduces forward kinematics, links get URDF shapes."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from quadnav.gait.base import Motion
from quadnav.io.trace import write_trace
from quadnav.io.trace_options import TraceOptions
from quadnav.robot import model
from tests.io.synthetic import RunState, ramp_maps
from tests.io.test_trace import check_schemas, read_trace


@pytest.fixture(scope="module")
def robot():
    r = model.RobotModel("robosimian")
    yield r
    r.close()


def nominal_walk(robot, n: int = 5) -> Motion:
    torso = np.array([robot.nominal_torso(0.5 + 0.05 * k, 1.0, 0.1 * k) for k in range(n)])
    q = np.tile(robot.nominal_q(), (n, 1))
    q[:, 0] += 0.05 * np.arange(
        n
    )  # limb 1's first joint turns, so the links move relative to the torso
    feet = np.array([robot.foot_positions(t, qq) for t, qq in zip(torso, q, strict=True)])
    ones = np.ones(n, dtype=bool)
    return Motion(
        0.01,
        torso,
        q,
        feet,
        np.ones((n, 4), bool),
        ones,
        ~ones,
        ~ones,
        np.full(n, 0.1),
        np.zeros(n, int),
        joint_names=robot.joint_names,
    )


def test_tf_reproduces_link_poses(tmp_path, robot):
    motion = nominal_walk(robot)
    state = RunState(robot=robot, maps=ramp_maps(), motion=motion)
    path = write_trace(tmp_path / "trace.mcap", state, TraceOptions(rate_hz=None))
    summary, decoded, _, _ = read_trace(path)  # every message decoded (see read_trace)
    check_schemas(summary)
    msgs = {topic: [m for _, m in messages] for topic, messages in decoded.items()}
    assert len(msgs["/joint_states"]) == motion.n_ticks
    assert [j.name for j in msgs["/joint_states"][0].joints] == list(robot.joint_names)

    def vec(v, axes="xyz"):
        return np.array([getattr(v, a) for a in axes])

    k = 3
    tfs = {t.child_frame_id: t for t in msgs["/tf"][k].transforms}
    assert set(tfs) == {"base_link", *robot.link_names[1:]}
    base = tfs["base_link"]
    r_base = Rotation.from_quat(vec(base.rotation, "xyzw"))
    p_base = vec(base.translation)
    expected = robot.link_poses(motion.torso[k], motion.joints[k])
    for name, pose in zip(robot.link_names[1:], expected[1:], strict=True):
        t = tfs[name]
        p = p_base + r_base.apply(vec(t.translation))
        r = r_base * Rotation.from_quat(vec(t.rotation, "xyzw"))
        assert p == pytest.approx(pose[:3], abs=1e-9)
        assert abs(np.dot(r.as_quat(), pose[3:7])) == pytest.approx(1.0, abs=1e-9)

    # every link with URDF geometry draws it; the shapes follow their link's frame
    entities = msgs["/scene/robot"][0].entities
    assert len(entities) == len(robot.link_names)
    with_geometry = [
        name for name, s in zip(robot.link_names, robot.link_shapes(), strict=True) if s
    ]
    drawn = {e.id.removeprefix("link/"): e for e in entities}
    for name in with_geometry:
        e = drawn[name]
        n_prims = sum(len(getattr(e, k)) for k in ("cubes", "spheres", "cylinders", "models"))
        assert n_prims >= 1 and e.frame_locked
