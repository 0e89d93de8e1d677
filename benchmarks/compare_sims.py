"""Two physics replays of the same kinematic walks, side by side (issue 18's MuJoCo table).

    python benchmarks/compare_sims.py PYBULLET_SWEEP MUJOCO_SWEEP > table.md

Each argument is a sweep directory of ``quadnav experiment=terrain_suite 'seed=range(2)'``
with ``sim=pybullet`` and ``sim=mujoco`` (``experiment=terrain_suite_sim`` is the first).
Prints two markdown tables: per world (falls, median goal error, worst foot slip and torso
error, successes) and per run (the same, with each replay's wall time and status). A run
whose kinematic walk did not finish has no replay: its cells are ``-``. The two sweeps must
hold the same (world, seed) runs, and a pair's kinematic walks must have the same number of
motion ticks (the same motion replayed), or it stops and says which.
"""

from __future__ import annotations

import argparse
import json
import statistics
from pathlib import Path

WORLDS = ("flat", "obstacle", "blocks", "terraces", "fractal", "cinder_blocks")
SIMS = ("pybullet", "mujoco")


def load(sweep: Path) -> dict[tuple[str, int], dict]:
    rows = {}
    for path in sorted(sweep.glob("*/result.json")):
        row = json.loads(path.read_text())
        rows[(row["world"], int(row["seed"]))] = row
    if not rows:
        raise SystemExit(f"{sweep}: no */result.json (not a sweep directory?)")
    return rows


def replayed(row: dict) -> bool:
    return row.get("sim_fell") is not None


def fell(row: dict) -> str:
    if not replayed(row):
        return "-"
    return f"yes ({row.get('sim_fall_reason')})" if row["sim_fell"] else "no"


def num(row: dict, key: str) -> str:
    v = row.get(key)
    return "-" if v is None or not replayed(row) else f"{float(v):.3f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pybullet", type=Path)
    parser.add_argument("mujoco", type=Path)
    args = parser.parse_args()
    runs = {sim: load(d) for sim, d in zip(SIMS, (args.pybullet, args.mujoco), strict=True)}
    keys = sorted(runs["pybullet"], key=lambda k: (WORLDS.index(k[0]), k[1]))
    if set(keys) != set(runs["mujoco"]):
        raise SystemExit(
            f"the sweeps hold different runs: {sorted(set(keys) ^ set(runs['mujoco']))}"
        )
    for key in keys:
        a, b = (runs[sim][key] for sim in SIMS)
        if a.get("n_ticks") != b.get("n_ticks"):
            ticks = f"{a.get('n_ticks')} vs {b.get('n_ticks')} motion ticks"
            raise SystemExit(f"{key}: the kinematic walks differ ({ticks})")

    cols = [
        ("fell", lambda rs: f"{sum(bool(r.get('sim_fell')) for r in rs)}/{sum(map(replayed, rs))}"),
        ("goal error median (m)", lambda rs: _agg(rs, "sim_goal_err_m", statistics.median)),
        ("foot slip max (m)", lambda rs: _agg(rs, "sim_foot_slip_m", max)),
        ("torso error max (m)", lambda rs: _agg(rs, "sim_torso_err_m", max)),
        ("success", lambda rs: f"{sum(bool(r.get('success')) for r in rs)}/{len(rs)}"),
    ]
    head = ["World", "runs"] + [f"{name}: {sim}" for name, _ in cols for sim in SIMS]
    print("Per world:\n")
    print(_row(head))
    print(_row(["---"] * len(head)))
    for world in WORLDS:
        ks = [k for k in keys if k[0] == world]
        if not ks:
            continue
        cells = [world, str(len(ks))]
        for _, f in cols:
            cells += [f([runs[sim][k] for k in ks]) for sim in SIMS]
        print(_row(cells))

    per = [
        ("fell", fell),
        ("goal error (m)", lambda r: num(r, "sim_goal_err_m")),
        ("foot slip max (m)", lambda r: num(r, "sim_foot_slip_m")),
        ("torso error max (m)", lambda r: num(r, "sim_torso_err_m")),
        ("replay wall (s)", lambda r: "-" if not replayed(r) else f"{r['sim_wall_s']:.1f}"),
        ("status", lambda r: str(r["status"])),
    ]
    head = ["World", "seed", "kinematic walk"] + [f"{n}: {sim}" for n, _ in per for sim in SIMS]
    print("\nPer run:\n")
    print(_row(head))
    print(_row(["---"] * len(head)))
    for key in keys:
        a = runs["pybullet"][key]
        clean = (
            a.get("ik_failures") == 0
            and not a.get("env_collision_s")
            and not a.get("self_collision_s")
        )
        walk = "clean" if replayed(a) and clean else a["status"]
        cells = [key[0], str(key[1]), walk]
        for _, f in per:
            cells += [f(runs[sim][key]) for sim in SIMS]
        print(_row(cells))


def _agg(rows: list[dict], key: str, how) -> str:
    vals = [float(r[key]) for r in rows if replayed(r) and r.get(key) is not None]
    return f"{how(vals):.3f}" if vals else "-"


def _row(cells: list[str]) -> str:
    return "| " + " | ".join(cells) + " |"


if __name__ == "__main__":
    main()
