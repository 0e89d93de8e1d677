"""The step-weight tuning's objective and its table (``experiment=tune_steps``).

No Hydra here: the objective is a function of result rows, and the table a function of the
files a tuning sweep leaves (``optimization_results.yaml`` from Hydra's Optuna sweeper, one
``trial.json`` per trial, the held-out runs' ``result.json``). ``quadnav.app.tuning`` runs
the trials and calls these.

The objective, maximised: ``success_rate - expansion_weight * median_step_expansions`` over a
trial's training runs. ``success`` is the clean walk (nothing else counts); the step search's
expansions stand for its planning time because they do not depend on the machine's load (the
rows' ``step_search_s`` is wall-clock time, which on a shared 2-core machine varied 4x from one
trial to the next for the same search). At the default 1e-6 per expansion a search's whole
budget (20,000) is worth 0.02, less than one walk more in 24 runs: the planning effort only
decides between settings that walk equally often. The median step-plan time is kept beside it.
"""

from __future__ import annotations

import json
import statistics
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

TRIAL_FILE = "trial.json"
TABLE_FILE = "tune_steps.md"


def step_plan_s(row: dict[str, Any]) -> float | None:
    """The step planner's time in one run: the first search plus the closed loop's re-plans.

    None when the run never reached the step planner (e.g. no body path): such a run has no
    planning time to count, neither fast nor slow.
    """
    first = row.get("step_search_s")
    if first is None:
        return None
    return float(first) + float(row.get("replan_search_s") or 0.0)


def _median(values: Iterable[float | None]) -> float:
    # a run that never reached the step planner has no planning effort: left out, not a 0
    known = [float(v) for v in values if v is not None]
    return statistics.median(known) if known else 0.0


def score(rows: Sequence[dict[str, Any]], expansion_weight: float) -> dict[str, Any]:
    """Success rate, median step expansions and time, and the objective of a set of runs."""
    if not rows:
        raise ValueError("no runs to score: the training set (tune.worlds x tune.seeds) is empty")
    successes = sum(row.get("success") is True for row in rows)
    expansions = _median(row.get("step_expansions") for row in rows)
    rate = successes / len(rows)
    return {
        "runs": len(rows),
        "successes": successes,
        "success_rate": rate,
        "median_step_expansions": expansions,
        "median_step_plan_s": _median(map(step_plan_s, rows)),
        "objective": rate - expansion_weight * expansions,
    }


def run_summary(row: dict[str, Any]) -> dict[str, Any]:
    """What trial.json keeps of one run (the run directory has the rest)."""
    keys = ("world", "seed", "status", "success", "step_expansions", "git_commit")
    return {k: row.get(k) for k in keys} | {"step_plan_s": step_plan_s(row)}


def read_trials(sweep_dir: Path) -> list[dict[str, Any]]:
    """Every finished trial of a tuning sweep, by trial number."""
    trials = [json.loads(p.read_text()) for p in Path(sweep_dir).glob(f"*/{TRIAL_FILE}")]
    return sorted(trials, key=lambda t: t["number"])


def read_best(sweep_dir: Path) -> dict[str, Any]:
    """Hydra's Optuna sweeper's answer: ``{"best_params": ..., "best_value": ...}``."""
    path = Path(sweep_dir) / "optimization_results.yaml"
    if not path.exists():
        raise FileNotFoundError(f"{path}: not there; has the tuning sweep finished?")
    return OmegaConf.to_container(OmegaConf.load(path))  # type: ignore[return-value]


def _fmt(value: Any) -> str:
    return f"{value:.3g}" if isinstance(value, float) else str(value)


def _short(key: str) -> str:
    return key.rsplit(".", 1)[-1]


def held_out_rows(
    worlds: Iterable[str], default: Sequence[dict], tuned: Sequence[dict], weight: float
) -> tuple[list[str], str]:
    """The held-out table's lines (a row per world, then all), and the verdict over all runs."""
    lines = [
        "| world | default walks | tuned walks | default median expansions | tuned median "
        "expansions | default median step plan (s) | tuned median step plan (s) | default "
        "objective | tuned objective |",
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    groups = [(w, _of(w, default), _of(w, tuned)) for w in worlds]
    groups.append(("**all**", list(default), list(tuned)))
    for name, d_rows, t_rows in groups:
        d, t = score(d_rows, weight), score(t_rows, weight)
        lines.append(
            f"| {name} | {d['successes']}/{d['runs']} | {t['successes']}/{t['runs']} "
            f"| {d['median_step_expansions']:.0f} | {t['median_step_expansions']:.0f} "
            f"| {d['median_step_plan_s']:.2f} | {t['median_step_plan_s']:.2f} "
            f"| {d['objective']:.4f} | {t['objective']:.4f} |"
        )
    return lines, verdict(d, t)


def verdict(default: dict[str, Any], tuned: dict[str, Any]) -> str:
    """One sentence: success decides; the planning effort only when the walks tie."""
    d, t = default, tuned
    walks = f"{t['successes']}/{t['runs']} walks against {d['successes']}/{d['runs']}"
    if t["successes"] != d["successes"]:
        better = t["successes"] > d["successes"]
        return f"the tuned weights {'beat' if better else 'do **not** beat'} the defaults: {walks}."
    effort = (
        f"median {t['median_step_expansions']:.0f} step expansions against "
        f"{d['median_step_expansions']:.0f}"
    )
    fewer = t["median_step_expansions"] < d["median_step_expansions"]
    return (
        f"the tuned weights do **not** walk more often than the defaults ({walks}); they win only "
        f"the tie-break, planning effort ({effort})."
        if fewer
        else f"the tuned weights do **not** beat the defaults ({walks}; {effort})."
    )


def _of(world: str, rows: Sequence[dict]) -> list[dict]:
    return [r for r in rows if r.get("world") == world]


def write_table(sweep_dir: Path, report: dict[str, Any]) -> Path:
    """``tune_steps.md`` in ``sweep_dir`` from the trials and ``report`` (the held-out runs).

    ``report`` holds ``defaults`` (tuned key -> default value), ``best_params``, ``held_out``
    (``{"default": rows, "tuned": rows}``), ``defaults_on_training`` (rows or None),
    ``expansion_weight``, ``worlds``, ``seeds``, ``held_out_worlds``, ``held_out_seeds``,
    ``command``, ``commit``, ``wall_s`` and ``held_out_wall_s``.
    """
    w = report["expansion_weight"]
    trials = read_trials(sweep_dir)
    keys = list(report["defaults"])
    best = report["best_params"]
    lines = [
        f"<!-- written by quadnav.io.tuning from {sweep_dir}; quadnav at {report['commit']} -->",
        "# Tuning the step planner's weights (`experiment=tune_steps`)",
        "",
        f"Objective, maximised: `success_rate - {w:g} * median_step_expansions` over a trial's "
        f"training runs: {', '.join(report['worlds'])} x seeds {report['seeds']} "
        f"({len(report['worlds']) * len(report['seeds'])} runs). Success counts clean walks only; "
        "the step search's expansions stand for its time (wall-clock times move with the "
        "machine's load; the median step-plan time, `step_search_s + replan_search_s`, is shown "
        "beside them). Success first, planning effort as the tie-break.",
        "",
        f"{len(trials)} trials in {report['wall_s'] / 60:.1f} min, then the held-out check in "
        f"{report['held_out_wall_s'] / 60:.1f} min:",
        "",
        "```bash",
        *report["command"],
        "```",
        "",
        "## The best weights against the defaults",
        "",
        "| weight | default | tuned |",
        "| --- | --- | --- |",
        *[f"| `{k}` | {_fmt(report['defaults'][k])} | {_fmt(best.get(k))} |" for k in keys],
        "",
        f"## Held out: {', '.join(report['held_out_worlds'])} x seeds "
        f"{report['held_out_seeds']} of the terrain suite",
        "",
    ]
    table, said = held_out_rows(
        report["held_out_worlds"], report["held_out"]["default"], report["held_out"]["tuned"], w
    )
    lines += [*table, "", f"On the held-out seeds {said}"]
    training = report.get("defaults_on_training")
    if training:
        d = score(training, w)
        best_trial = max(trials, key=lambda t: t["objective"]) if trials else None
        lines += [
            "",
            f"On the training runs the defaults score {d['objective']:.4f} "
            f"({d['successes']}/{d['runs']} walks, median expansions "
            f"{d['median_step_expansions']:.0f})"
            + (f"; the best trial {best_trial['objective']:.4f}." if best_trial else "."),
        ]
    lines += ["", "## Every trial (training runs)", ""]
    names = " | ".join(f"`{_short(k)}`" for k in keys)
    lines.append(
        f"| trial | {names} | walks | median expansions | median step plan (s) | objective |"
    )
    lines.append("| --- " * (len(keys) + 5) + "|")
    for t in trials:
        cells = [_fmt(t["params"].get(k)) for k in keys]
        lines.append(
            f"| {t['number']} | " + " | ".join(cells) + f" | {t['successes']}/{t['runs']} "
            f"| {t['median_step_expansions']:.0f} | {t['median_step_plan_s']:.2f} "
            f"| {t['objective']:.4f} |"
        )
    path = Path(sweep_dir) / TABLE_FILE
    path.write_text("\n".join(lines) + "\n")
    return path
