"""Body planners on the three built-in worlds: the report's A* against OMPL.

    PYTHONPATH=. python benchmarks/bench_body.py [--seeds 5] [--worlds flat obstacle fractal]

Builds each world's maps with the default height mapper and cost model, then plans with
A* (defaults, i.e. heuristic=auto; with each other heuristic: terrain, lattice, the report's
alone; weighted, w_h = 1.5), OMPL RRTConnect
(defaults) and
OMPL RRTstar (1 s), each over several seeds (the A* is deterministic: its seeds repeat
the plan for timing). The first line times a fixed Python loop, to tell a loaded machine
from a slow planner. Prints median wall time, CPU time (process_time: less dependent on
the machine load), expansions (OMPL: validity checks), path cost
(the A*'s measure, traversability.path_cost) and length, with the min-max over seeds.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time

import numpy as np
from omegaconf import OmegaConf

from quadnav.app.config import build
from quadnav.errors import StageFailure
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.maps.terrain import terrain_maps
from quadnav.paths import CONF_DIR, ROBOTS_DIR
from quadnav.planning.body.astar import AStarBodyPlanner
from quadnav.planning.body.ompl_planner import OmplBodyPlanner
from quadnav.robot.spec_file import load_robot_file
from quadnav.world.world import WorldGenerator
from tests.world.worlds_from_conf import GENTLE_FRACTAL


def option(group: str, name: str, seed: int = 0):
    root = OmegaConf.create(
        {"seed": seed, group: OmegaConf.load(CONF_DIR / group / f"{name}.yaml")}
    )
    return root[group]


def world_maps(name: str):
    cfg = option("world", name)
    if name == "fractal":  # the gentle terrain these timings were first taken on
        cfg = OmegaConf.merge(cfg, GENTLE_FRACTAL)
    world = build(cfg, WorldGenerator, "world").build()
    height = build(option("heightmap", "trimesh"), HeightMapper, "heightmap").build(
        world, np.random.default_rng(0)
    )
    return world, terrain_maps(height, build(option("costmap", "report"), CostModel, "costmap"))


PLANNERS = {
    "astar": lambda seed: AStarBodyPlanner(),  # heuristic=auto
    "astar-terrain-h": lambda seed: AStarBodyPlanner(heuristic="terrain"),
    "astar-lattice-h": lambda seed: AStarBodyPlanner(heuristic="lattice"),
    "astar-report-h": lambda seed: AStarBodyPlanner(heuristic="report"),
    "astar-w_h=1.5": lambda seed: AStarBodyPlanner(w_h=1.5),  # weighted A*: bounded-suboptimal
    "ompl-RRTConnect": lambda seed: OmplBodyPlanner(seed=seed),
    "ompl-RRTstar-1s": lambda seed: OmplBodyPlanner(planner="RRTstar", time_limit_s=1.0, seed=seed),
}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--worlds", nargs="+", default=["flat", "obstacle", "fractal"])
    ap.add_argument("--planners", nargs="+", default=list(PLANNERS))
    args = ap.parse_args(argv)
    t0 = time.perf_counter()
    sum(range(3_000_000))  # a load gauge: ~0.04 s on an idle core of this machine class
    print(f"load gauge: sum(range(3e6)) took {time.perf_counter() - t0:.3f} s")
    base = load_robot_file(ROBOTS_DIR / "robosimian" / "robot.yaml").spec.base_state
    print(
        "{:9} {:16} {:>3} {:>16} {:>7} {:>17} {:>18} {:>8}".format(
            "world", "planner", "ok", "time ms", "cpu ms", "expansions", "cost", "length m"
        )
    )
    for wname in args.worlds:
        world, maps = world_maps(wname)
        for pname in args.planners:
            rows = []
            for seed in range(args.seeds):
                try:
                    cpu0 = time.process_time()
                    p = PLANNERS[pname](seed).plan(
                        maps, world.region, base, world.start, world.goal
                    )
                    cpu = (time.process_time() - cpu0) * 1e3  # less load-dependent than wall
                    rows.append((p.search_s * 1e3, cpu, p.expansions, p.cost, p.length_m))
                except StageFailure as exc:
                    print(
                        f"  {wname} {pname} seed {seed}: {exc.status}: {exc.message}",
                        file=sys.stderr,
                    )
            if not rows:
                print(f"{wname:9} {pname:16} {0:>3}")
                continue
            t, u, e, c, n = zip(*rows, strict=True)

            def fmt(v, f):
                return f"{statistics.median(v):{f}} [{min(v):{f}}-{max(v):{f}}]"

            print(
                f"{wname:9} {pname:16} {len(rows):>3} {fmt(t, '.0f'):>16} "
                f"{statistics.median(u):7.0f} {fmt(e, '.0f'):>17} "
                f"{fmt(c, '.2f'):>18} {statistics.median(n):8.2f}"
            )


if __name__ == "__main__":
    main()
