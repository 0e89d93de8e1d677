"""Every robot runs the whole pipeline (issue 3): robot=laikago and robot=a1 work wherever
robot=robosimian does, with the step planner's and the gait's robot-scaled defaults
(dL, stability target, swing apex) taken from robots/<name>/robot.yaml.

A short climb of the ramp world on a fine height map, so the three runs stay quick.
"""

from __future__ import annotations

import pytest

from quadnav import pipeline
from quadnav.config import compose
from quadnav.robot.spec_file import load_robot_file

SHORT_RAMP = (
    "world=ramp",
    "world.region=[0.0,0.0,3.0,2.6]",
    "world.start=[1.0,1.3,0.0]",
    "world.goal=[1.8,1.3,0.0]",
    "heightmap.resolution=0.05",
)


@pytest.mark.slow
@pytest.mark.parametrize("robot", ["robosimian", "laikago", "a1"])
def test_each_robot_climbs_the_ramp(robot, tmp_path):
    cfg = compose([*SHORT_RAMP, f"robot={robot}", f"hydra.run.dir={tmp_path / 'run'}"])
    row = pipeline.run(cfg, tmp_path / "run", skip_complete=False)
    assert row["status"] == "ok", row.get("message")
    assert row["goal_reached"] is True, row["goal_err_m"]
    assert row["ik_failures"] == 0
    assert row["min_stability_margin_m"] > 0
    # the robot's own dL: no step longer than it plus the foothold grid's spacing (0.8 m of
    # path at robosimian's 0.175 m would be ~5 cycles for every robot)
    dl = load_robot_file(robot).spec.step_length
    assert row["n_steps"] >= 4 * 0.8 / (dl + float(cfg.scatter.granularity))


def test_robot_scaled_defaults_keep_the_reports_numbers_for_robosimian():
    spec = load_robot_file("robosimian").spec
    assert (spec.step_length, spec.stability_target, spec.step_height) == (0.175, 0.25, 0.12)
    cfg = compose([])
    assert cfg.planner.steps.dl is None and cfg.planner.steps.stability_target_m is None
    assert cfg.gait.step_height is None
