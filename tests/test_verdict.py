"""A run succeeds only on a clean walk: the verdict's rules, and each status on a real run."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from quadnav_cli import REPO, run_cli

from quadnav.verdict import WALK_FAILURES, failure_reasons

CLEAN = {
    "goal_reached": True,
    "ik_failures": 0,
    "self_collision_s": 0.0,
    "env_collision_s": 0.0,
    "min_stability_margin_m": 0.08,
}
REPLAY = {"sim_fell": False, "sim_goal_err_m": 0.05}


def test_a_clean_walk_has_no_reason():
    assert failure_reasons(CLEAN, tolerance=0.2, replayed=False) == []
    assert failure_reasons({**CLEAN, **REPLAY}, tolerance=0.2, replayed=True) == []


@pytest.mark.parametrize(
    ("change", "reason"),
    [
        ({"goal_reached": False}, "off_goal"),
        ({"ik_failures": 1}, "ik_failure"),
        ({"self_collision_s": 0.01}, "self_collision"),
        ({"env_collision_s": 0.01}, "env_collision"),
        ({"min_stability_margin_m": 0.0}, "unstable"),  # on the edge is not stable
        ({"min_stability_margin_m": -0.02}, "unstable"),
    ],
)
def test_each_defect_is_its_own_reason(change, reason):
    assert failure_reasons({**CLEAN, **change}, tolerance=0.2, replayed=False) == [reason]


def test_a_replay_must_stay_up_and_end_at_the_goal():
    assert failure_reasons({**CLEAN, **REPLAY, "sim_fell": True}, 0.2, True) == ["sim_fell"]
    off = {**CLEAN, **REPLAY, "sim_goal_err_m": 0.25}
    assert failure_reasons(off, 0.2, True) == ["sim_off_goal"]
    assert failure_reasons(off, 0.3, True) == []
    # sim metrics only count when a replay ran
    assert failure_reasons({**CLEAN, "sim_fell": True}, 0.2, False) == []


def test_reasons_come_in_order_and_nothing_unmeasured_passes():
    everything = {
        "goal_reached": False,
        "ik_failures": 3,
        "self_collision_s": 1.0,
        "env_collision_s": 1.0,
        "min_stability_margin_m": -1.0,
        "sim_fell": True,
        "sim_goal_err_m": 3.0,
    }
    assert failure_reasons(everything, 0.2, True) == list(WALK_FAILURES)
    assert failure_reasons({}, 0.2, True) == list(WALK_FAILURES)


# ---- each status on a small world made to produce it (the real pipeline, via the CLI) --------

# test-only robots: robosimian with one edit of its URDF (each occurrence of old -> new), written
# into the test's tmp_path; "robot.spec={name}" in MADE_TO_FAIL walks it. The kinematics are
# robosimian's: the walk still reaches the goal, and only the one check that the edit aims at fails
FOOT1_MASS = (
    '<link name="limb1_foot">\n    <inertial>\n      <origin xyz="0 0 0"/>\n      <mass value='
)
TEST_ROBOTS = {
    # the torso box 0.8 m wide and 0.5 m tall (robosimian's: 0.41 x 0.25): every thigh is inside it
    "fat_torso": ('<box size="0.94 0.41 0.25"/>', '<box size="0.94 0.8 0.5"/>'),
    # a 200 kg front-left foot (robosimian's: 0.5 kg), more than all the rest of the robot
    "heavy_foot": (FOOT1_MASS + '"0.5"/>', FOOT1_MASS + '"200"/>'),
}


def robosimian_variant(folder: Path, name: str) -> Path:
    """The robot.yaml of robots/robosimian's spec and URDF with TEST_ROBOTS[name]'s edit."""
    old, new = TEST_ROBOTS[name]
    src = REPO / "robots" / "robosimian"
    urdf = (src / "robosimian.urdf").read_text()
    assert old in urdf, f"{name}: robosimian.urdf has no {old!r} any more"
    spec = (src / "robot.yaml").read_text()
    assert spec.count("name: robosimian\n") == 1 and "urdf: robosimian.urdf" in spec
    out = folder / name
    out.mkdir(parents=True)
    (out / "robosimian.urdf").write_text(urdf.replace(old, new))
    (out / "robot.yaml").write_text(spec.replace("name: robosimian\n", f"name: {name}\n"))
    return out / "robot.yaml"


def with_test_robots(overrides: list[str], folder: Path) -> list[str]:
    """``overrides`` with each ``{name}`` of TEST_ROBOTS replaced by that robot's spec path."""
    out = []
    for item in overrides:
        for name in TEST_ROBOTS:
            if "{" + name + "}" in item:
                item = item.replace("{" + name + "}", str(robosimian_variant(folder, name)))
        out.append(item)
    return out


# overrides on world=step that make the walk fail in one known way, and the status expected
MADE_TO_FAIL = {
    # the step planner stops 2.4 m short: the walk is clean but ends far from the goal
    "off_goal": ["planner.steps.goal_threshold=3.0"],
    # one damped-least-squares iteration per tick: most ticks miss their targets
    "ik_failure": ["robot.ik_max_iterations=1"],
    # the fat torso holds its own thighs: in self-collision at every tick of an otherwise clean walk
    "self_collision": ["robot.spec={fat_torso}"],
    # every link within 0.2 m of the ground touches it
    "env_collision": ["collision.contact_margin=0.2"],
    # the links' centre of mass, not the torso, judged: the heavy foot drags it out when it swings
    "unstable": ["robot.spec={heavy_foot}", "gait.com=links"],
    # a torso that tilts by a thousandth of a degree has fallen (the replay tilts ~0.07 deg)
    "sim_fell": ["sim=pybullet", "sim.fall_tilt_deg=0.001"],
    # the kinematic walk ends exactly on the goal; the replay, standing, some tenths of a mm off
    "sim_off_goal": ["sim=pybullet", "goal_tolerance_m=0.0001"],
}


@pytest.mark.slow
@pytest.mark.parametrize("status", MADE_TO_FAIL, ids=list(MADE_TO_FAIL))
def test_a_dirty_walk_fails_with_its_status_and_exit_code_1(tmp_path, status):
    out = tmp_path / "run"
    overrides = with_test_robots(MADE_TO_FAIL[status], tmp_path / "robots")
    # open loop: the closed loop would try to re-plan round every made-up defect first
    proc = run_cli(
        "world=step", "trace.rate_hz=5", "gait.max_replans=0", *overrides, f"hydra.run.dir={out}"
    )
    row = json.loads((out / "result.json").read_text())
    assert proc.returncode == 1, proc.stderr[-2000:]
    assert row["success"] is False and row["status"] == status, row["message"]
    assert row["failure_reasons"][0] == status
    assert row["message"].startswith("not a clean walk: " + status)
    if overrides != MADE_TO_FAIL[status]:  # a test robot: nothing else is wrong with the walk
        assert row["failure_reasons"] == [status] and row["goal_reached"] is True
    assert f"step: {status}" in proc.stdout


@pytest.mark.slow
def test_the_same_world_walked_cleanly_is_a_success(tmp_path):
    out = tmp_path / "run"
    proc = run_cli("world=step", "trace.rate_hz=5", f"hydra.run.dir={out}")
    row = json.loads((out / "result.json").read_text())
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert row["success"] is True and row["status"] == "ok" and row["failure_reasons"] == []
    assert row["ik_failures"] == 0 and row["env_collision_s"] == 0.0
