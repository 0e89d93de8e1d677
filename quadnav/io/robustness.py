"""Robustness curves: success rate against one swept config key (``quadnav-report --robustness``).

``quadnav-report DIR --robustness KEY`` reads KEY's value from each row's ``overrides`` (the
sweep's ``KEY=value``), groups the rows by world and value, and writes into ``--out`` (default
DIR):

- ``robustness_<KEY>.csv`` (and ``.md``, printed): per world and value the runs, the clean
  walks (``success``, ``quadnav.io.tables.succeeded``: nothing else counts), the success rate,
  its 95 % Wilson score interval, and the failures by status;
- ``robustness_<KEY>_<world>.png``: the success rate against the value with the interval as
  error bars and a band, each point labelled k/n.

A value is a number, or a list of numbers whose largest is the curve's x (terraces'
``world.step_heights=[0.2,0.2,0.2]``: the highest step); anything else is a category, in
the order the sweep gave it. The experiments ``robustness_noise``, ``robustness_resolution``,
``robustness_blocks``, ``robustness_terraces`` and ``robustness_fractal`` call this at the end.
"""

from __future__ import annotations

import re
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy.stats import norm

from quadnav.io.results import NOT_FAILED

DPI = 110
CONFIDENCE = 0.95
NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def wilson_interval(
    successes: Any, runs: Any, confidence: float = CONFIDENCE
) -> tuple[np.ndarray, np.ndarray]:
    """Wilson score interval ``(low, high)`` of a binomial proportion ``successes / runs``.

    Vectorised over numpy arrays; ``runs == 0`` gives (nan, nan). Unlike the normal
    approximation it stays inside [0, 1] and is not empty at 0/n or n/n.
    """
    k = np.asarray(successes, dtype=float)
    n = np.asarray(runs, dtype=float)
    if np.any(k < 0) or np.any(k > n):
        raise ValueError(f"successes must lie in [0, runs]: successes={successes}, runs={runs}")
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence={confidence} must lie in (0, 1)")
    z = norm.ppf(0.5 + confidence / 2.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = k / n
        denom = 1.0 + z**2 / n
        centre = (p + z**2 / (2.0 * n)) / denom
        half = z / denom * np.sqrt(p * (1.0 - p) / n + z**2 / (4.0 * n**2))
        low, high = np.clip(centre - half, 0.0, 1.0), np.clip(centre + half, 0.0, 1.0)
    return np.where(n > 0, low, np.nan), np.where(n > 0, high, np.nan)


def override_value(overrides: Sequence[str] | None, key: str) -> str | None:
    """The value ``key`` was given in ``overrides`` (the last one wins; ``+key=`` counts)."""
    found = None
    for ov in overrides or []:
        name, sep, value = str(ov).partition("=")
        if sep and name.lstrip("+~") == key:
            found = value
    return found


def as_x(value: str | None) -> float | str | None:
    """A number; a list of numbers as its largest; anything else as the text itself."""
    if value is None:
        return None
    text = value.strip().strip("'\"")
    if re.fullmatch(NUMBER, text):
        return float(text)
    if re.fullmatch(rf"\[\s*{NUMBER}(?:\s*,\s*{NUMBER})*\s*\]", text):
        return max(float(v) for v in re.findall(NUMBER, text))
    return text


def robustness_table(df: pd.DataFrame, key: str) -> pd.DataFrame:
    """Per world and swept value: runs, successes, success rate, Wilson 95 % bounds, failures.

    Raises KeyError naming the override keys the rows do have when no row sets ``key``.
    """
    from quadnav.io.tables import WORLD_ORDER, succeeded

    overrides = df["overrides"] if "overrides" in df else pd.Series([None] * len(df))
    x = overrides.map(lambda ovs: as_x(override_value(ovs, key)))
    if x.isna().all():
        keys = sorted(
            {str(o).partition("=")[0] for ovs in overrides if ovs for o in ovs} - {"experiment"}
        )
        raise KeyError(
            f"--robustness {key}: no row sets {key} in its overrides; the rows' override keys "
            f"are: {', '.join(keys) or 'none'} (name the one the sweep varied)"
        )
    data = df.assign(_x=x, _ok=succeeded(df)).loc[x.notna()]
    numeric = all(isinstance(v, float) for v in data["_x"])
    order = sorted(set(data["_x"])) if numeric else list(dict.fromkeys(data["_x"]))
    rows = []
    for world, runs in data.groupby("world", sort=False):
        for value in order:
            sub = runs[runs["_x"] == value]
            if sub.empty:
                continue
            n, k = len(sub), int(sub["_ok"].sum())
            low, high = wilson_interval(k, n)
            statuses = sub["status"][~sub["status"].isin(NOT_FAILED)].value_counts()
            stopped = int((sub["status"] == "stopped").sum())
            failures = ", ".join(f"{s} x{c}" for s, c in statuses.items())
            if stopped:  # not judged, so not a success either
                failures = ", ".join(filter(None, [failures, f"stopped x{stopped}"]))
            rows.append(
                {
                    "world": world,
                    key: value,
                    "runs": n,
                    "successes": k,
                    "success_rate": k / n,
                    "ci_low": float(low),
                    "ci_high": float(high),
                    "failures": failures or "-",
                }
            )
    out = pd.DataFrame(rows)
    rank = out["world"].map(lambda w: WORLD_ORDER.index(w) if w in WORLD_ORDER else 99)
    return out.assign(_r=rank).sort_values("_r", kind="stable").drop(columns="_r")


def robustness_figure(table: pd.DataFrame, key: str, world: str, path: Path) -> Path:
    """Success rate against ``key`` on ``world``, with the Wilson intervals (one PNG)."""
    sub = table[table["world"] == world]
    values = list(sub[key])
    numeric = all(isinstance(v, float) for v in values)
    x = np.asarray(values, float) if numeric else np.arange(len(values), dtype=float)
    rate, low, high = (sub[c].to_numpy(float) for c in ("success_rate", "ci_low", "ci_high"))
    fig = Figure(figsize=(6.4, 4.2), dpi=DPI, layout="constrained")
    FigureCanvasAgg(fig)
    ax = fig.subplots()
    ax.fill_between(x, low, high, color="tab:blue", alpha=0.15, label="95 % Wilson interval")
    ax.errorbar(
        x,
        rate,
        yerr=[rate - low, high - rate],
        fmt="o-",
        color="tab:blue",
        capsize=4,
        label="success rate (clean walks)",
    )
    for xi, r, k, n in zip(x, rate, sub["successes"], sub["runs"], strict=True):
        ax.annotate(f"{k}/{n}", (xi, r), textcoords="offset points", xytext=(6, 6), fontsize=8)
    ax.set_xticks(x, [f"{v:g}" if numeric else str(v) for v in values])  # the swept values
    ax.margins(x=0.08)
    ax.set_ylim(-0.03, 1.08)
    ax.set_xlabel(key)
    ax.set_ylabel("success rate")
    n_runs = sorted(set(sub["runs"]))
    runs_text = f"{n_runs[0]}" if len(n_runs) == 1 else f"{n_runs[0]}-{n_runs[-1]}"
    ax.set_title(f"{world}: success rate against {key} ({runs_text} runs per value)", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


def file_stem(key: str) -> str:
    return "robustness_" + re.sub(r"[^A-Za-z0-9._-]", "_", key)


def write_robustness(df: pd.DataFrame, key: str, out_dir: str | Path) -> list[Path]:
    """The CSV, the Markdown table and a PNG per world; returns the files written."""
    from quadnav.io.tables import to_markdown

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    table = robustness_table(df, key)
    stem = file_stem(key)
    written = [out_dir / f"{stem}.csv", out_dir / f"{stem}.md"]
    table.to_csv(written[0], index=False)
    written[1].write_text(
        f"Success rate (clean walks) against `{key}`, 95 % Wilson score intervals.\n\n"
        + to_markdown(table)
    )
    for world in dict.fromkeys(table["world"]):
        name = re.sub(r"[^A-Za-z0-9._-]", "_", str(world))
        written.append(robustness_figure(table, key, world, out_dir / f"{stem}_{name}.png"))
    return written


def report_robustness(df: pd.DataFrame, key: str, out_dir: str | Path) -> int:
    """``quadnav-report --robustness KEY``: write the files, print the table; the exit code."""
    out_dir = Path(out_dir)
    out_dir = out_dir if out_dir.suffix == "" else out_dir.parent
    try:
        written = write_robustness(df, key, out_dir)
    except KeyError as exc:
        print(f"quadnav-report: error: {exc.args[0]}", file=sys.stderr)
        return 2
    print(written[1].read_text(), end="")
    for path in written:
        print(f"quadnav-report: wrote {path}", file=sys.stderr)
    return 0
