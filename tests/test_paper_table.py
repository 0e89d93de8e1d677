"""``results/paper_table.md`` is what ``quadnav experiment=paper`` produces (up to timing noise).

The whole experiment takes minutes, so this re-runs its planning stages (``stop_after=steps``)
on each of the report's worlds and compares the deterministic columns with the committed
table: expansions, steps and path length. The motion columns (IK failures, collision
seconds) come from the same plans; they are checked end to end by tests/gait. To update the
table on purpose, run ``quadnav experiment=paper`` and copy ``results/sweeps/paper/table.md``
under the heading of ``results/paper_table.md``.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from quadnav.app.runner import run
from quadnav.paths import REPO_ROOT

TABLE = REPO_ROOT / "results" / "paper_table.md"


def _rows() -> dict[str, dict[str, str]]:
    lines = [line for line in TABLE.read_text().splitlines() if line.startswith("| ")]
    header = [c.strip() for c in lines[0].strip("|").split("|")]
    rows = {}
    for line in lines[2:]:
        row = dict(zip(header, (c.strip() for c in line.strip("|").split("|")), strict=True))
        if row["source"] == "quadnav":
            rows[row["World"]] = row
    return rows


@pytest.mark.slow
@pytest.mark.parametrize("world", ["flat", "obstacle", "fractal"])
def test_committed_table_matches_a_fresh_run(cfg_factory, tmp_path: Path, world: str):
    committed = _rows()[world]
    assert committed["status"] == "ok"
    row = run(cfg_factory("experiment=paper", f"world={world}", "stop_after=steps"), tmp_path)
    assert row["status"] == "stopped", row["message"]
    assert row["hl_expansions"] == int(committed["hl_expansions"])
    assert row["step_expansions"] == int(committed["step_expansions"])
    assert row["n_steps"] == int(committed["n_steps"])
    assert row["path_length_m"] == pytest.approx(float(committed["path_length_m"]), abs=1e-3)
