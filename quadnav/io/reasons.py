"""Why plans fail: the rejection reasons of a sweep (``quadnav-report DIR... --reasons``).

Three stages count why they turned something down, per run:

- the body planner: ``body_rejections`` (``quadnav.planning.body.base.BODY_REJECTIONS``:
  region, unknown, cost, height_spread, reach, body_clearance, dead_end, budget), candidate
  torso states;
- the step planner: ``step_rejections`` (height, kinematics, limb_clearance, torso_shift,
  torso_pose, banned, budget), candidate footholds;
- the crawl: ``tick_failures`` (ik, self_collision, env_collision, unstable), control ticks.
  A row that has no ``tick_failures`` gets it from its columns: ``ik_failures`` (ticks),
  ``self_collision_s`` and ``env_collision_s`` over the tick ``dt`` (``1 / gait.rate_hz`` from
  the run's ``.hydra/config.yaml``, else ``motion_duration_s / (n_ticks - 1)``; the seconds are
  a tick count times dt, so the division is exact after rounding), and ``unstable`` 1 when
  ``min_stability_margin_m <= 0`` (the row keeps no count of unstable ticks: this one counts
  runs).

``--reasons`` sums each count over the runs of every world x planner and writes into
``--out`` (default: the first DIR) ``reasons.csv`` (a row per world, stage and planner:
``runs``, ``failures`` (the runs that failed at that stage: ``failed_stage`` body or steps,
or a crawl's tick failure among ``failure_reasons``), ``counted`` (the runs whose row has
the counts: a run that never reached the stage, or predates the column, has none), then
every reason), ``reasons.md`` (a table per stage, printed) and ``reasons.png`` (a bar chart
per stage, a bar per world and reason; ``quadnav.io.figures.reasons_figure``).
"""

from __future__ import annotations

import math
import platform
import sys
from collections.abc import Sequence
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pandas as pd

from quadnav.io.results import RESULT_FILE
from quadnav.planning.body.base import BODY_REJECTIONS
from quadnav.planning.steps.successors import REJECTIONS

# the step planner's rules, in order (any other key a row has, from an older or a plugin
# planner, is shown after these)
STEP_REJECTIONS = REJECTIONS
TICK_FAILURES = ("ik", "self_collision", "env_collision", "unstable")
# a crawl's failure statuses, one per tick failure (quadnav.verdict)
TICK_STATUSES = ("ik_failure", "self_collision", "env_collision", "unstable")

# stage -> (its heading, the row column of its counts, the row column naming its planner)
STAGES = {
    "body": ("body planner: candidate torso states", "body_rejections", "planner_body"),
    "steps": ("step planner: candidate footholds", "step_rejections", "planner_steps"),
    "crawl": ("crawl: control ticks", "tick_failures", "gait"),
}
ORDER = {"body": BODY_REJECTIONS, "steps": STEP_REJECTIONS, "crawl": TICK_FAILURES}


def _number(v: Any) -> float | None:
    if v is None or isinstance(v, bool) or not isinstance(v, int | float):
        return None
    return None if math.isnan(v) else float(v)


def rate_hz(run_dir: Path | None) -> float | None:
    """``gait.rate_hz`` of the run's composed config (``.hydra/config.yaml``), or None."""
    if run_dir is None:
        return None
    path = run_dir / ".hydra" / "config.yaml"
    if not path.is_file():
        return None
    import yaml

    try:
        cfg = yaml.safe_load(path.read_text())
        value = _number((cfg.get("gait") or {}).get("rate_hz"))
    except (OSError, yaml.YAMLError, AttributeError):
        return None
    return value if value and value > 0 else None


def tick_failures(row: dict, run_dir: Path | None = None) -> dict | None:
    """The crawl's failed ticks ``{ik, self_collision, env_collision, unstable}`` of a row:
    its own ``tick_failures`` when it has one, else from its columns (module docstring);
    None for a run without a motion."""
    own = row.get("tick_failures")
    if isinstance(own, dict):
        return {k: int(v) for k, v in own.items() if _number(v) is not None}
    ik = _number(row.get("ik_failures"))
    if ik is None:
        return None  # no motion: the crawl never ran
    hz = rate_hz(run_dir)
    dt = 1.0 / hz if hz else None
    n_ticks, duration = _number(row.get("n_ticks")), _number(row.get("motion_duration_s"))
    if dt is None and n_ticks is not None and n_ticks > 1 and duration:
        dt = duration / (n_ticks - 1)
    out = {"ik": int(ik)}
    for key, col in (("self_collision", "self_collision_s"), ("env_collision", "env_collision_s")):
        seconds = _number(row.get(col)) or 0.0
        if seconds == 0.0:
            out[key] = 0
        elif dt is not None:
            out[key] = int(round(seconds / dt))
    margin = _number(row.get("min_stability_margin_m"))
    out["unstable"] = int(margin is not None and margin <= 0.0)
    return out


def run_dir_of(row: dict, dirs: Sequence[str | Path]) -> Path | None:
    """The run directory of a row that ``quadnav.io.tables.load_results`` read (its ``run``:
    the path below one of ``dirs``, named from that dir's own name)."""
    run = row.get("run")
    if not isinstance(run, str):
        return None
    if Path(run).is_absolute():
        return Path(run)
    for d in dirs:
        root = Path(d).resolve()
        root = root.parent if root.is_file() else root
        candidate = root.parent / run
        if (candidate / RESULT_FILE).is_file():
            return candidate
    return None


def _stage_failed(stage: str, row: dict) -> bool:
    if stage == "crawl":
        reasons = row.get("failure_reasons")
        return isinstance(reasons, list) and any(r in TICK_STATUSES for r in reasons)
    return row.get("failed_stage") == stage


def _label(v: Any) -> str:
    return "?" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v)


def reasons_table(df: pd.DataFrame, dirs: Sequence[str | Path] = ()) -> pd.DataFrame:
    """A row per world, stage and planner: ``runs``, ``failures``, ``counted`` and each
    reason's count summed over the runs (see the module docstring); worlds in
    ``quadnav.io.tables.WORLD_ORDER``, stages body, steps, crawl."""
    from quadnav.io.tables import WORLD_ORDER

    records = df.to_dict("records")
    groups: dict[tuple[str, str, str], dict] = {}
    for row in records:
        row = {k: (None if _is_missing(v) else v) for k, v in row.items()}
        for stage, (_, column, planner_col) in STAGES.items():
            key = (_label(row.get("world")), stage, _label(row.get(planner_col)))
            g = groups.setdefault(key, {"runs": 0, "failures": 0, "counted": 0, "sums": {}})
            g["runs"] += 1
            g["failures"] += int(_stage_failed(stage, row))
            if stage == "crawl":
                counts = tick_failures(row, run_dir_of(row, dirs) if dirs else None)
            else:
                counts = row.get(column) if isinstance(row.get(column), dict) else None
            if counts is None:
                continue
            g["counted"] += 1
            for reason, n in counts.items():
                if _number(n) is not None:
                    g["sums"][reason] = g["sums"].get(reason, 0) + int(n)
    columns = []
    for stage in STAGES:
        seen = {r for (_, s, _), g in groups.items() if s == stage for r in g["sums"]}
        known = list(ORDER[stage])
        columns += [c for c in known + sorted(seen - set(known)) if c not in columns]
    rows = []
    for (world, stage, planner), g in groups.items():
        if g["counted"] == 0 and g["failures"] == 0 and planner == "?":
            continue  # the stage has no planner in these rows and nothing to say
        row = {"world": world, "stage": stage, "planner": planner}
        row.update(runs=g["runs"], failures=g["failures"], counted=g["counted"])
        own = set(ORDER[stage]) | set(g["sums"])
        row.update({c: g["sums"].get(c, 0) if c in own else None for c in columns})
        rows.append(row)
    out = pd.DataFrame(rows, columns=["world", "stage", "planner", "runs", "failures", "counted"])
    if not rows:
        return out
    out = pd.DataFrame(rows)
    stage_rank = out["stage"].map(list(STAGES).index)
    world_rank = out["world"].map(
        lambda w: WORLD_ORDER.index(w) if w in WORLD_ORDER else len(WORLD_ORDER)
    )
    out = out.assign(_w=world_rank, _s=stage_rank).sort_values(
        ["_s", "_w", "world", "planner"], kind="stable"
    )
    out = out.drop(columns=["_w", "_s"]).reset_index(drop=True)
    for c in columns:
        out[c] = out[c].astype("Int64")
    return out


def _is_missing(v: Any) -> bool:
    return v is None or v is pd.NA or (isinstance(v, float) and math.isnan(v))


def stage_reasons(table: pd.DataFrame, stage: str) -> list[str]:
    """The reason columns of ``stage`` in ``reasons_table``'s ``table``, in the stage's own
    order (``ORDER``; others after it): a stage's reasons are filled (0 at least) in its
    rows, the others' empty. (The table's columns are shared: ``budget`` is the body
    planner's last and the step planner's too.)"""
    rows = table[table["stage"] == stage]
    filled = [c for c in table.columns[6:] if rows[c].notna().any()]
    known = [c for c in ORDER[stage] if c in filled]
    return known + [c for c in filled if c not in known]


def reasons_markdown(table: pd.DataFrame) -> str:
    """A Markdown table per stage: world, planner, runs, failures, counted, its reasons."""
    from quadnav.io.tables import to_markdown

    parts = []
    for stage, (heading, column, _) in STAGES.items():
        rows = table[table["stage"] == stage]
        if rows.empty:
            continue
        reasons = stage_reasons(table, stage)
        shown = rows[["world", "planner", "runs", "failures", "counted", *reasons]]
        parts.append(f"### {heading} (`{column}`)\n\n" + to_markdown(shown))
    return "\n".join(parts)


def write_reasons(df: pd.DataFrame, dirs: Sequence[str | Path], out_dir: Path) -> list[Path]:
    """``reasons.csv``, ``reasons.md`` and ``reasons.png`` into ``out_dir`` (the table of
    ``reasons_table``); returns their paths."""
    from quadnav.io.figures import reasons_figure

    table = reasons_table(df, dirs)
    out_dir.mkdir(parents=True, exist_ok=True)
    csv_path, md_path = out_dir / "reasons.csv", out_dir / "reasons.md"
    table.to_csv(csv_path, index=False)
    stamp = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    header = (
        f"<!-- quadnav-report {' '.join(str(d) for d in dirs)} --reasons: {len(df)} runs, "
        f"{stamp}, {platform.system()} {platform.machine()}, "
        f"Python {platform.python_version()} -->\n"
    )
    md_path.write_text(header + reasons_markdown(table))
    return [csv_path, md_path, reasons_figure(table, out_dir / "reasons.png")]


def report_reasons(df: pd.DataFrame, dirs: Sequence[str | Path], out_dir: str | Path) -> int:
    """``quadnav-report DIR... --reasons``: write the files, print the tables; the exit code."""
    out_dir = Path(out_dir)
    out_dir = out_dir if out_dir.suffix == "" else out_dir.parent
    if "source" in df.columns:
        df = df[df["source"] != "report"]  # (the report's own rows have no counts)
    written = write_reasons(df, dirs, out_dir)
    text = written[1].read_text()
    print(text[text.index("-->\n") + 4 :], end="")
    for path in written:
        print(f"quadnav-report: wrote {path}", file=sys.stderr)
    return 0
