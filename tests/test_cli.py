"""The ``quadnav`` command end to end: a run directory, and bad input as one clear line."""

from __future__ import annotations

import json
import time

import pytest
from quadnav_cli import run_cli

# (overrides, a fragment the one error line must contain)
BAD_INPUT = {
    "unknown world": (["world=nosuch"], "Could not find 'world/nosuch'"),
    "unknown backend": (["collision=bullet3"], "Could not find 'collision/bullet3'"),
    "missing mesh": (["world=mesh", "world.path=/no/such/terrain.obj"], "world.path=/no/such"),
    "start outside": (["world.start=[20,3,0]"], "world.start=[20, 3, ...] lies outside"),
    "goal outside": (["world.goal=[5,-4,0]"], "world.goal="),
    "resolution zero": (["heightmap.resolution=0"], "heightmap.resolution=0"),
    "typo in a key": (["planner.body.dxx=0.1"], "dxx"),
    "wrong type": (["planner.body.dx=fail"], "planner.body.dx=fail"),
    "trace rate": (["trace.rate_hz=-5"], "trace.rate_hz=-5"),
    "start in a box": (
        ["world=obstacle", "world.start=[4.0,2.6,0]"],
        "world.start=[4.0, 2.6, 0.0] lies inside the obstacle box_a",
    ),
    "resolution a word": (["heightmap.resolution=fine"], "heightmap.resolution='fine': must be"),
    "mesh spacing too fine": (
        ["world=fractal", "world.spacing=0.0001"],
        "world.spacing=0.0001: a grid of",
    ),
    "octaves not an integer": (["world=fractal", "world.octaves=2.5"], "world.octaves=2.5"),
    "resolution too fine": (
        ["heightmap.resolution=0.0001"],
        "heightmap.resolution=0.0001: a grid of 6e+09 cells over 10 x 6 m",
    ),
}


@pytest.mark.parametrize("case", BAD_INPUT, ids=list(BAD_INPUT))
def test_bad_input_ends_with_one_line_naming_the_problem(tmp_path, case):
    overrides, fragment = BAD_INPUT[case]
    proc = run_cli(*overrides, f"hydra.run.dir={tmp_path / 'run'}", timeout=120)
    assert proc.returncode != 0
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("quadnav: error:") and fragment in lines[0], lines[0]
    assert "Traceback" not in proc.stderr + proc.stdout


def test_a_mesh_with_a_nan_vertex_is_refused_naming_world_path(tmp_path):
    mesh = tmp_path / "holey.obj"
    corners = "v 0 0 0\nv 4 0 0\nv 4 3 0\nv 0 3 0\nv 2 1.5 nan\n"
    mesh.write_text(corners + "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\nf 1 2 3\nf 1 3 4\n")
    proc = run_cli("world=mesh", f"world.path={mesh}", f"hydra.run.dir={tmp_path / 'run'}")
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert proc.returncode == 2 and len(lines) == 1, proc.stderr
    assert lines[0].startswith(f"quadnav: error: world.path={mesh}: 1 vertices with non-finite")


@pytest.mark.slow
def test_maps_run_writes_the_run_directory(tmp_path):
    out = tmp_path / "run"
    began = time.perf_counter()
    proc = run_cli(
        "world=step", "heightmap.resolution=0.05", "stop_after=maps", f"hydra.run.dir={out}"
    )
    elapsed = time.perf_counter() - began
    assert proc.returncode == 0, proc.stderr
    for name in ("height", "gradient", "cost", "scatter"):
        assert (out / "maps" / f"{name}.pkl").is_file()
    assert (out / "figures" / "cost_map.png").is_file() and (out / "trace.mcap").is_file()
    row = json.loads((out / "result.json").read_text())
    assert (
        row["status"] == "stopped"
        and row["success"] is None
        and row["complete"]
        and row["world"] == "step"
    )
    assert row["hl_search_s"] is None  # later stages not run
    assert 0 < row["map_build_s"] < elapsed  # seconds, a part of the process's


def test_unreachable_goal_is_a_status_not_a_crash(tmp_path):
    """A goal beside a 0.8 m box, its feet on the box: the run ends with a status and exit 1,
    the row is written. (A goal inside the box is bad input, refused before any work.)"""
    out = tmp_path / "run"
    began = time.perf_counter()
    proc = run_cli(
        "world=obstacle", "world.goal=[4.0,1.4,0.0]", "stop_after=body", f"hydra.run.dir={out}"
    )
    elapsed = time.perf_counter() - began
    assert proc.returncode == 1, proc.stderr
    row = json.loads((out / "result.json").read_text())
    assert row["status"] in ("invalid_goal", "no_body_path") and row["failed_stage"] == "body"
    assert row["message"] and 0 < row["map_build_s"] < elapsed
    assert "Traceback" not in proc.stderr


def test_a_run_dir_holding_another_run_is_refused(tmp_path):
    out = tmp_path / "run"
    first = run_cli(
        "world=step", "heightmap.resolution=0.1", "stop_after=world", f"hydra.run.dir={out}"
    )
    assert first.returncode == 0, first.stderr
    again = run_cli(
        "world=step", "heightmap.resolution=0.1", "stop_after=world", f"hydra.run.dir={out}"
    )
    assert again.returncode == 0 and "skipping" in again.stderr + again.stdout
    other = run_cli("world=ramp", "stop_after=world", f"hydra.run.dir={out}")
    assert other.returncode == 2 and "already holds a finished run" in other.stderr


def test_an_interrupted_run_keeps_a_readable_trace_and_reruns(tmp_path, monkeypatch, cfg_factory):
    """Ctrl-C in the middle of the pipeline: what was made is written, the row is incomplete."""
    from mcap.reader import make_reader

    from quadnav import pipeline
    from quadnav.app.runner import run
    from quadnav.io.results import is_complete

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(pipeline, "terrain_maps", interrupted)
    out = tmp_path / "run"
    with pytest.raises(KeyboardInterrupt):
        run(cfg_factory("world=step", "heightmap.resolution=0.1"), out)
    row = json.loads((out / "result.json").read_text())
    assert row["status"] == "error" and row["message"] == "interrupted"
    assert row["failed_stage"] == "maps" and not is_complete(out)
    with open(out / "trace.mcap", "rb") as f:
        assert make_reader(f).get_summary() is not None


def test_pybullet_prints_no_banner(tmp_path):
    proc = run_cli(
        "world=step",
        "heightmap=pybullet",
        "heightmap.resolution=0.1",
        "stop_after=maps",
        f"hydra.run.dir={tmp_path / 'run'}",
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert "build time" not in proc.stdout + proc.stderr
    assert proc.stdout.strip().startswith("quadnav: step: stopped")


def test_help_starts_with_what_the_app_does_and_its_exit_codes():
    proc = run_cli("--help", timeout=60)
    assert proc.returncode == 0
    head = proc.stdout.split("== Configuration groups ==")[0]
    assert head.startswith("quadnav: plan and walk a quadruped")
    assert "quadnav-report" in head and "Exit codes: 0" in head and "3 a missing" in head
    assert "world: blocks, cinder_blocks, flat" in proc.stdout  # then Hydra's groups


def test_a_launcher_or_sweeper_whose_plugin_is_missing_is_a_missing_package():
    """`experiment=tune_steps` without the [tune] extra: Hydra says it cannot find
    'hydra/sweeper/optuna'; that is hydra-optuna-sweeper not installed (exit 3), not a config
    mistake (exit 2). An option Hydra cannot find whose plugin is installed stays a mistake."""
    from quadnav.app.overrides import PLUGINS, _raise_missing_plugin
    from quadnav.errors import MissingDependency

    message = "In 'hydra/config': Could not find 'hydra/sweeper/optuna'"
    with pytest.raises(MissingDependency, match="hydra-optuna-sweeper"):
        _raise_missing_plugin(message, find_spec=lambda module: None)
    _raise_missing_plugin(message, find_spec=lambda module: object())  # installed: no raise
    _raise_missing_plugin("Could not find 'hydra/sweeper/optunaa'", lambda module: None)
    assert {"hydra/launcher/ray", "hydra/launcher/joblib", "hydra/sweeper/optuna"} <= set(PLUGINS)
