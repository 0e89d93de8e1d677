"""quadnav-report: result.json files -> table.csv + table.md, grouping, failures, corrupt files."""

from __future__ import annotations

import pandas as pd
import pytest

from quadnav.io.results import empty_row, write_result
from quadnav.io.tables import REPORT_COLUMNS, main, to_markdown


def row(world, seed, status="ok", planner="astar", **metrics):
    r = empty_row()
    r.update(world=world, robot="robosimian", seed=seed, planner_body=planner, status=status)
    r.update(success=status == "ok", failure_reasons=[] if status == "ok" else [status])
    r.update(
        choices={"world": world, "planner/body": planner, "experiment": "paper"},
        overrides=[f"world={world}", f"seed={seed}"],
        git_commit="abc123",
    )
    r.update(metrics)
    return r


def good(world="flat", seed=0, planner="astar", hl=1.5, steps=3.0, ik=0, sc=0.0):
    return row(
        world,
        seed,
        planner=planner,
        hl_search_s=hl,
        step_search_s=steps,
        ik_failures=ik,
        self_collision_s=sc,
        goal_reached=True,
    )


@pytest.fixture
def sweep(tmp_path):
    d = tmp_path / "sweep"
    write_result(d / "0", good("obstacle", hl=1.75))
    write_result(
        d / "1",
        row(
            "fractal",
            0,
            status="no_body_path",
            failed_stage="body",
            message="search spent its 20000 expansions",
            hl_search_s=4.0,
        ),
    )
    (d / "2").mkdir(parents=True)
    (d / "2" / "result.json").write_text('{"world": "flat", "status": ')  # a run killed mid-write
    return d


def test_good_failed_and_corrupt(sweep, capsys):
    assert main([str(sweep)]) == 0
    out, err = capsys.readouterr()
    lines = [line for line in out.splitlines() if line.startswith("|")]
    assert len(lines) == 2 + 2  # header, rule, two rows
    assert lines[0].startswith("| " + " | ".join(REPORT_COLUMNS.values()) + " |")
    assert "| obstacle | 1.750 |" in lines[2]
    assert "no_body_path" in lines[3] and "search spent its 20000 expansions" in lines[3]
    warnings = [w for w in err.splitlines() if "warning" in w]
    assert len(warnings) == 1 and str(sweep / "2" / "result.json") in warnings[0]

    csv = pd.read_csv(sweep / "table.csv")
    assert list(csv.columns[:5]) == list(REPORT_COLUMNS.values())
    assert list(csv["World"]) == ["obstacle", "fractal"]
    assert "git_commit" in csv.columns  # provenance kept in the CSV ...
    md = (sweep / "table.md").read_text()
    assert "git_commit" not in md  # ... but not in the Markdown
    assert md.splitlines()[0].startswith("<!-- quadnav-report")


def test_group_by_world_aggregates(tmp_path, capsys):
    d = tmp_path / "runs"
    for seed, hl in enumerate((1.0, 2.0, 3.0)):
        write_result(d / f"flat{seed}", good("flat", seed, hl=hl))
    write_result(d / "obs0", good("obstacle", 0, hl=5.0, ik=2))
    write_result(d / "obs1", row("obstacle", 1, status="no_step_plan", message="no stance"))
    out_dir = tmp_path / "report"
    assert main([str(d), "--by", "world", "--out", str(out_dir)]) == 0
    table = pd.read_csv(out_dir / "table.csv")
    flat = table[table["World"] == "flat"].iloc[0]
    assert flat["runs"] == 3 and flat["success_rate"] == 1.0
    assert flat["HL Traj A* search time (s) mean"] == pytest.approx(2.0)
    assert flat["HL Traj A* search time (s) std"] == pytest.approx(1.0)
    obstacle = table[table["World"] == "obstacle"].iloc[0]
    assert obstacle["runs"] == 2 and obstacle["success_rate"] == 0.5
    assert obstacle["failures"] == "no_step_plan x1"
    assert obstacle["IK failures mean"] == pytest.approx(2.0)
    assert list(table["World"]) == ["flat", "obstacle"]  # the report's world order
    assert "| flat | 3 | 1.000 |" in capsys.readouterr().out


def test_group_by_config_group_from_choices(tmp_path):
    d = tmp_path / "runs"
    write_result(d / "a", good("flat", 0, planner="astar", hl=1.0))
    write_result(d / "b", good("flat", 0, planner="ompl", hl=0.5))
    assert main([str(d), "--by", "world", "planner/body"]) == 0
    table = pd.read_csv(d / "table.csv")
    assert sorted(table["planner/body"]) == ["astar", "ompl"]


def test_unknown_key_and_empty_dir(tmp_path, capsys):
    d = tmp_path / "runs"
    write_result(d / "a", good())
    assert main([str(d), "--by", "colour"]) == 2
    assert "--by colour" in capsys.readouterr().err
    (tmp_path / "empty").mkdir()
    assert main([str(tmp_path / "empty")]) == 1


def test_with_report_rows_and_plots(tmp_path):
    d = tmp_path / "runs"
    write_result(d / "a", good("flat", 0, hl=1.2))
    write_result(d / "b", good("fractal", 0, planner="ompl", hl=0.7))
    assert main([str(d), "--with-report", "--plots"]) == 0
    table = pd.read_csv(d / "table.csv")
    report = table[table["source"] == "report"]
    # all three of the report's worlds, in its order (not only the two that were run)
    assert list(report["World"]) == ["flat", "obstacle", "fractal"]
    assert report[report["World"] == "fractal"]["IK failures"].iloc[0] == 113
    for name in ("search_time.png", "success_rate.png"):
        assert (d / name).stat().st_size > 1000


def test_markdown_cells():
    df = pd.DataFrame({"a": [1.23456, float("nan")], "b": [True, None], "c": ["x|y", "z"]})
    assert to_markdown(df).splitlines()[2:] == ["| 1.235 | yes | x\\|y |", "|  |  | z |"]


def test_a_row_is_a_success_only_when_its_walk_was_clean(tmp_path, capsys):
    d = tmp_path / "runs"
    write_result(d / "0", good("blocks"))
    # an old-style row: status ok, but it walked with IK failures and has no verdict
    legacy = good("blocks", seed=1, ik=37)
    legacy.pop("success")
    write_result(d / "1", legacy)
    write_result(d / "2", row("blocks", 2, status="env_collision", env_collision_s=0.4))
    assert main([str(d), "--by", "world"]) == 0
    table = pd.read_csv(d / "table.csv")
    assert table.loc[0, "success_rate"] == pytest.approx(1 / 3)
    assert table.loc[0, "failures"] == "env_collision x1"


def test_corrupt_rows_are_skipped_with_a_warning_naming_them(tmp_path, capsys):
    d = tmp_path / "runs"
    write_result(d / "0", good("flat"))
    (d / "1").mkdir()
    (d / "1" / "result.json").write_text('{"status": 5}')
    (d / "2").mkdir()
    (d / "2" / "result.json").write_text('["ok"]')
    assert main([str(d)]) == 0
    err = capsys.readouterr().err
    warnings = [w for w in err.splitlines() if "warning" in w]
    assert len(warnings) == 2
    assert str(d / "1" / "result.json") in warnings[0] and "'status' is 5" in warnings[0]
    assert str(d / "2" / "result.json") in warnings[1]


def test_paper_table_has_the_reports_columns_and_a_source(tmp_path, capsys):
    d = tmp_path / "paper"
    ours = good("fractal", hl=0.04)
    ours["choices"] = {"world": "fractal", "preset": "quadnav"}
    like = good("fractal", hl=0.2, ik=12)
    like["choices"] = {"world": "fractal", "preset": "report_like"}
    write_result(d / "a", ours)
    write_result(d / "b", like)
    assert main([str(d), "--paper"]) == 0
    md = (d / "paper_table.md").read_text()
    lines = [line for line in md.splitlines() if line.startswith("|")]
    assert (
        lines[0]
        == "| " + " | ".join(["World", "source", *list(REPORT_COLUMNS.values())[1:]]) + " |"
    )
    body = {line.split("|")[2].strip(): line for line in lines[2:] if "| fractal |" in line}
    assert set(body) == {"report", "quadnav", "quadnav, report_like"}
    assert "| 113 | 8.200 |" in body["report"] and "| 12 |" in body["quadnav, report_like"]
    assert "status" not in lines[0] and "ok" not in body["report"]
    assert "`preset=report_like`" in md and "gait.torso_rotation=optimise" in md
    assert "- fractal (quadnav): a clean walk (`success`)" in md  # each of our rows judged
    csv = pd.read_csv(d / "paper_table.csv")
    assert "git_commit" in csv.columns and csv["status"].isna().sum() == 3  # the report's rows


def test_suite_table_counts_clean_walks_and_sums_defects(tmp_path, capsys):
    d = tmp_path / "suite"
    write_result(
        d / "a",
        {
            **good("blocks", seed=0),
            "map_build_s": 0.2,
            "sim_fell": False,
            "sim_goal_err_m": 0.05,
            "sim_foot_slip_m": 0.01,
        },
    )
    write_result(
        d / "b",
        {
            **row(
                "blocks",
                1,
                status="ik_failure",
                ik_failures=40,
                env_collision_s=0.5,
                map_build_s=0.4,
            ),
            "sim_fell": True,
            "sim_goal_err_m": 1.5,
            "sim_foot_slip_m": 0.2,
        },
    )
    write_result(d / "c", row("blocks", 2, status="no_step_plan", map_build_s=0.3))
    write_result(d / "d", good("flat", seed=0))
    assert main([str(d), "--suite"]) == 0
    table = pd.read_csv(d / "terrain_suite.csv")
    blocks = table[table["World"] == "blocks"].iloc[0]
    assert blocks["runs"] == 3 and blocks["success"] == "33%"
    assert blocks["failures"] in (
        "ik_failure x1, no_step_plan x1",
        "no_step_plan x1, ik_failure x1",
    )
    assert blocks["IK-failure ticks"] == 40 and blocks["env collision (s)"] == 0.5
    assert blocks["maps median (s)"] == pytest.approx(0.3)
    assert blocks["sim replays"] == 2 and blocks["sim fell"] == 1
    assert blocks["sim goal error max (m)"] == pytest.approx(1.5)
    assert list(table["World"]) == ["flat", "blocks"]  # the suite's order
    md = (d / "terrain_suite.md").read_text()
    assert md.count("| blocks |") == 1
    # counts stay counts beside a world with no replay (flat here): 2 replays, 1 fell
    line = next(x for x in md.splitlines() if x.startswith("| blocks |"))
    assert "| 2 | 1 |" in line
