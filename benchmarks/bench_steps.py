"""Step-sequence planner timings on the report's three built-in worlds (or ``--worlds``).

    PYTHONPATH=. python benchmarks/bench_steps.py [--repeat 5] [--worlds ...] [override ...]

For each world it builds the inputs of the steps stage as the pipeline does (world, height,
gradient and cost maps, scatter list, body path, robot reach), then plans the footstep
sequence ``--repeat`` times and prints the search's wall-clock time (best and median),
its CPU time (best; the wall clock on a shared machine includes other processes' turns),
expansions, steps, successors scored per expansion and the minimum support margin.
The report's planner took about 3 s per world; the target here is under 100 ms.
Extra arguments are config overrides (e.g. ``planner.steps.w_stability=0``).

``--reference`` also plans each world with ``reference_steps.PlainAStar`` (the same
objective scored one candidate at a time in plain Python, every successor judged as it is
scored; the plans must be equal, and the benchmark stops if they are not) and with
``expand_batch=1 lazy_checks=false`` (the reference's order of work, vectorised), and
prints CPU ms per expansion of each and the ratios: what the vectorised scoring buys, and
what it and the lazy checks buy together.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np

from quadnav.app.config import build, compose
from quadnav.errors import StageFailure
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.maps.scatter import foothold_spacing
from quadnav.maps.terrain import terrain_maps
from quadnav.planning.body.base import BodyPlanner
from quadnav.planning.steps.astar import AStarStepPlanner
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
    spacing = foothold_spacing(cfg.scatter.granularity, robot.spec)  # null: the robot's
    maps = terrain_maps(
        height, build(cfg.costmap, CostModel, "costmap"), spacing, cfg.scatter.max_cost
    )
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
    parser.add_argument(
        "--reference", action="store_true", help="time the plain reference beside it"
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
                c0 = time.thread_time()  # process_time sums every thread: slow here
                plan = planner.plan(maps, path, robot.spec, robot.reach, w.start, w.goal)
                cpus.append(time.thread_time() - c0)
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
        if args.reference:
            reference(cfg, w, robot, maps, path, plan, min(cpus), args.repeat)
        robot.close()


def reference(cfg, w, robot, maps, path, plan, cpu: float, repeat: int) -> None:
    """CPU ms per expansion: quadnav (as configured, and one state per expansion with
    every successor judged, as the reference does) against the plain reference; the three
    plans must be equal."""
    from benchmarks.reference_steps import PlainAStar

    params = {k: v for k, v in cfg.planner.steps.items() if k != "_target_"}
    params["max_time_s"] = 1e6  # the plain planner is slow: the expansion budget alone decides
    one = AStarStepPlanner(**{**params, "expand_batch": 1, "lazy_checks": False})
    plain = PlainAStar(**params)
    times = {}
    for name, planner in (("eager", one), ("plain", plain)):
        best, got = math.inf, None
        for _ in range(max(1, repeat // 2)):
            c0 = time.thread_time()
            got = planner.plan(maps, path, robot.spec, robot.reach, w.start, w.goal)
            best = min(best, time.thread_time() - c0)
        times[name] = (best, got)
    _, ref = times["plain"]
    _, b1 = times["eager"]
    for got in (b1, plan):
        if not (np.array_equal(ref.indices, got.indices) and math.isclose(ref.cost, got.cost)):
            raise SystemExit(f"{w.name}: the reference's plan differs from quadnav's")
    per = {k: t / max(p.expansions, 1) * 1e3 for k, (t, p) in times.items()}
    mine = cpu / max(plan.expansions, 1) * 1e3
    print(
        f"{'':13s} ms/expansion: quadnav {mine:.3f} ({plan.expansions}), eager batch 1 "
        f"{per['eager']:.3f} ({b1.expansions}), plain {per['plain']:.3f}: "
        f"{per['plain'] / mine:.1f}x the plain reference's speed per expansion "
        f"({per['plain'] / per['eager']:.1f}x at the same work)"
    )


if __name__ == "__main__":
    main()
