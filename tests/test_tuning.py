"""``experiment=tune_steps``: Hydra's real Optuna sweeper over the step planner's weights.

A tiny study through the command line: two trials on the flat world with a 1 m walk, one
training run each, then the held-out check (one seed, best against defaults). Checked: the
sweeper ran two trials with the weights it drew, inside the declared search space, and each
trial's runs used them; the objective each trial returned is the one its runs' result.json
give; Optuna's best_params and best_value are the best trial's; the table has both settings.
"""

from __future__ import annotations

import json

import pytest
from omegaconf import OmegaConf
from quadnav_cli import run_cli

from quadnav.io.tuning import TABLE_FILE, score, verdict
from quadnav.paths import CONF_DIR

WEIGHTS = ("w_x", "w_y", "w_c", "w_stability", "w_h")


def test_score_counts_clean_walks_and_the_median_step_expansions():
    rows = [
        {"success": True, "step_search_s": 1.0, "replan_search_s": 0.0, "step_expansions": 300},
        {"success": False, "step_search_s": 5.0, "step_expansions": 20000},  # out of budget
        {"success": True, "step_search_s": 2.0, "replan_search_s": 1.0, "step_expansions": 500},
        {"success": None, "step_search_s": None, "step_expansions": None},  # no step search
    ]
    got = score(rows, expansion_weight=1e-6)
    assert (got["successes"], got["runs"]) == (2, 4)
    assert got["median_step_expansions"] == 500  # of 300, 20000, 500: the run without is left out
    assert got["median_step_plan_s"] == 3.0  # of 1, 5 and 2 + 1 (re-plans count)
    assert got["objective"] == pytest.approx(0.5 - 500e-6)


@pytest.mark.slow
def test_tune_steps_runs_optuna_trials_and_reports_the_best(tmp_path):
    sweep = tmp_path / "sweep"
    proc = run_cli(
        "experiment=tune_steps",
        "tune.worlds=[flat]",
        "tune.seeds=[0]",
        "tune.run_overrides=[]",  # the flat world's own start, not the suite's 7 m apart
        "world.goal=[2.5,3.0,0.0]",  # a 1 m walk: passed on to every run of every trial
        "tune.held_out.seeds=[1]",
        "tune.defaults_on_training=false",
        "hydra.sweeper.n_trials=2",
        "hydra.sweeper.sampler.n_startup_trials=1",
        f"cache={tmp_path / 'cache'}",
        f"hydra.sweep.dir={sweep}",
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stderr.count("[tune] trial ") == 2

    space = OmegaConf.load(CONF_DIR / "experiment" / "tune_steps.yaml").hydra.sweeper.params
    trials = [json.loads((sweep / str(n) / "trial.json").read_text()) for n in (0, 1)]
    assert [t["number"] for t in trials] == [0, 1]
    assert trials[0]["params"] != trials[1]["params"]  # two settings drawn, not one twice
    for t in trials:
        assert sorted(t["params"]) == sorted(f"planner.steps.{w}" for w in WEIGHTS)
        for key, value in t["params"].items():  # inside tag(log, interval(lo, hi)) / interval
            lo, hi = (float(x) for x in space[key].split("interval(")[1].rstrip(")").split(","))
            assert lo <= value <= hi
        # the trial's run used the trial's weights, and its objective is the run's
        row = json.loads((sweep / str(t["number"]) / "flat,seed=0" / "result.json").read_text())
        for key, value in t["params"].items():
            assert f"{key}={value}" in row["overrides"]
        assert row["status"] == "ok" and row["success"] is True
        assert t["objective"] == pytest.approx(1.0 - 1e-6 * row["step_expansions"])

    best = OmegaConf.to_container(OmegaConf.load(sweep / "optimization_results.yaml"))
    winner = max(trials, key=lambda t: t["objective"])
    assert best["best_value"] == pytest.approx(winner["objective"])
    assert best["best_params"] == pytest.approx(winner["params"])

    # the held-out check: the defaults ran without weight overrides, the tuned with the best
    default = json.loads((sweep / "held_out/default/flat,seed=1/result.json").read_text())
    tuned = json.loads((sweep / "held_out/tuned/flat,seed=1/result.json").read_text())
    assert not any(o.startswith("planner.steps.") for o in default["overrides"])
    assert all(f"{k}={v}" in tuned["overrides"] for k, v in best["best_params"].items())
    table = (sweep / TABLE_FILE).read_text()
    assert "| `planner.steps.w_x` | 20 |" in table  # the default beside the tuned value
    assert "| flat | " in table and "On the held-out seeds the tuned weights" in table

    # the table again from the sweep directory alone: the finished runs skip themselves
    (sweep / TABLE_FILE).unlink()
    before = (sweep / "held_out/tuned/flat,seed=1/result.json").stat().st_mtime_ns
    again = run_cli(str(sweep), module="quadnav.app.tuning", timeout=120)
    assert again.returncode == 0, again.stderr[-3000:]
    assert (sweep / TABLE_FILE).read_text().startswith(table.split("\n", 1)[0])
    assert (sweep / "held_out/tuned/flat,seed=1/result.json").stat().st_mtime_ns == before


def test_verdict_says_a_tie_in_walks_is_no_win():
    d = {"successes": 6, "runs": 9, "median_step_expansions": 542.0}
    assert "do **not** walk more often" in verdict(d, {**d, "median_step_expansions": 280.0})
    assert "do **not** beat" in verdict(d, {**d, "median_step_expansions": 900.0})
    assert verdict(d, {**d, "successes": 7}).startswith("the tuned weights beat")
    assert "do **not** beat" in verdict(d, {**d, "successes": 5, "median_step_expansions": 1.0})
