"""Every robot runs the whole pipeline (issue 3): robot=laikago and robot=a1 work wherever
robot=robosimian does, with the step planner's and the gait's robot-scaled defaults
(dL, stability target, swing apex) taken from robots/<name>/robot.yaml.

A short climb of the ramp world (0.5 m of path), its maps at 5 cm and the crawl at 25 Hz,
so the three runs stay quick.
"""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.app import runner
from quadnav.app.config import compose
from quadnav.maps.scatter import foothold_spacing
from quadnav.planning.steps.torso_estimate import base_state_feet, estimate_torso
from quadnav.robot.spec_file import load_robot_file

SHORT_RAMP = (
    "world=ramp",
    "world.region=[0.0,0.0,3.0,2.6]",
    "world.start=[1.0,1.3,0.0]",
    "world.goal=[1.5,1.3,0.0]",
    "heightmap.resolution=0.05",
    "gait.rate_hz=25",
)


LAIKAGO_SHINS = pytest.mark.xfail(
    strict=True,
    reason="laikago's lower-leg boxes, 1.7 mm above flat ground in its nominal pose, come within "
    "the 1 mm contact margin of a 10 deg slope: an environment collision, so not a clean walk "
    "(it was counted 'ok' before success meant a clean walk); open in issue 15",
)


@pytest.mark.slow
@pytest.mark.parametrize(
    "robot", ["robosimian", pytest.param("laikago", marks=LAIKAGO_SHINS), "a1"]
)
def test_each_robot_climbs_the_ramp(robot, tmp_path):
    cfg = compose([*SHORT_RAMP, f"robot={robot}", f"hydra.run.dir={tmp_path / 'run'}"])
    row = runner.run(cfg, tmp_path / "run", skip_complete=False)
    assert row["status"] == "ok", row.get("message")
    assert row["goal_reached"] is True, row["goal_err_m"]
    assert row["ik_failures"] == 0
    assert row["min_stability_margin_m"] > 0
    # the robot's own dL: no step longer than it plus the foothold grid's spacing (0.5 m of
    # path at robosimian's 0.175 m would be ~3 cycles for every robot)
    dl = load_robot_file(robot).spec.step_length
    spacing = foothold_spacing(cfg.scatter.granularity, load_robot_file(robot).spec)
    walked = 0.5 - cfg.planner.steps.goal_threshold  # the walk may end this short of the goal
    assert row["n_steps"] >= 4 * walked / (dl + float(spacing))


def test_robot_scaled_defaults_keep_the_reports_numbers_for_robosimian():
    spec = load_robot_file("robosimian").spec
    assert (spec.step_length, spec.stability_target, spec.step_height) == (0.175, 0.25, 0.12)
    assert (spec.foothold_spacing, spec.limb_clearance) == (0.1, 0.02)
    cfg = compose([])
    assert cfg.planner.steps.dl is None and cfg.planner.steps.stability_target_m is None
    assert cfg.gait.step_height is None
    assert cfg.scatter.granularity is None and cfg.planner.steps.limb_clearance_m is None
    # a smaller robot's lengths scale with its nominal height (a1: 0.269 m)
    a1 = load_robot_file("a1").spec
    assert a1.foothold_spacing == pytest.approx(0.1 * 0.269 / 0.65)
    assert a1.limb_clearance == pytest.approx(0.02 * 0.269 / 0.65)


def test_estimated_torso_of_an_off_centre_base_state_is_the_torso():
    # laikago's base-state feet average 0.12 m behind its chassis origin: the torso a stance
    # implies is the mean of the feet minus that offset rotated to the heading
    base = load_robot_file("laikago").spec.base_state
    poses = np.array([[1.0, 2.0, 0.0], [-0.5, 0.3, 1.2], [2.0, -1.0, -2.8]])
    feet = base_state_feet(base, poses)
    np.testing.assert_allclose(estimate_torso(feet, base), poses, atol=1e-12)
    assert np.hypot(*(estimate_torso(feet)[0, :2] - poses[0, :2])) > 0.1  # the report's mean
