"""The support margin is resolved once, in the robot: the crawl and the step planner's
torso-shift check read the same number (issue 13: they used to disagree)."""

from __future__ import annotations

import pytest

from quadnav.app.config import build, compose
from quadnav.app.overrides import check_overrides
from quadnav.errors import ConfigError
from quadnav.robot.model import RobotModel


def test_robot_support_margin_overrides_the_spec_for_every_stage(tmp_path):
    cfg = compose(["robot.support_margin=0.12", f"robot.reach_cache_dir={tmp_path}"])
    model = build(cfg.robot, RobotModel, "robot")
    try:
        assert model.spec.support_margin == 0.12
        assert model.file.spec.support_margin == 0.05  # robots/robosimian/robot.yaml's, untouched
    finally:
        model.close()


def test_the_gait_has_no_margin_of_its_own():
    problem = check_overrides(["gait.support_margin=0.1"])
    assert problem is not None and "support_margin" in problem


def test_a_bad_margin_names_the_key(tmp_path):
    with pytest.raises(ConfigError, match=r"robot.support_margin=-0.1: must be a number >= 0"):
        RobotModel("robosimian", support_margin=-0.1, reach_cache_dir=str(tmp_path))
