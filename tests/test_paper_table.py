"""``results/paper_table.md`` and ``.csv`` are what ``quadnav experiment=paper`` produces
(up to timing noise).

The whole experiment takes minutes, so this re-runs its planning stages (``stop_after=steps``)
for quadnav's defaults on each world and compares the deterministic columns with the
committed CSV: expansions, steps and path length. The motion columns (IK failures, collision
seconds) come from the same plans; they are checked end to end by tests/gait. To update the
table on purpose, run ``quadnav experiment=paper`` and copy ``results/sweeps/paper/
paper_table.md`` and ``paper_table.csv`` into ``results/`` (the markdown under its heading).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pandas as pd
import pytest

from quadnav.app.runner import run
from quadnav.paths import REPO_ROOT

TABLE = REPO_ROOT / "results" / "paper_table.csv"
WORLDS = ["flat", "obstacle", "fractal", "blocks", "terraces"]


def _committed(world: str) -> pd.Series:
    table = pd.read_csv(TABLE)
    ours = table[(table["World"] == world) & (table["source"] == "quadnav")]
    presets = ours["choices"].map(lambda c: ast.literal_eval(c).get("preset"))
    (row,) = [r for (_, r), p in zip(ours.iterrows(), presets, strict=True) if p == "quadnav"]
    return row


def test_the_markdown_has_the_reports_columns_and_every_world():
    md = (REPO_ROOT / "results" / "paper_table.md").read_text()
    header = next(line for line in md.splitlines() if line.startswith("| World"))
    assert header.split("|")[1:3] == [" World ", " source "]
    for world in WORLDS:
        assert f"| {world} | quadnav |" in md and f"| {world} | quadnav, report_like |" in md
    assert "`preset=report_like`" in md  # the defaults beyond the report, named


@pytest.mark.slow
@pytest.mark.parametrize("world", WORLDS)
def test_committed_table_matches_a_fresh_run(cfg_factory, tmp_path: Path, world: str):
    committed = _committed(world)
    cfg = cfg_factory("experiment=paper", f"world={world}", "stop_after=steps", "cache=off")
    row = run(cfg, tmp_path)
    assert row["hl_expansions"] == int(committed["hl_expansions"])
    if committed["status"] == "no_step_plan":  # (terraces: the step search's budget runs out)
        # the same failure; how many expansions fit in its CPU seconds is the machine's
        assert row["status"] == "no_step_plan", row["message"]
        return
    assert row["status"] == "stopped", row["message"]
    assert row["step_expansions"] == int(committed["step_expansions"])
    assert row["n_steps"] == int(committed["n_steps"])
    assert row["path_length_m"] == pytest.approx(float(committed["path_length_m"]), abs=1e-3)
