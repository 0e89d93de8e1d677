"""``quadnav-report``: one table over many runs (CSV and Markdown).

``quadnav-report DIR... [--by KEY ...] [--out PATH] [--plots] [--with-report]`` reads every
``result.json`` below the directories (a run, a sweep, several sweeps) into a pandas
DataFrame, writes ``table.csv`` (every column) and ``table.md`` (the report's columns first,
then the rest) into ``--out`` (default: the first DIR), and prints the Markdown table.

- ``--by world planner_body`` groups the runs and aggregates the metrics over the other
  keys: mean and std of each, the number of runs and the success rate (the ``success``
  column: the goal reached by a clean walk, ``quadnav.verdict``).
  A key is a result column (``world``, ``seed``, ``planner_body`` ...) or a config group
  from the row's ``choices`` (``planner/body``, ``experiment`` ...).
- Failed runs are rows like any other, with their ``status`` and ``message``.
- A ``result.json`` that cannot be read gives one warning naming the file and is skipped.
- ``--plots`` adds ``search_time.png`` and ``success_rate.png``.
- ``--suite`` writes the terrain suite's table instead (``terrain_suite.csv``/``.md``): a row
  per world with the success rate, each failure status's count, median and 95th-percentile
  time of each stage, and IK-failure ticks and collision seconds summed over the runs.
- ``--reasons`` writes why plans fail instead (``reasons.csv``/``.md``/``.png``,
  ``quadnav.io.reasons``): the body and step planners' rejections per rule and the crawl's
  failed ticks, summed per world x planner.
- ``--with-report`` adds the report's own numbers (its Results table) as rows with
  ``source = report``, so a reproduction reads beside the original.
"""

from __future__ import annotations

import argparse
import math
import platform
import sys
from collections.abc import Iterable, Sequence
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

from quadnav.io.results import NOT_FAILED, RESULT_COLUMNS, RESULT_FILE, read_result

# The report's table (section 4): our column -> its heading, in its order.
REPORT_COLUMNS = {
    "world": "World",
    "hl_search_s": "HL Traj A* search time (s)",
    "step_search_s": "Step Seq A* search time (s)",
    "ik_failures": "IK failures",
    "self_collision_s": "Self collision seconds (s)",
}

# The report's own numbers (its Results table), for --with-report.
REPORT_RESULTS = (
    {
        "world": "flat",
        "hl_search_s": 1.585,
        "step_search_s": 3.165,
        "ik_failures": 0,
        "self_collision_s": 0.0,
    },
    {
        "world": "obstacle",
        "hl_search_s": 1.752,
        "step_search_s": 2.989,
        "ik_failures": 0,
        "self_collision_s": 0.0,
    },
    {
        "world": "fractal",
        "hl_search_s": 1.904,
        "step_search_s": 3.123,
        "ik_failures": 113,
        "self_collision_s": 8.2,
    },
)

# Written to the CSV only: long provenance values that would make the Markdown unreadable.
CSV_ONLY = (
    "choices",
    "overrides",
    "git_commit",
    "quadnav_version",
    "python",
    "machine",
    "complete",
    "output_errors",
)
WORLD_ORDER = (
    "flat",
    "obstacle",
    "blocks",
    "terraces",
    "fractal",
    "cinder_blocks",
    "ramp",
    "step",
    "mesh",
)
# Counts: shown as integers even when a missing value would make pandas use floats.
INT_COLUMNS = (
    "seed",
    "ik_failures",
    "hl_expansions",
    "step_expansions",
    "n_steps",
    "n_ticks",
    "runs",
)


def find_results(dirs: Iterable[str | Path]) -> list[Path]:
    """Every result.json below ``dirs`` (a dir may itself be a run dir), sorted, no duplicates."""
    found: set[Path] = set()
    for d in dirs:
        d = Path(d)
        if d.is_file() and d.name == RESULT_FILE:
            found.add(d.resolve())
        elif d.is_dir():
            found.update(p.resolve() for p in d.rglob(RESULT_FILE))
    return sorted(found)


def load_results(dirs: Sequence[str | Path], warn=None) -> pd.DataFrame:
    """The rows of every readable result.json below ``dirs``; ``warn(msg)`` once per bad file."""
    warn = warn or (lambda msg: print(f"quadnav-report: warning: {msg}", file=sys.stderr))
    rows = []
    roots = [Path(d).resolve() for d in dirs]
    for path in find_results(dirs):
        try:
            row = read_result(path)
        except ValueError as exc:
            warn(f"skipping {path}: {_short(exc, path)}")
            continue
        row = dict(row)
        choices = row.get("choices") or {}
        if isinstance(choices, dict):
            row.setdefault("experiment", choices.get("experiment"))
        row.setdefault("source", "quadnav")
        row["run"] = _relative(path.parent, roots)
        rows.append(row)
    df = pd.DataFrame(rows)
    return df


def _short(exc: Exception, path: Path) -> str:
    """The reader's message without the path (the warning names it already)."""
    text = str(exc)
    prefix = f"{path}: "
    return text[len(prefix) :] if text.startswith(prefix) else text


def _relative(run_dir: Path, roots: list[Path]) -> str:
    for root in roots:
        try:
            rel = run_dir.relative_to(root)
            return str(Path(root.name) / rel) if str(rel) != "." else root.name
        except ValueError:
            continue
    return str(run_dir)


def with_key(df: pd.DataFrame, key: str) -> pd.DataFrame:
    """Make ``key`` a column: a result column as is, or a config group from ``choices``."""
    if key in df.columns:
        return df
    if "choices" in df.columns:
        values = df["choices"].map(lambda c: c.get(key) if isinstance(c, dict) else None)
        if values.notna().any():
            return df.assign(**{key: values})
    known = sorted(set(df.columns) - set(CSV_ONLY))
    groups = sorted({k for c in df.get("choices", []) if isinstance(c, dict) for k in c})
    raise KeyError(
        f"--by {key}: not a result column or config group; "
        f"columns: {', '.join(known)}; groups: {', '.join(groups)}"
    )


def order_rows(df: pd.DataFrame) -> pd.DataFrame:
    """Report's worlds first (flat, obstacle, fractal), then by the other identity keys."""
    if df.empty:
        return df
    rank = df["world"].map(lambda w: WORLD_ORDER.index(w) if w in WORLD_ORDER else len(WORLD_ORDER))
    keys = [k for k in ("source", "experiment", "planner_body", "seed", "run") if k in df.columns]
    out = df.assign(_rank=rank).sort_values(
        ["_rank", "world", *keys], na_position="first", kind="stable"
    )
    return out.drop(columns="_rank").reset_index(drop=True)


def layout(df: pd.DataFrame, markdown: bool) -> pd.DataFrame:
    """The report's columns first (renamed to its headings), then the rest."""
    first = [c for c in REPORT_COLUMNS if c in df.columns]
    identity = [
        c
        for c in (
            "source",
            "experiment",
            "planner_body",
            "seed",
            "success",
            "status",
            "failure_reasons",
            "failed_stage",
            "message",
        )
        if c in df.columns
    ]
    rest = [c for c in RESULT_COLUMNS if c in df.columns and c not in first and c not in identity]
    extra = [c for c in df.columns if c not in first + identity + rest and c != "run"]
    if markdown:
        extra = [c for c in extra if c not in CSV_ONLY]
    cols = first + identity + rest + extra + (["run"] if "run" in df.columns else [])
    out = _integers(df[cols])
    if markdown:
        out = out.dropna(axis=1, how="all")  # a column no run filled says nothing in the table
        if "source" in out and set(out["source"]) == {"quadnav"}:
            out = out.drop(columns="source")  # only there to tell our rows from the report's
    return out.rename(columns=REPORT_COLUMNS)


def _integers(df: pd.DataFrame) -> pd.DataFrame:
    """INT_COLUMNS as nullable integers, where every value is a whole number."""
    out = df.copy()
    for col in INT_COLUMNS:
        if col in out:
            values = pd.to_numeric(out[col], errors="coerce")
            if values.dropna().mod(1).eq(0).all():
                out[col] = values.astype("Int64")
    return out


def group(df: pd.DataFrame, by: Sequence[str]) -> pd.DataFrame:
    """Aggregate over all but ``by``: count, success rate, failures, metrics' mean and std."""
    for key in by:
        df = with_key(df, key)
    ok = succeeded(df)
    metrics = {}
    for c in df.columns:
        if c not in by and c not in ("seed", "complete", "skipped"):
            as_float = _as_metric(df[c])
            if as_float is not None:
                metrics[c] = as_float
    df = df.assign(**metrics)
    grouped = df.assign(_ok=ok.astype(float)).groupby(list(by), dropna=False, sort=False)
    out = grouped.agg(runs=("status", "size"), success_rate=("_ok", "mean"))
    out["failures"] = grouped["status"].agg(_failure_summary)
    for col in metrics:
        out[f"{col} mean"] = grouped[col].mean()
        out[f"{col} std"] = grouped[col].std()
    out = out.reset_index()
    order = [c for c in REPORT_COLUMNS if c != "world"]
    first = list(by) + ["runs", "success_rate", "failures"]
    report_cols = [f"{c} {s}" for c in order for s in ("mean", "std") if f"{c} {s}" in out.columns]
    cols = first + report_cols + [c for c in out.columns if c not in first + report_cols]
    out = out[cols]
    if "world" in by:
        out = _order_worlds(out)
    renamed = {f"{c} {s}": f"{REPORT_COLUMNS[c]} {s}" for c in order for s in ("mean", "std")}
    return out.rename(columns={**renamed, "world": "World"})


def _order_worlds(df: pd.DataFrame) -> pd.DataFrame:
    rank = df["world"].map(lambda w: WORLD_ORDER.index(w) if w in WORLD_ORDER else len(WORLD_ORDER))
    return (
        df.assign(_rank=rank)
        .sort_values(["_rank", "world"], kind="stable")
        .drop(columns="_rank")
        .reset_index(drop=True)
    )


def _as_metric(col: pd.Series) -> pd.Series | None:
    """The column as floats when it holds numbers or booleans (JSON nulls allowed), else None."""
    values = col.dropna()
    if values.empty or not all(isinstance(v, int | float) for v in values):  # bool is an int
        return None
    return col.map(lambda v: float(v) if v is not None and not pd.isna(v) else float("nan"))


def succeeded(df: pd.DataFrame) -> pd.Series:
    """True for the rows whose ``success`` is true (a row without the column never is)."""
    if "success" not in df.columns:
        return pd.Series(False, index=df.index)
    return df["success"].map(lambda v: v is True or v == 1.0)


def _failure_summary(statuses: pd.Series) -> str:
    counts = statuses[~statuses.isin(NOT_FAILED) & statuses.notna()].value_counts()
    return ", ".join(f"{s} x{n}" for s, n in counts.items())


# The terrain suite's stage times: column -> its heading in the suite table
SUITE_TIMES = {
    "map_build_s": "maps",
    "hl_search_s": "body",
    "step_search_s": "steps",
    "control_loop_s": "crawl",
}


def suite_table(df: pd.DataFrame) -> pd.DataFrame:
    """One row per world: runs, success rate, failure counts, stage times, summed defects.

    The success rate counts ``success`` (clean walks) only. Stage times are the median and
    95th percentile over the runs that got that far (seconds); IK-failure ticks and
    collision seconds are summed over every run of the world.
    """
    rows = []
    for world, runs in df.groupby("world", sort=False):
        ok = succeeded(runs)
        row: dict = {"World": world, "runs": len(runs), "success": f"{ok.mean():.0%}"}
        row["failures"] = _failure_summary(runs["status"]) or "-"
        for col, name in SUITE_TIMES.items():
            t = pd.to_numeric(runs.get(col), errors="coerce").dropna()
            row[f"{name} median (s)"] = t.median() if len(t) else None
            row[f"{name} p95 (s)"] = t.quantile(0.95) if len(t) else None
        for col, name in (
            ("ik_failures", "IK-failure ticks"),
            ("self_collision_s", "self collision (s)"),
            ("env_collision_s", "env collision (s)"),
        ):
            row[name] = pd.to_numeric(runs.get(col), errors="coerce").fillna(0).sum()
        if "sim_fell" in runs and runs["sim_fell"].notna().any():  # replayed in physics
            replayed = runs[runs["sim_fell"].notna()]
            row["sim replays"] = len(replayed)
            row["sim fell"] = int(sum(v is True for v in replayed["sim_fell"]))
            err = pd.to_numeric(replayed.get("sim_goal_err_m"), errors="coerce").dropna()
            row["sim goal error median (m)"] = err.median() if len(err) else None
            row["sim goal error max (m)"] = err.max() if len(err) else None
            slip = pd.to_numeric(replayed.get("sim_foot_slip_m"), errors="coerce").dropna()
            row["sim foot slip max (m)"] = slip.max() if len(slip) else None
        rows.append(row)
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    out["IK-failure ticks"] = out["IK-failure ticks"].astype(int)
    for counts in ("sim replays", "sim fell"):  # counts, blank for a world with no replay
        if counts in out:
            out[counts] = out[counts].astype("Int64")
    rank = out["World"].map(lambda w: WORLD_ORDER.index(w) if w in WORLD_ORDER else 99)
    return out.assign(_r=rank).sort_values("_r", kind="stable").drop(columns="_r")


def to_markdown(df: pd.DataFrame, digits: int = 3) -> str:
    """A GitHub Markdown table (pandas' own needs ``tabulate``, not a quadnav dependency)."""

    def cell(v) -> str:
        if v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v)):
            return ""
        if isinstance(v, bool):
            return "yes" if v else "no"
        if isinstance(v, float):
            return f"{v:.{digits}f}"
        return str(v).replace("|", "\\|").replace("\n", " ")

    header = "| " + " | ".join(str(c) for c in df.columns) + " |"
    rule = "|" + "|".join(" --- " for _ in df.columns) + "|"
    lines = [header, rule]
    for row in df.itertuples(index=False):
        lines.append("| " + " | ".join(cell(v) for v in row) + " |")
    return "\n".join(lines) + "\n"


def report_rows() -> pd.DataFrame:
    # no status or success: the report gives neither, only its five numbers per world
    rows = [{**r, "source": "report", "experiment": "report"} for r in REPORT_RESULTS]
    return pd.DataFrame(rows)


# What quadnav does by default beyond the report, and the preset=report_like setting that
# turns each off (the paper table names them, so a reader knows what each row ran).
BEYOND_REPORT = (
    ("torso rotation optimiser", "gait.torso_rotation=optimise", "fixed"),
    (
        "configuration-space planner (OMPL) for colliding transitions",
        "gait.cspace_planner=ompl",
        "none",
    ),
    ("step planner's torso-shift check", "planner.steps.w_shift=.inf", "0"),
    ("step planner's stability term", "planner.steps.w_stability=10", "0"),
    (
        "step planner's phase correction (every step dL)",
        "planner.steps.phase_correction=true",
        "false",
    ),
    (
        "step planner's path heuristic with the step cost",
        "planner.steps.heuristic=path",
        "report, h_step_cost=false",
    ),
    ("body planner's exact cost-to-go heuristic", "planner.body.heuristic=auto", "report"),
    (
        "step planner's limb clearance (a planted shin clears the faces beside its foot)",
        "planner.steps.limb_clearance_m=null",
        "false",
    ),
    (
        "step planner's torso pose check (some torso height serves each step)",
        "planner.steps.pose_check=true",
        "false",
    ),
    (
        "step planner's turn limit (11 deg of heading a step)",
        "planner.steps.turn_limit=true",
        "false",
    ),
    (
        "step planner's stall inflation (a stalled search grows its heuristic's weight)",
        "planner.steps.inflate_after=128",
        "0",
    ),
    (
        "step planner's wider successors while stalled (1.5x the successor radius)",
        "planner.steps.stall_radius_scale=1.5",
        "1.0",
    ),
    ("the crawl's closed loop (an unclean step is re-planned)", "gait.max_replans=10", "0"),
    (
        "the crawl's foot tilt limit (a foot on a block's edge)",
        "gait.max_foot_tilt_rad=0.6",
        "null",
    ),
)


def paper_layout(df: pd.DataFrame) -> pd.DataFrame:
    """The report's five columns and a source per row: ``report``, ``quadnav`` or
    ``quadnav, <preset>`` (a preset other than the defaults, e.g. ``report_like``)."""
    df = order_rows(df)
    preset = (
        df["choices"].map(lambda c: c.get("preset") if isinstance(c, dict) else None)
        if "choices" in df.columns
        else pd.Series(None, index=df.index)
    )
    source = [
        "report" if src == "report" else ("quadnav" if p in (None, "quadnav") else f"quadnav, {p}")
        for src, p in zip(df.get("source", ["quadnav"] * len(df)), preset, strict=True)
    ]
    out = df.assign(source=source)
    cols = ["world", "source", *[c for c in REPORT_COLUMNS if c != "world"]]
    return _integers(out[[c for c in cols if c in out.columns]]).rename(columns=REPORT_COLUMNS)


def paper_notes(df: pd.DataFrame | None = None) -> str:
    """Under the paper table, as Markdown: which of quadnav's rows are clean walks (the five
    columns cannot show an environment collision or a planning failure), then the defaults
    that go beyond the report."""
    lines = []
    if df is not None and not df.empty:
        ours = paper_layout(df)
        ordered = order_rows(df).reset_index(drop=True)
        verdicts = []
        for (_, shown), (_, row) in zip(ours.iterrows(), ordered.iterrows(), strict=True):
            if shown["source"] == "report":
                continue
            label = f"{shown['World']} ({shown['source']})"
            if row.get("success") is True:
                verdicts.append(f"- {label}: a clean walk (`success`)")
            else:
                detail = str(row.get("message") or "").removeprefix("not a clean walk: ")
                verdicts.append(
                    f"- {label}: **not** a clean walk: `{row.get('status')}` ({detail})"
                )
        lines += ["Each of quadnav's rows, judged (every column is in the CSV):", "", *verdicts, ""]
    lines += [
        "quadnav's rows run every default. These go beyond the report; `preset=report_like`",
        "turns each off (its value in brackets):",
        "",
    ]
    lines += [f"- {what}: `{key}` (`{off}`)" for what, key, off in BEYOND_REPORT]
    return "\n".join(lines) + "\n"


def build_table(
    df: pd.DataFrame, by: Sequence[str] = (), suite: bool = False, paper: bool = False
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """(CSV table, Markdown table) of the loaded rows."""
    if suite:
        table = suite_table(df)
        return table, table
    if paper:  # every column in the CSV, the report's five (and the source) in the Markdown
        return layout(order_rows(df), markdown=False), paper_layout(df)
    if by:
        table = group(df, by)
        return table, table.dropna(axis=1, how="all")
    df = order_rows(df)
    return layout(df, markdown=False), layout(df, markdown=True)


def parse_args(argv: Sequence[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog="quadnav-report", description=__doc__.split("\n\n")[0])
    p.add_argument(
        "dirs",
        nargs="+",
        metavar="DIR",
        help="run or sweep directories to read result.json files from",
    )
    p.add_argument(
        "--by",
        nargs="+",
        default=[],
        metavar="KEY",
        help="group by these keys (e.g. world planner_body)",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        help="directory for table.csv and table.md (default: first DIR)",
    )
    p.add_argument(
        "--plots", action="store_true", help="also write search_time.png and success_rate.png"
    )
    p.add_argument(
        "--paper",
        action="store_true",
        help="the report's table: its five columns and a source per row in the Markdown "
        "(implies --with-report; every column in the CSV)",
    )
    p.add_argument(
        "--suite",
        action="store_true",
        help="the terrain suite's table: a row per world (success, failures, stage times)",
    )
    p.add_argument(
        "--with-report",
        action="store_true",
        help="add the report's own numbers as rows (source = report)",
    )
    p.add_argument(
        "--robustness",
        metavar="KEY",
        help="success rate against the swept config KEY (e.g. heightmap.noise_sigma), with 95%% "
        "Wilson intervals: robustness_KEY.csv and a PNG per world (quadnav.io.robustness)",
    )
    p.add_argument(
        "--reasons",
        action="store_true",
        help="why plans fail: the body planner's and the step planner's rejections and the "
        "crawl's failed ticks, summed per world x planner: reasons.csv, reasons.md and "
        "reasons.png (quadnav.io.reasons)",
    )
    p.add_argument(
        "--ompl-log",
        type=Path,
        metavar="OUT",
        help="write OMPL benchmark logs of the body planners into OUT, one per problem, for "
        "ompl_benchmark_statistics and Planner Arena (quadnav.io.ompl_log)",
    )
    return p.parse_args(list(argv))


def _suite_header(sweep_dir: Path, n_runs: int, stamp: str) -> str:
    """The command, wall time and machine of the sweep (from its .progress.json), as text."""
    import contextlib
    import json
    import os
    import time

    state: dict = {}
    with contextlib.suppress(OSError, ValueError):
        state = json.loads((sweep_dir / ".progress.json").read_text())
    command = "quadnav " + " ".join(state.get("argv") or ["experiment=terrain_suite"])
    wall = time.time() - state["started"] if "started" in state else None
    wall_text = f", wall time {wall / 60:.1f} min" if wall is not None else ""
    machine = (
        f"{platform.system()} {platform.machine()}, {os.cpu_count()} cores, "
        f"Python {platform.python_version()}"
    )
    return f"\n`{command}`: {n_runs} runs{wall_text}, {machine}, {stamp}.\n\n"


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    missing = [d for d in args.dirs if not Path(d).exists()]
    if missing:
        print(f"quadnav-report: error: no such directory: {', '.join(missing)}", file=sys.stderr)
        return 2
    df = load_results(args.dirs)
    if df.empty:
        print(
            f"quadnav-report: error: no readable result.json below {', '.join(args.dirs)}",
            file=sys.stderr,
        )
        return 1
    n_runs = len(df)
    if args.ompl_log is not None:
        from quadnav.io.ompl_log import write_logs

        logs = write_logs(args.dirs, args.ompl_log)
        print(f"quadnav-report: {len(logs)} OMPL log(s) -> {args.ompl_log}", file=sys.stderr)
        return 0 if logs else 1
    if args.reasons:
        from quadnav.io.reasons import report_reasons

        return report_reasons(df, args.dirs, args.out or Path(args.dirs[0]))
    if args.robustness:
        from quadnav.io.robustness import report_robustness

        return report_robustness(df, args.robustness, args.out or Path(args.dirs[0]))
    if args.with_report or args.paper:
        df = pd.concat([report_rows(), df], ignore_index=True)
    try:
        csv_table, md_table = build_table(df, args.by, suite=args.suite, paper=args.paper)
    except KeyError as exc:
        print(f"quadnav-report: error: {exc.args[0]}", file=sys.stderr)
        return 2
    out = args.out or Path(args.dirs[0])
    out = out if out.suffix == "" else out.parent  # --out results/x/table.md also means the folder
    out.mkdir(parents=True, exist_ok=True)
    csv_table.to_csv(out / "table.csv", index=False)
    markdown = to_markdown(md_table)
    stamp = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    header = (
        f"<!-- quadnav-report {' '.join(args.dirs)}: {n_runs} runs, {stamp}, "
        f"{platform.system()} {platform.machine()}, Python {platform.python_version()} -->\n"
    )
    if args.suite:
        header += _suite_header(Path(args.dirs[0]), n_runs, stamp)
    name = "terrain_suite" if args.suite else "paper_table" if args.paper else "table"
    if args.paper:
        markdown += "\n" + paper_notes(df)
    if name != "table":
        csv_table.to_csv(out / f"{name}.csv", index=False)
    (out / f"{name}.md").write_text(header + markdown)
    print(markdown, end="")
    if args.plots:
        from quadnav.io.figures import sweep_figures

        for path in sweep_figures(
            df[df.get("source", "quadnav") != "report"] if args.with_report or args.paper else df,
            out,
        ):
            print(f"quadnav-report: wrote {path}", file=sys.stderr)
    print(
        f"quadnav-report: {n_runs} runs -> {out / 'table.csv'}, {out / 'table.md'}", file=sys.stderr
    )
    return 0
