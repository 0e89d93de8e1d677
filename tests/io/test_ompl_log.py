"""quadnav-report --ompl-log: OMPL benchmark logs that OMPL's own parser reads into the
Planner Arena database.

The parser is the real one: ``ompl.tools.readBenchmarkLog`` and ``computeViews``, the code
behind the ``ompl_benchmark_statistics`` command that ships with the ``ompl`` package.
"""

from __future__ import annotations

import sqlite3

import numpy as np
import pytest
import yaml

from quadnav.io import pickles
from quadnav.io.ompl_log import (
    PLANNER_STATUS,
    RUN_PROPERTIES,
    Experiment,
    PlannerRuns,
    format_log,
    planner_status,
)
from quadnav.io.results import empty_row, write_result
from quadnav.io.tables import main
from quadnav.planning.body.base import BodyPath

ompl_tools = pytest.importorskip("ompl.tools")

ASTAR = {
    "_target_": "quadnav.planning.body.astar.AStarBodyPlanner",
    "dx": 0.1,
    "w_h": 1.0,
    "time_budget_s": 20.0,
    "max_height_spread_m": None,
}
OMPL = {
    "_target_": "quadnav.planning.body.ompl_planner.OmplBodyPlanner",
    "planner": "RRTConnect",
    "time_limit_s": 1.0,
    "simplify": True,
    "seed": "${seed}",
}


def _run(d, world, seed, option, settings, overrides=(), plan_cost=None, **fields):
    """A run directory: result.json, .hydra/config.yaml and (optionally) plan.pkl."""
    row = empty_row()
    row.update(world=world, seed=seed, planner_body=option, robot="robosimian", status="stopped")
    row.update(
        choices={"world": world, "planner/body": option, "robot": "robosimian"},
        overrides=[f"world={world}", f"seed={seed}", f"planner/body={option}", *overrides],
        world_start=[1.5, 3.0, 0.0],
        world_goal=[8.5, 3.0, 0.0],
        machine="Linux x86_64",
        quadnav_version="0.1.0",
    )
    row.update(fields)
    (d / ".hydra").mkdir(parents=True)
    config = {"seed": seed, "planner": {"body": settings}}
    (d / ".hydra" / "config.yaml").write_text(yaml.safe_dump(config))
    if plan_cost is not None:
        poses = np.array([[1.5, 3.0, 0.0], [8.5, 3.0, 0.0]])
        path = BodyPath(poses, plan_cost, 68, 0.0125)
        pickles.dump({"body_path": path, "footsteps": None}, d / "plan.pkl", kind="plan")
    write_result(d, row)


@pytest.fixture
def sweep(tmp_path):
    s = tmp_path / "sweep"
    # flat, seed 0: A* (cost from plan.pkl), RRTConnect (cost from the row), RRTstar times out
    _run(
        s / "0",
        "flat",
        0,
        "astar",
        ASTAR,
        plan_cost=7.5,
        cache_hits=["maps", "body"],
        hl_search_s=0.0125,
        hl_expansions=68,
        path_length_m=7.0,
    )
    _run(
        s / "1",
        "flat",
        0,
        "ompl",
        OMPL,
        hl_search_s=0.41,
        hl_expansions=6835,
        path_length_m=7.1,
        body_path_cost=7.25,
        cache_hits=["maps"],
        status="ok",
        success=True,
    )
    _run(
        s / "2",
        "flat",
        0,
        "ompl",
        {**OMPL, "planner": "RRTstar"},
        overrides=["planner.body.planner=RRTstar"],
        hl_search_s=1.0,
        hl_expansions=9000,
        status="no_body_path",
        failed_stage="body",
        message="OMPL RRTstar found no exact body path within time_limit_s=1.0",
    )
    # obstacle, seed 1: A* refuses the start
    _run(
        s / "3",
        "obstacle",
        1,
        "astar",
        ASTAR,
        hl_search_s=0.001,
        hl_expansions=0,
        status="invalid_start",
        failed_stage="body",
        message="start feet untraversable",
    )
    # not body-planner runs: stopped after the maps, and failed in the map stage
    _run(s / "4", "flat", 0, "astar", ASTAR, overrides=["stop_after=maps"])
    _run(s / "5", "flat", 0, "astar", ASTAR, status="error", failed_stage="maps", message="x")
    return s


def _query(db, sql):
    con = sqlite3.connect(db)
    try:
        return con.execute(sql).fetchall()
    finally:
        con.close()


def test_ompl_parser_builds_the_planner_arena_database(sweep, tmp_path, capsys):
    out = tmp_path / "logs"
    assert main([str(sweep), "--ompl-log", str(out)]) == 0
    logs = sorted(out.glob("*.log"))
    assert [p.name for p in logs] == ["flat,seed=0.log", "obstacle,seed=1.log"]

    db = tmp_path / "benchmark.db"
    ompl_tools.readBenchmarkLog(str(db), [str(p) for p in logs], False)
    ompl_tools.computeViews(str(db), False)
    capsys.readouterr()  # the parser prints what it processes

    experiments = _query(
        db,
        "SELECT name, timelimit, memorylimit, runcount, version, hostname, seed, world, "
        "start_x, goal_x FROM experiments ORDER BY name",
    )
    assert experiments == [
        ("flat,seed=0", 20.0, 0.0, 1, "quadnav 0.1.0", "Linux_x86_64", "0", "flat", 1.5, 8.5),
        (
            "obstacle,seed=1",
            20.0,
            0.0,
            1,
            "quadnav 0.1.0",
            "Linux_x86_64",
            "1",
            "obstacle",
            1.5,
            8.5,
        ),
    ]
    configs = dict(_query(db, "SELECT name, settings FROM plannerConfigs"))
    assert sorted(configs) == ["geometric_RRTConnect", "geometric_RRTstar", "quadnav_astar"]
    # each setting a "name = value" line, as OMPL writes its planners' params; the seed is a run
    # property, not a setting
    assert configs["geometric_RRTstar"] == (
        "_target_ = quadnav.planning.body.ompl_planner.OmplBodyPlanner\n;"
        "planner = RRTstar\n;simplify = true\n;time_limit_s = 1.0\n;"
    )
    assert "max_height_spread_m = null\n;" in configs["quadnav_astar"]

    columns = [c[1] for c in _query(db, "PRAGMA table_info(runs)")]
    names = ["_".join(n.split()) for n, _ in RUN_PROPERTIES]
    assert columns == ["id", "experimentid", "plannerid", *names]
    runs = _query(
        db,
        "SELECT e.name, p.name, r.time, r.solved, r.status, r.approximate_solution, "
        "r.solution_length, r.solution_cost, r.expansions, r.success, r.seed, r.cached FROM runs r "
        "JOIN experiments e ON e.id = r.experimentid JOIN plannerConfigs p ON p.id = r.plannerid "
        "ORDER BY r.id",
    )
    assert runs == [
        ("flat,seed=0", "quadnav_astar", 0.0125, 1, 6, 0, 7.0, 7.5, 68, None, 0, 1),
        ("flat,seed=0", "geometric_RRTConnect", 0.41, 1, 6, 0, 7.1, 7.25, 6835, 1, 0, 0),
        ("flat,seed=0", "geometric_RRTstar", 1.0, 0, 4, 0, None, None, 9000, None, 0, None),
        ("obstacle,seed=1", "quadnav_astar", 0.001, 0, 1, 0, None, None, 0, None, 1, None),
    ]
    enums = _query(db, "SELECT value, description FROM enums WHERE name = 'status'")
    assert enums == list(enumerate(PLANNER_STATUS))
    # Planner Arena's view: solved rate and mean time per planner
    best = _query(
        db,
        "SELECT p.name, b.avg_solved FROM bestPlannerConfigs b "
        "JOIN plannerConfigs p ON p.id = b.plannerid ORDER BY p.name",
    )
    assert best == [
        ("geometric_RRTConnect", 1.0),
        ("geometric_RRTstar", 0.0),
        ("quadnav_astar", 0.5),
    ]


def test_the_log_follows_the_documented_grammar():
    exp = Experiment(
        "flat,seed=0",
        [
            PlannerRuns("quadnav_astar", {"dx": "0.1"}, [{"time": 0.5, "solved": True}] * 2),
            PlannerRuns("geometric_PRMstar", {}, [{"time": float("nan"), "solved": False}] * 2),
        ],
        setup="line one\n|>>> not the end",
        time_limit_s=20.0,
    )
    lines = format_log(exp).splitlines()
    assert lines[:2] == ["quadnav version 0.0.0", "Experiment flat,seed=0"]
    assert lines[lines.index("<<<|") + 1 : lines.index("|>>>")] == ["line one", " |>>> not the end"]
    assert "20.0 seconds per run" in lines and "2 runs per planner" in lines
    assert lines[lines.index("2 planners") + 1 : lines.index("2 planners") + 4] == [
        "quadnav_astar",
        "1 common properties",
        "dx = 0.1",
    ]
    rows = [line for line in lines if line.endswith("; ")]
    assert len(rows) == 4 and all(r.count("; ") == len(RUN_PROPERTIES) for r in rows)
    assert rows[0].startswith("0.5; 1; ; ") and rows[2].startswith("nan; 0; ")
    assert lines.count(".") == 2 and lines[-1] == "."


def _no_path(message):
    return {"failed_stage": "body", "status": "no_body_path", "message": message}


@pytest.mark.parametrize(
    ("row", "status"),
    [
        ({"hl_search_s": 0.1, "status": "ok"}, 6),
        ({"failed_stage": "body", "status": "invalid_goal"}, 2),
        # quadnav's A* and OMPL planner's messages: a budget ran out (timeout), or the space did
        (
            _no_path(
                "A* found no body path after 500000 expansions: max_expansions=500000 ran out"
            ),
            4,
        ),
        (_no_path("A* found no body path after 9 expansions: time_budget_s=20.0 ran out"), 4),
        (_no_path("OMPL RRTstar found no exact body path within time_limit_s=1.0 (7 checks)"), 4),
        (
            _no_path(
                "A* found no body path after 12 expansions: every reachable lattice state was "
                "expanded: the goal is cut off"
            ),
            9,
        ),
        ({"failed_stage": "body", "status": "error", "message": "boom"}, 7),
    ],
)
def test_planner_status(row, status):
    assert planner_status(row) == status
