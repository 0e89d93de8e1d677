"""The example plugins of ``examples/plugins`` (issue 9), used from outside the package.

- In process: each plugin does what it promises on a map of known shape (a box: the
  penalty is known cell by cell; a wall: weighted A* expands fewer states and its path
  costs at most ``epsilon`` times the optimum).
- Through the command line (``python -m quadnav`` in a subprocess, cwd = the repository,
  ``PYTHONPATH`` = the repository and ``examples/plugins``): the plugins selected both ways
  (``hydra.searchpath`` + ``planner/body=weighted_astar``, and ``planner.body._target_=``
  without YAML) run and are recorded in result.json, and ``quadnav-report`` puts a plugin
  run beside the built-in one; a bad ``_target_`` ends in exactly one stderr line.

The pipeline runs use ``stop_after=body``: the plugins replace the maps and the body
planner, and the whole pipeline takes minutes (the later stages have their own tests; the
full run with both plugins on the obstacle world ends ``ok``, goal reached, see
examples/plugins/README.md).
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from quadnav.app.config import build, check_target, compose
from quadnav.collision.base import CollisionChecker
from quadnav.errors import ConfigError
from quadnav.maps.cost import CostModel
from quadnav.maps.gradient import gradient_map
from quadnav.maps.grid_map import GridMap
from quadnav.maps.report_cost import ReportCostModel
from quadnav.maps.terrain import TerrainMaps, terrain_maps
from quadnav.paths import REPO_ROOT
from quadnav.planning.body.astar import AStarBodyPlanner
from quadnav.planning.body.base import BodyPlanner
from quadnav.robot.model import RobotModel

PLUGINS = REPO_ROOT / "examples" / "plugins"
sys.path.insert(0, str(PLUGINS))  # what PYTHONPATH=examples/plugins does for a user

from quadnav_plugins import ObstaclePenaltyCostModel, WeightedAStarBodyPlanner  # noqa: E402

SEARCHPATH = "hydra.searchpath=[file://examples/plugins/conf]"  # relative to cwd = REPO_ROOT
# The weighted A*'s gain is measured on the report's step cost: without quadnav's turning and
# crabbing costs, which the 2-D terrain bound cannot see (with them, the optimal A*'s exact
# bound already expands fewer states than an inflated weak one)
REPORT_MOVES = ["planner.body.w_turn=0", "planner.body.w_crab=0"]
FAST = ["world=obstacle", "heightmap.resolution=0.05", "stop_after=body", *REPORT_MOVES]
# robosimian's nominal feet in the torso frame (robots/robosimian/robot.yaml)
BASE_STATE = np.array([[0.67, 0.61], [0.67, -0.61], [-0.67, -0.61], [-0.67, 0.61]])


# ---- in process: the plugins' behaviour -----------------------------------------------------


def flat(size=(4.0, 4.0), res=0.05) -> GridMap:
    return GridMap.from_region((0.0, 0.0, *size), res, fill=0.0, name="height")


def with_box(height: GridMap, x0, y0, x1, y1, z) -> GridMap:
    gx, gy = np.meshgrid(height.xs, height.ys)
    inside = (gx >= x0) & (gx <= x1) & (gy >= y0) & (gy <= y1)
    return height.with_data(np.where(inside, z, height.data))


def test_obstacle_penalty_fades_linearly_from_a_tall_box():
    model = ObstaclePenaltyCostModel(penalty_radius_m=0.5, penalty_weight=0.5)
    height = with_box(flat(), 1.5, 1.5, 2.5, 2.5, 0.5)  # a 1 m box, 0.5 m tall
    penalty = model.penalty(height)
    x, y = height.xs, height.ys
    row = int(np.argmin(np.abs(y - 2.0)))  # the line y = 2 through the box's middle
    # the box's west wall is the obstacle edge (x = 1.5); the penalty falls off westwards
    for d, expected in [(0.0, 0.5), (0.25, 0.25), (0.4, 0.1), (0.5, 0.0), (1.0, 0.0)]:
        col = int(np.argmin(np.abs(x - (1.5 - d))))
        assert penalty[row, col] == pytest.approx(expected, abs=1e-9), d
    # the cost map: the report's (0 on the flat floor far away) plus the penalty, clipped
    cost = model.build(height, gradient_map(height))
    report = ReportCostModel().build(height, gradient_map(height))
    assert cost.name == "cost" and cost.shape == height.shape
    assert np.allclose(cost.data, np.clip(report.data + penalty, 0, 1))
    assert cost.data[row, int(np.argmin(np.abs(x - 0.5)))] == 0.0


def test_obstacle_penalty_ignores_low_platforms_and_ramps():
    model = ObstaclePenaltyCostModel(obstacle_height_m=0.15)
    platform = with_box(flat(), 1.5, 1.5, 2.5, 2.5, 0.08)
    assert not model.obstacle_cells(platform).any()
    ramp = flat().with_data(np.tan(np.radians(10.0)) * flat().mesh_xy()[0])  # 10 degrees
    assert not model.obstacle_cells(ramp).any()
    assert np.array_equal(
        model.build(ramp, gradient_map(ramp)).data,
        ReportCostModel().build(ramp, gradient_map(ramp)).data,
    )


@pytest.mark.parametrize("key", ["obstacle_height_m", "penalty_radius_m", "penalty_weight"])
def test_obstacle_penalty_rejects_bad_parameters(key):
    with pytest.raises(ConfigError, match=rf"costmap\.{key}=-1"):
        ObstaclePenaltyCostModel(**{key: -1})


def wall_maps() -> tuple[TerrainMaps, tuple, tuple, tuple]:
    """A 10 x 6 m floor with a 0.8 m wall across the straight line from start to goal."""
    height = with_box(flat((10.0, 6.0), 0.05), 4.5, 1.0, 5.0, 5.0, 0.8)
    maps = terrain_maps(height, ReportCostModel())
    return maps, (0.0, 0.0, 10.0, 6.0), (1.5, 3.0, 0.0), (8.5, 3.0, 0.0)


def test_weighted_astar_expands_fewer_states_within_its_cost_bound():
    maps, region, start, goal = wall_maps()
    moves = {"w_turn": 0.0, "w_crab": 0.0}  # the report's step cost (see REPORT_MOVES)
    optimal = AStarBodyPlanner(**moves).plan(maps, region, BASE_STATE, start, goal)
    for eps in (1.5, 3.0):
        planner = WeightedAStarBodyPlanner(epsilon=eps, **moves)
        fast = planner.plan(maps, region, BASE_STATE, start, goal)
        assert fast.expansions < optimal.expansions / 2
        assert optimal.cost - 1e-9 <= fast.cost <= eps * optimal.cost
        assert np.allclose(fast.poses[-1], goal)
    same = WeightedAStarBodyPlanner(epsilon=1.0, **moves).plan(
        maps, region, BASE_STATE, start, goal
    )
    assert same.cost == pytest.approx(optimal.cost)


@pytest.mark.parametrize("eps", [0.5, -1, "x", math.inf])
def test_weighted_astar_rejects_epsilon_below_one(eps):
    with pytest.raises(ConfigError, match=r"planner\.body\.epsilon="):
        WeightedAStarBodyPlanner(epsilon=eps)


# ---- the option files and the type checks -------------------------------------------------

PLUGIN_OPTIONS = sorted(
    (str(f.parent.relative_to(PLUGINS / "conf")), f.stem)
    for f in (PLUGINS / "conf").rglob("*.yaml")
)
BASES = {"planner/body": BodyPlanner, "costmap": CostModel}


@pytest.mark.parametrize(
    ("group", "option"), PLUGIN_OPTIONS, ids=[f"{g}={o}" for g, o in PLUGIN_OPTIONS]
)
def test_plugin_option_composes_and_builds(group, option):
    cfg = compose([f"{group}={option}"], extra_search_path=[PLUGINS / "conf"])
    assert cfg.hydra.runtime.choices[group] == option
    node = OmegaConf.select(cfg, group.replace("/", "."))
    assert isinstance(build(node, BASES[group], group), BASES[group])


@pytest.mark.parametrize(
    ("group", "base", "target", "problem"),
    [
        (
            "collision",
            CollisionChecker,
            "quadnav_plugins.WeightedAStarBodyPlanner",
            "not a CollisionChecker",
        ),
        ("robot", RobotModel, "quadnav_plugins.ObstaclePenaltyCostModel", "not a RobotModel"),
        ("collision", CollisionChecker, "quadnav_plugins.nope.Checker", "has no attribute 'nope'"),
    ],
)
def test_check_target_needs_no_construction(group, base, target, problem):
    """Groups built from other stages' objects (robot, collision) can be checked up front."""
    with pytest.raises(ConfigError, match=rf"^{group}: _target_={target}.*{problem}"):
        check_target({"_target_": target}, base, group)


# ---- through the command line ----------------------------------------------------------------


def quadnav(*args: str, module: str = "quadnav") -> subprocess.CompletedProcess:
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(REPO_ROOT), str(PLUGINS)]),
        "OMP_NUM_THREADS": "1",
        "HYDRA_FULL_ERROR": "0",
    }
    return subprocess.run(
        [sys.executable, "-m", module, *args],
        cwd=REPO_ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=600,
    )


@pytest.mark.slow
def test_plugins_selected_both_ways_run_and_appear_in_the_report(tmp_path, capsys):
    # 1. the YAML way, swept beside the built-in planner: the README's command
    sweep = tmp_path / "sweep"
    proc = quadnav(
        "-m", SEARCHPATH, "planner/body=astar,weighted_astar", "costmap=obstacle_penalty",
        *FAST, f"hydra.sweep.dir={sweep}",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = {
        r["planner_body"]: r
        for r in map(json.loads, map(Path.read_text, sweep.glob("*/result.json")))
    }
    assert set(rows) == {"astar", "weighted_astar"}
    assert all(r["status"] == "stopped" and r["complete"] for r in rows.values())
    assert all(r["costmap"] == "obstacle_penalty" for r in rows.values())
    assert rows["weighted_astar"]["hl_expansions"] < rows["astar"]["hl_expansions"] / 2

    # 2. the _target_ way, no YAML (the extra keys take the class's defaults)
    run = tmp_path / "target"
    proc = quadnav(
        "planner.body._target_=quadnav_plugins.WeightedAStarBodyPlanner",
        "+planner.body.epsilon=3.0",
        "costmap._target_=quadnav_plugins.ObstaclePenaltyCostModel",
        *FAST, f"hydra.run.dir={run}",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr[-3000:]
    row = json.loads((run / "result.json").read_text())
    assert row["status"] == "stopped" and row["complete"]
    # the row names the option file the target replaced; the overrides and the saved
    # config name the plugin
    assert "planner.body._target_=quadnav_plugins.WeightedAStarBodyPlanner" in row["overrides"]
    saved = OmegaConf.load(run / ".hydra" / "config.yaml")
    assert saved.planner.body._target_ == "quadnav_plugins.WeightedAStarBodyPlanner"
    assert saved.costmap._target_ == "quadnav_plugins.ObstaclePenaltyCostModel"
    assert row["hl_expansions"] < rows["astar"]["hl_expansions"] / 2

    # 3. quadnav-report: the plugin runs beside the built-in one, in one table
    from quadnav.app.cli import report_main

    with pytest.raises(SystemExit) as done:
        report_main([str(sweep), str(run), "--by", "planner_body", "--out", str(tmp_path / "t")])
    assert done.value.code == 0
    table = capsys.readouterr().out
    lines = [line for line in table.splitlines() if line.startswith("| ")]
    assert "| astar |" in table and "| weighted_astar |" in table
    # the _target_ run is labelled by its class, not by the option file it replaced
    assert "| quadnav_plugins.WeightedAStarBodyPlanner |" in table
    assert len(lines) == 2 + 3  # header, rule, and the three planners


BAD = {
    "missing module": (
        ["planner.body._target_=no_such_pkg.Planner"],
        ["planner/body", "no_such_pkg", "cannot import"],
    ),
    "missing class": (
        ["costmap._target_=quadnav_plugins.NoSuchCost"],
        ["costmap", "has no attribute 'NoSuchCost'"],
    ),
    "not a subclass": (
        ["planner.body._target_=quadnav_plugins.ObstaclePenaltyCostModel"],
        ["planner/body", "ObstaclePenaltyCostModel", "not a BodyPlanner"],
    ),
    "unknown argument": (
        [SEARCHPATH, "planner/body=weighted_astar", "+planner.body.colour=red"],
        ["planner/body", "WeightedAStarBodyPlanner", "'colour'", "does not take"],
    ),
    "bad parameter": (
        [SEARCHPATH, "planner/body=weighted_astar", "planner.body.epsilon=0.5"],
        ["planner/body", "planner.body.epsilon=0.5", ">= 1"],
    ),
}


@pytest.mark.slow
@pytest.mark.parametrize("case", list(BAD))
def test_a_bad_plugin_ends_in_one_line(tmp_path, case):
    overrides, words = BAD[case]
    proc = quadnav(*overrides, *FAST, f"hydra.run.dir={tmp_path / 'run'}")
    assert proc.returncode != 0
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("quadnav: error: ")
    for word in words:
        assert word in lines[0], lines[0]
    assert not (tmp_path / "run").exists()  # refused before any work started
