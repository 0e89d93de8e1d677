"""Physics replay and point-cloud maps, end to end through the runner.

    PYTHONPATH=. python benchmarks/bench_sim.py [--worlds flat obstacle fractal] [--out DIR]
    PYTHONPATH=. python benchmarks/bench_sim.py --pointcloud        # the depth-camera map runs

The replay part runs the whole pipeline with ``robot=robosimian sim=pybullet`` on each
world and prints whether the replayed robot fell, its final distance to the goal, the
stance feet's slip and the torso's deviation from the plan (the issue's bar: no fall, goal
within 0.2 m, slip < 2 cm). The point-cloud part runs the obstacle world with
``heightmap=pointcloud`` at noise 0 and 1 cm and prints the map's RMSE against the ray-cast
map over the observed cells, the observed fraction and whether the plan reached the goal.
Each run's directory (result.json, trace.mcap ...) is kept under ``--out``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from quadnav.app.config import compose
from quadnav.app.runner import run
from tests.world.worlds_from_conf import GENTLE_FRACTAL_OVERRIDES

SIM_COLUMNS = (
    "sim_fell",
    "sim_fall_reason",
    "sim_goal_err_m",
    "sim_foot_slip_m",
    "sim_torso_err_m",
    "sim_torso_rms_m",
    "sim_max_tilt_deg",
    "sim_duration_s",
    "sim_wall_s",
)
MAP_COLUMNS = (
    "map_rmse_m",
    "map_max_err_m",
    "observed_fraction",
    "map_build_s",
    "goal_reached",
    "goal_err_m",
)


def run_one(out: Path, overrides: list[str]) -> dict:
    cfg = compose([*overrides, f"hydra.run.dir={out}"])
    t0 = time.perf_counter()
    row = run(cfg, out, skip_complete=False)
    row["total_s"] = time.perf_counter() - t0
    return row


def fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:.4f}"
    return str(value)


def print_row(name: str, row: dict, columns) -> None:
    head = f"{name:<28} status={row.get('status')}"
    if row.get("status") != "ok":
        head += f" ({row.get('failed_stage')}: {row.get('message')})"
    print(head)
    print("    " + "  ".join(f"{c}={fmt(row.get(c))}" for c in (*columns, "total_s")))


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--worlds", nargs="+", default=["flat", "obstacle", "fractal"])
    parser.add_argument(
        "--pointcloud", action="store_true", help="run the depth-camera map runs instead"
    )
    parser.add_argument(
        "--out", type=Path, default=None, help="keep run directories here (default: a temp dir)"
    )
    args = parser.parse_args()
    out = args.out or Path(tempfile.mkdtemp(prefix="quadnav_bench_sim_"))
    print(f"run directories under {out}")
    if args.pointcloud:
        for sigma in (0.0, 0.01):
            name = f"obstacle pointcloud s={sigma}"
            overrides = ["world=obstacle", "heightmap=pointcloud", f"heightmap.noise_sigma={sigma}"]
            row = run_one(out / f"pointcloud_{sigma}", overrides)
            print_row(name, row, MAP_COLUMNS)
        return
    for world in args.worlds:
        pin = list(GENTLE_FRACTAL_OVERRIDES) if world == "fractal" else []  # as first timed
        row = run_one(
            out / f"sim_{world}", [f"world={world}", *pin, "robot=robosimian", "sim=pybullet"]
        )
        print_row(f"{world} sim=pybullet", row, SIM_COLUMNS)


if __name__ == "__main__":
    main()
