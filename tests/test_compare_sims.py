"""benchmarks/compare_sims.py: two replays' sweeps side by side, on hand-written result rows."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def sweep(tmp_path: Path, name: str, rows: list[dict]) -> Path:
    for row in rows:
        run = tmp_path / name / f"seed={row['seed']},world={row['world']}"
        run.mkdir(parents=True)
        (run / "result.json").write_text(json.dumps(row))
    return tmp_path / name


def row(world, seed, fell=False, goal=0.02, ticks=100, status="ok", replayed=True) -> dict:
    out = {"world": world, "seed": seed, "n_ticks": ticks, "status": status}
    out |= {"success": status == "ok", "ik_failures": 0, "env_collision_s": 0.0}
    if replayed:
        out |= {"sim_fell": fell, "sim_fall_reason": "unplanned_support" if fell else None}
        out |= {"sim_goal_err_m": goal, "sim_foot_slip_m": 0.01, "sim_torso_err_m": 0.05}
        out |= {"sim_wall_s": 12.5}
    return out


def compare(a: Path, b: Path) -> subprocess.CompletedProcess:
    script = ROOT / "benchmarks" / "compare_sims.py"
    return subprocess.run(
        [sys.executable, str(script), str(a), str(b)], capture_output=True, text=True
    )


def test_falls_goal_errors_and_missing_replays_are_tabulated(tmp_path):
    pb = sweep(
        tmp_path,
        "pb",
        [
            row("blocks", 0),
            row("blocks", 1, goal=0.04),
            row("terraces", 0, status="no_step_plan", replayed=False),
        ],
    )
    mj = sweep(
        tmp_path,
        "mj",
        [
            row("blocks", 0, fell=True, goal=3.5, status="sim_fell"),
            row("blocks", 1, goal=0.1),
            row("terraces", 0, status="no_step_plan", replayed=False),
        ],
    )
    out = compare(pb, mj)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    blocks = next(line for line in lines if line.startswith("| blocks | 2 |"))
    # fell pb, mj | goal median pb, mj | slip | torso | success pb, mj
    assert blocks.split(" | ")[2:6] == ["0/2", "1/2", "0.030", "1.800"]
    assert blocks.rstrip(" |").endswith("2/2 | 1/2")
    assert "| terraces | 1 | 0/0 | 0/0 | - | - |" in out.stdout
    fallen = next(line for line in lines if line.startswith("| blocks | 0 | clean |"))
    assert "| no | yes (unplanned_support) |" in fallen and fallen.endswith("| ok | sim_fell |")


def test_sweeps_of_different_walks_are_refused(tmp_path):
    pb = sweep(tmp_path, "pb", [row("flat", 0, ticks=100)])
    out = compare(pb, sweep(tmp_path, "mj", [row("flat", 0, ticks=101)]))
    assert out.returncode != 0 and "('flat', 0): the kinematic walks differ" in out.stderr
    out = compare(pb, sweep(tmp_path, "mj2", [row("flat", 1)]))
    assert out.returncode != 0 and "different runs" in out.stderr
    out = compare(pb, tmp_path / "nothing")
    assert out.returncode != 0 and "no */result.json" in out.stderr
