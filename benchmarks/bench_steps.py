"""Step-sequence planner timings on the report's three built-in worlds (or ``--worlds``).

    PYTHONPATH=. python benchmarks/bench_steps.py [--repeat 5] [--worlds ...] [override ...]

For each world it builds the inputs of the steps stage as the pipeline does (world, height,
gradient and cost maps, scatter list, body path, robot reach), then plans the footstep
sequence ``--repeat`` times and prints the search's wall-clock time (best and median),
its CPU time (best; the wall clock on a shared machine includes other processes' turns),
expansions, steps, successors scored per expansion and the minimum support margin.
The report's planner took about 3 s per world; the target here is under 100 ms.
Extra arguments are config overrides (e.g. ``planner.steps.w_stability=0``).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from quadnav.app.config import build, compose
from quadnav.errors import StageFailure
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.maps.terrain import terrain_maps
from quadnav.planning.body.base import BodyPlanner
from quadnav.planning.steps.base import StepPlanner
from quadnav.robot.model import RobotModel
from quadnav.world.world import WorldGenerator
from tests.world.worlds_from_conf import GENTLE_FRACTAL_OVERRIDES

WORLDS = ("flat", "obstacle", "fractal")
# the rough worlds of the clean-walk issue (fractal here is the steep default, not the pin)
ROUGH = ("fractal_steep", "blocks", "terraces", "cinder_blocks")


def inputs(world: str, overrides: list[str]):
    # the gentle fractal terrain, as these timings were first taken (fractal_steep: the default)
    pin = GENTLE_FRACTAL_OVERRIDES if world == "fractal" else ()
    name = "fractal" if world == "fractal_steep" else world
    cfg = compose([f"world={name}", *pin, *overrides])
    w = build(cfg.world, WorldGenerator, "world").build()
    robot = build(cfg.robot, RobotModel, "robot")
    height = build(cfg.heightmap, HeightMapper, "heightmap").build(
        w, np.random.default_rng(int(cfg.seed))
    )
    maps = terrain_maps(height, build(cfg.costmap, CostModel, "costmap"), **cfg.scatter)
    path = build(cfg.planner.body, BodyPlanner, "planner/body").plan(
        maps, w.region, robot.spec.base_state, w.start, w.goal
    )
    return cfg, w, robot, maps, path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument(
        "--worlds", nargs="+", default=list(WORLDS), help=f"worlds (also: {', '.join(ROUGH)})"
    )
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    print(
        f"{'world':13s} {'wall best':>10s} {'wall med':>9s} {'cpu best':>9s} {'expans.':>8s} "
        f"{'steps':>6s} {'succ/exp':>8s} {'margin':>7s} {'scatter':>8s} {'path m':>7s}"
    )
    for world in args.worlds:
        cfg, w, robot, maps, path = inputs(world, args.overrides)
        planner = build(cfg.planner.steps, StepPlanner, "planner/steps")
        walls, cpus = [], []
        try:
            for _ in range(args.repeat):
                c0 = time.process_time()
                plan = planner.plan(maps, path, robot.spec, robot.reach, w.start, w.goal)
                cpus.append(time.process_time() - c0)
                walls.append(plan.search_s)
        except StageFailure as failure:
            m = failure.metrics
            print(
                f"{world:13s} {failure.status} after {m['step_search_s'] * 1e3:.0f} ms, "
                f"{m['step_expansions']} expansions: {failure.message}"
            )
            robot.close()
            continue
        # successors scored per expansion: footholds within the reach radius of a desired foothold
        r = (
            float(np.mean(robot.reach.foot_radius))
            if cfg.planner.steps.successor_radius is None
            else float(cfg.planner.steps.successor_radius)
        )
        succ = np.mean([len(maps.scatter.within(xy, r)) for xy in plan.targets[:, :2]])
        print(
            f"{world:13s} {min(walls) * 1e3:8.1f}ms {statistics.median(walls) * 1e3:7.1f}ms "
            f"{min(cpus) * 1e3:7.1f}ms {plan.expansions:8d} {plan.n_steps:6d} {succ:8.1f} "
            f"{plan.min_stability_margin_m:7.3f} "
            f"{len(maps.scatter):8d} {path.length_m:7.2f}"
        )
        robot.close()


if __name__ == "__main__":
    main()
