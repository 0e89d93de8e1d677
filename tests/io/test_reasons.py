"""quadnav-report --reasons: rejection counts and failed ticks summed per world x planner."""

from __future__ import annotations

import pandas as pd
import pytest

from quadnav.io.reasons import tick_failures
from quadnav.io.results import empty_row, write_result
from quadnav.io.tables import main
from quadnav.planning.body.base import BODY_REJECTIONS
from quadnav.planning.steps.successors import REJECTIONS

STEP_KEYS = ("height", "kinematics", "torso_shift", "limb_clearance", "torso_pose", "banned")


def body(**counts):
    return {**dict.fromkeys(BODY_REJECTIONS, 0), **counts}


def steps(**counts):
    return {**dict.fromkeys(STEP_KEYS, 0), **counts}


def row(world, seed, status="ok", planner="astar", **metrics):
    r = empty_row()
    r.update(world=world, robot="robosimian", seed=seed, status=status)
    r.update(planner_body=planner, planner_steps="astar", gait="crawl")
    r.update(success=status == "ok", failure_reasons=[] if status == "ok" else [status])
    r.update(choices={"world": world, "planner/body": planner}, overrides=[f"seed={seed}"])
    r.update(metrics)
    return r


def walked(ik=0, self_s=0.0, env_s=0.0, margin=0.05, n_ticks=101, dt=0.01):
    return dict(
        ik_failures=ik,
        self_collision_s=self_s,
        env_collision_s=env_s,
        min_stability_margin_m=margin,
        n_ticks=n_ticks,
        motion_duration_s=dt * (n_ticks - 1),
    )


def rate(run_dir, hz):
    (run_dir / ".hydra").mkdir(parents=True, exist_ok=True)
    (run_dir / ".hydra" / "config.yaml").write_text(f"seed: 0\ngait:\n  rate_hz: {hz}\n")


@pytest.fixture
def sweep(tmp_path):
    d = tmp_path / "sweep"
    write_result(
        d / "a",
        row(
            "flat",
            0,
            body_rejections=body(region=3, cost=2),
            step_rejections=steps(height=10, kinematics=5, torso_shift=1),
            **walked(),
        ),
    )
    rate(d / "a", 100)
    # 50 Hz: 0.04 s of self collision are 2 ticks, 0.24 s of environment collision 12
    r = row(
        "flat",
        1,
        status="env_collision",
        body_rejections=body(cost=1, reach=4),
        step_rejections=steps(height=2, banned=3),
        failed_stage="motion",
        **walked(ik=7, self_s=2 * 0.02, env_s=12 * 0.02, margin=-0.01, dt=0.02),
    )
    r["failure_reasons"] = ["env_collision", "unstable"]
    write_result(d / "b", r)
    rate(d / "b", 50)
    write_result(
        d / "c",
        row(
            "blocks",
            0,
            status="no_body_path",
            failed_stage="body",
            body_rejections=body(unknown=50, dead_end=2, budget=1),
        ),
    )
    write_result(
        d / "d",
        row(
            "blocks",
            1,
            status="no_step_plan",
            failed_stage="steps",
            body_rejections=body(reach=6),
            step_rejections=steps(kinematics=9, torso_shift=4),
        ),
    )
    # no .hydra: dt from the motion's duration over its ticks (0.1 s / 10 = 0.01 s)
    write_result(
        d / "e",
        row(
            "blocks",
            2,
            planner="ompl",
            body_rejections=body(unknown=11, body_clearance=1),
            step_rejections=steps(height=1),
            **walked(self_s=5 * 0.01, n_ticks=11, dt=0.01),
        ),
    )
    # a row that carries its own tick counts (a pipeline that writes tick_failures)
    write_result(
        d / "f",
        row(
            "blocks",
            3,
            body_rejections=body(cost=4),
            step_rejections=steps(limb_clearance=2),
            tick_failures={"ik": 1, "self_collision": 0, "env_collision": 0, "unstable": 3},
            **walked(ik=1),
        ),
    )
    return d


def pick(table, world, stage, planner):
    rows = table[(table.world == world) & (table.stage == stage) & (table.planner == planner)]
    assert len(rows) == 1, (world, stage, planner)
    return rows.iloc[0]


def test_reasons_sums_each_count_per_world_and_planner(sweep, capsys):
    out = sweep / "report"
    assert main([str(sweep), "--reasons", "--out", str(out)]) == 0
    printed, err = capsys.readouterr()
    table = pd.read_csv(out / "reasons.csv")
    assert list(table.columns[:6]) == ["world", "stage", "planner", "runs", "failures", "counted"]

    flat_body = pick(table, "flat", "body", "astar")
    assert (flat_body.runs, flat_body.failures, flat_body.counted) == (2, 0, 2)
    assert (flat_body.region, flat_body.cost, flat_body.reach, flat_body.unknown) == (3, 3, 4, 0)
    blocks_body = pick(table, "blocks", "body", "astar")
    assert (blocks_body.runs, blocks_body.failures, blocks_body.counted) == (3, 1, 3)
    assert (blocks_body.unknown, blocks_body.reach, blocks_body.cost) == (50, 6, 4)
    assert (blocks_body.dead_end, blocks_body.budget) == (2, 1)
    ompl = pick(table, "blocks", "body", "ompl")
    assert (ompl.runs, ompl.unknown, ompl.body_clearance, ompl.cost) == (1, 11, 1, 0)

    flat_steps = pick(table, "flat", "steps", "astar")
    assert (flat_steps.height, flat_steps.kinematics, flat_steps.torso_shift) == (12, 5, 1)
    assert flat_steps.banned == 3 and flat_steps.failures == 0
    blocks_steps = pick(table, "blocks", "steps", "astar")  # c never planned steps
    assert (blocks_steps.runs, blocks_steps.failures, blocks_steps.counted) == (4, 1, 3)
    assert (blocks_steps.height, blocks_steps.kinematics, blocks_steps.torso_shift) == (1, 9, 4)
    assert blocks_steps.limb_clearance == 2

    flat_crawl = pick(table, "flat", "crawl", "crawl")
    assert (flat_crawl.runs, flat_crawl.failures, flat_crawl.counted) == (2, 1, 2)
    assert (flat_crawl.ik, flat_crawl.self_collision, flat_crawl.env_collision) == (7, 2, 12)
    assert flat_crawl.unstable == 1
    blocks_crawl = pick(table, "blocks", "crawl", "crawl")  # e and f walked
    assert (blocks_crawl.counted, blocks_crawl.ik, blocks_crawl.self_collision) == (2, 1, 5)
    assert (blocks_crawl.env_collision, blocks_crawl.unstable) == (0, 3)

    # a stage's cells for another stage's reasons are empty
    assert pd.isna(flat_body.height) and pd.isna(flat_crawl.region)
    # order: stages body, steps, crawl; worlds as the suite (flat before blocks)
    assert list(table.stage) == ["body"] * 3 + ["steps"] * 2 + ["crawl"] * 2
    assert list(table.world[:3]) == ["flat", "blocks", "blocks"]

    md = (out / "reasons.md").read_text()
    assert md.startswith("<!-- quadnav-report") and md.count("### ") == 3
    assert "| world | planner | runs | failures | counted | region | unknown | cost |" in md
    # each stage's reasons in its own order: the step planner's budget (a column the body
    # planner's table shares) last, as it counts it
    steps_header = "| world | planner | runs | failures | counted | " + " | ".join(REJECTIONS)
    assert steps_header + " |" in md and REJECTIONS[-1] == "budget"
    assert "| flat | crawl | 2 | 1 | 2 | 7 | 2 | 12 | 1 |" in md
    assert "| blocks | astar | 3 | 1 | 3 | 0 | 50 | 4 | 0 | 6 | 0 | 2 | 1 |" in md
    assert md[md.index("### ") :] == printed
    png = out / "reasons.png"
    assert png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000
    assert "reasons.png" in err


def test_reasons_defaults_to_the_first_dir(sweep):
    assert main([str(sweep), "--reasons"]) == 0
    assert {p.name for p in sweep.glob("reasons.*")} == {"reasons.csv", "reasons.md", "reasons.png"}


def test_tick_failures_from_the_row_columns_are_exact():
    # seconds are a tick count times dt: dividing by dt gives the count back
    for n in (1, 3, 37, 1234):
        r = {**walked(self_s=n * 0.01, env_s=n * 0.01 * 2, n_ticks=5001), "ik_failures": 2}
        assert tick_failures(r) == {
            "ik": 2,
            "self_collision": n,
            "env_collision": 2 * n,
            "unstable": 0,
        }
    assert tick_failures({"ik_failures": None}) is None  # the crawl never ran
    assert tick_failures({**walked(margin=0.0)})["unstable"] == 1


def test_rows_without_counts_are_counted_as_none(tmp_path):
    """Rows from before the counts (or of runs that never got that far): counted 0, the
    sums 0, and the chart says so rather than failing."""
    d = tmp_path / "old"
    write_result(d / "a", row("fractal", 0, **walked(env_s=0.03)))
    write_result(d / "b", row("fractal", 1, status="no_body_path", failed_stage="body"))
    assert main([str(d), "--reasons"]) == 0
    table = pd.read_csv(d / "reasons.csv")
    body_row = pick(table, "fractal", "body", "astar")
    assert (body_row.runs, body_row.failures, body_row.counted, body_row.unknown) == (2, 1, 0, 0)
    crawl = pick(table, "fractal", "crawl", "crawl")
    assert (crawl.counted, crawl.env_collision) == (1, 3)  # 0.03 s at the row's 0.01 s ticks
    assert (d / "reasons.png").stat().st_size > 10_000
