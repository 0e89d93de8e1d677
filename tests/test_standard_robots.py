"""The standard quadrupeds from example-robot-data walk the whole pipeline (issue 18).

Each robot crawls 0.5 m over a small flat world for real (maps at 5 cm, the crawl at
25 Hz, so the runs stay quick) and must succeed cleanly: the goal reached, 0 IK-failure
ticks, no collision. The trace must carry the robot's own joints and feet.

Needs example-robot-data (the [robots] extra; the [test] extra installs it): without it
the tests skip, and the one below checks that the error says what to install.
"""

from __future__ import annotations

import sys
import textwrap
from importlib import metadata

import pytest
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

from quadnav.app import runner
from quadnav.app.config import build, compose
from quadnav.errors import MissingDependency
from quadnav.io.trace_topics import JOINT_STATES, TF
from quadnav.maps.scatter import foothold_spacing
from quadnav.robot.model import RobotModel
from quadnav.robot.spec_file import load_robot_file

HAVE_ROBOT_DATA = bool(list(metadata.distributions(name="example-robot-data")))
NEEDS_ROBOT_DATA = pytest.mark.skipif(
    not HAVE_ROBOT_DATA, reason="example-robot-data is not installed (pip install '.[robots]')"
)
STANDARD = ["go1", "go2", "anymal_c", "solo12", "hyq"]

SHORT_FLAT = (
    "world=flat",
    "world.region=[0.0,0.0,3.0,2.6]",
    "world.start=[1.0,1.3,0.0]",
    "world.goal=[1.5,1.3,0.0]",
    "heightmap.resolution=0.05",
    "gait.rate_hz=25",
)


def _last_messages(trace, topics):
    """The last decoded message of each topic in ``topics``."""
    last = {}
    with open(trace, "rb") as f:
        for _, channel, _, proto in make_reader(
            f, decoder_factories=[DecoderFactory()]
        ).iter_decoded_messages(topics=list(topics)):
            last[channel.topic] = proto
    return last


@NEEDS_ROBOT_DATA
@pytest.mark.slow
@pytest.mark.parametrize("robot", STANDARD)
def test_each_standard_robot_walks_flat_ground_cleanly(robot, tmp_path):
    cfg = compose([*SHORT_FLAT, f"robot={robot}", f"robot.reach_cache_dir={tmp_path / 'reach'}"])
    row = runner.run(cfg, tmp_path / "run", skip_complete=False)
    assert row["status"] == "ok", row.get("message")
    assert row["success"] is True, row["failure_reasons"]
    assert row["goal_reached"] is True, row["goal_err_m"]
    assert row["ik_failures"] == 0
    assert row["self_collision_s"] == 0 and row["env_collision_s"] == 0
    assert row["min_stability_margin_m"] > 0
    spec = load_robot_file(robot).spec
    # the robot's own dL: the 0.5 m walked, less the step planner's goal threshold, takes
    # at least one full cycle per dL plus the footholds' spacing (the grid's rounding)
    spacing = foothold_spacing(cfg.scatter.granularity, spec)  # null: the robot's
    walked = 0.5 - cfg.planner.steps.goal_threshold
    assert row["n_steps"] >= 4 * walked / (spec.step_length + float(spacing))
    # the trace is of this robot: its joints in /joint_states, its feet among the /tf frames
    last = _last_messages(tmp_path / "run" / "trace.mcap", [TF[0], JOINT_STATES[0]])
    joints = [j.name for j in last[JOINT_STATES[0]].joints]
    assert joints == [j for limb in spec.limbs for j in limb.joints]
    frames = {t.child_frame_id for t in last[TF[0]].transforms}
    assert set(spec.foot_links) <= frames
    figures = tmp_path / "run" / "figures"
    assert all((figures / f).is_file() for f in ("cost_map.png", "foot_heights.png"))


def test_missing_robot_data_reaches_the_command_line_as_a_missing_package(tmp_path, monkeypatch):
    # a robot whose constructor looks for example-robot-data on a search path without it:
    # build() must pass the MissingDependency on (exit 3, "install quadnav[robots]"), not
    # turn it into a config error
    (tmp_path / "robot_without_data.py").write_text(
        textwrap.dedent(
            """
            from quadnav.robot.model import RobotModel
            from quadnav.robot.package_paths import example_robot_data_root

            class Robot(RobotModel):
                def __init__(self, search: str) -> None:
                    example_robot_data_root("robot spec go1", search_path=(search,))
            """
        )
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        with pytest.raises(MissingDependency, match=r"'example-robot-data'.*quadnav\[robots\]"):
            build(
                {"_target_": "robot_without_data.Robot", "search": str(tmp_path)},
                RobotModel,
                "robot",
            )
    finally:
        sys.modules.pop("robot_without_data", None)
