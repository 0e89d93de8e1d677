"""Forward kinematics (``robot/kinematics.py`` through ``RobotModel``) against pybullet's
own, at random joint angles within the limits and random torso poses, for every robot."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quadnav.robot.transforms import quat_to_matrix

ROBOTS = ("robosimian", "laikago", "a1")
FAST = settings(max_examples=25, deadline=None, database=None)


class Bullet:
    """One robot loaded in its own DIRECT pybullet client, posed by hand."""

    def __init__(self, model) -> None:
        self.client = p.connect(p.DIRECT)
        self.body = p.loadURDF(str(model.spec.urdf), physicsClientId=self.client)
        self.joint, self.link = {}, {}
        for j in range(p.getNumJoints(self.body, physicsClientId=self.client)):
            info = p.getJointInfo(self.body, j, physicsClientId=self.client)
            self.joint[info[1].decode()] = j
            self.link[info[12].decode()] = j
        # pybullet places a body by its base's inertial frame; the URDF base frame is that
        # frame times the inverse of the base link's inertial offset
        pos, orn = p.getDynamicsInfo(self.body, -1, physicsClientId=self.client)[3:5]
        self.inertial = (pos, orn)

    def pose(self, torso: np.ndarray, q: np.ndarray, joint_names) -> None:
        """Put the URDF base frame at ``torso`` (x, y, z, qx, qy, qz, qw), joints at ``q``."""
        ipos, iorn = self.inertial
        pos, orn = p.multiplyTransforms(torso[:3].tolist(), torso[3:].tolist(), ipos, iorn)
        p.resetBasePositionAndOrientation(self.body, pos, orn, physicsClientId=self.client)
        for name, value in zip(joint_names, q, strict=True):
            p.resetJointState(
                self.body, self.joint[name], float(value), physicsClientId=self.client
            )

    def link_frame(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        state = p.getLinkState(
            self.body, self.link[name], computeForwardKinematics=True, physicsClientId=self.client
        )
        return np.array(state[4]), quat_to_matrix(np.array(state[5]))

    def close(self) -> None:
        p.disconnect(self.client)


@pytest.fixture(scope="module")
def bullets(models):
    made: dict[str, tuple] = {}

    def get(name):
        if name not in made:
            m = models(name)
            made[name] = (m, Bullet(m))
        return made[name]

    yield get
    for _, b in made.values():
        b.close()


def _unit_quat(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


@FAST
@given(
    name=st.sampled_from(ROBOTS),
    u=st.lists(st.floats(0.0, 1.0), min_size=28, max_size=28),
    xyz=st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(0, 2)),
    quat=st.tuples(*[st.floats(-1, 1)] * 4).filter(lambda v: np.linalg.norm(v) > 0.1),
)
def test_link_frames_match_pybullet_at_random_postures(bullets, name, u, xyz, quat):
    m, bullet = bullets(name)
    n = len(m.joint_names)
    q = m.lower + np.array(u[:n]) * (m.upper - m.lower)
    torso = np.array([*xyz, *_unit_quat(quat)])
    bullet.pose(torso, q, m.joint_names)
    poses = m.link_poses(torso, q)
    frames = 0
    for k, link in enumerate(m.link_names):
        if link not in bullet.link:
            continue  # the base link
        pos, rot = bullet.link_frame(link)
        np.testing.assert_allclose(poses[k, :3], pos, atol=1e-6, err_msg=f"{name} {link}")
        np.testing.assert_allclose(quat_to_matrix(poses[k, 3:]), rot, atol=1e-6)
        frames += 1
    assert frames == len(m.link_names) - 1
    # the feet as the model reports them: the foot links' frames less the sole offset
    feet = m.foot_positions(torso, q)
    for i, link in enumerate(m.spec.foot_links):
        pos, _ = bullet.link_frame(link)
        assert np.linalg.norm(feet[i] - pos) == pytest.approx(m.sole_offset, abs=1e-6)
