"""Bad robot specs: one InputError naming the file and the key."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml

from quadnav.app.config import build
from quadnav.errors import ConfigError, InputError
from quadnav.paths import ROBOTS_DIR
from quadnav.robot.model import RobotModel


def _copy_spec(tmp_path: Path, edit) -> Path:
    src = ROBOTS_DIR / "robosimian"
    dst = tmp_path / "robo"
    shutil.copytree(src, dst)
    raw = yaml.safe_load((dst / "robot.yaml").read_text())
    edit(raw, dst)
    (dst / "robot.yaml").write_text(yaml.safe_dump(raw))
    return dst / "robot.yaml"


def test_missing_urdf(tmp_path):
    path = _copy_spec(tmp_path, lambda raw, d: raw.update(urdf="nope.urdf"))
    with pytest.raises(InputError, match=r"robot\.yaml: key 'urdf'.*nope\.urdf.*does not exist"):
        RobotModel(str(path))


def test_urdf_that_does_not_parse(tmp_path):
    def edit(raw, d):
        (d / "broken.urdf").write_text("<robot name='x'><link name='a'></robot")
        raw["urdf"] = "broken.urdf"

    with pytest.raises(InputError, match=r"robot\.yaml: key 'urdf'.*broken\.urdf.*does not parse"):
        RobotModel(str(_copy_spec(tmp_path, edit)))


def test_foot_link_not_in_urdf(tmp_path):
    path = _copy_spec(tmp_path, lambda raw, d: raw["limbs"][2].update(foot_link="hoof"))
    with pytest.raises(InputError, match=r"robot\.yaml: key limbs\[number=3\]\.foot_link='hoof'"):
        RobotModel(str(path))


@pytest.mark.parametrize("numbers", [[1, 2, 3, 3], [0, 1, 2, 3], [1, 2, 3, 5]])
def test_limb_numbering_not_a_permutation(tmp_path, numbers):
    def edit(raw, d):
        for limb, n in zip(raw["limbs"], numbers, strict=True):
            limb["number"] = n

    with pytest.raises(
        InputError, match=r"robot\.yaml: key 'limbs\[\]\.number'.*permutation of 1, 2, 3, 4"
    ):
        RobotModel(str(_copy_spec(tmp_path, edit)))


def test_missing_spec_and_bad_parameter():
    with pytest.raises(InputError, match="robot spec .*nosuchbot.*does not exist"):
        RobotModel("nosuchbot")
    with pytest.raises(ConfigError, match="robot.ik_tolerance=-1"):
        RobotModel("a1", ik_tolerance=-1)


@pytest.mark.parametrize("name", ["robosimian", "laikago", "a1"])
def test_every_robot_option_builds(cfg_factory, name):
    cfg = cfg_factory(f"robot={name}")
    model = build(cfg.robot, RobotModel, "robot")
    assert model.spec.name == name and model.name == name
    assert len(model.joint_names) == 4 * model.n_limb_joints
