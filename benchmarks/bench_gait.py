"""Control-loop benchmark: real-time factor (motion s / wall s) and the report's metrics per world.

    PYTHONPATH=. python benchmarks/bench_gait.py [--worlds flat obstacle fractal]
        [--plan hand|planner] [--collision pybullet] [--variants]

``--plan hand`` crawls straight (steps of 0.175 m in the order 3, 2, 4, 1) from the start
towards the goal (on the obstacle world along y = 5.2, over the edge of the low platform and
clear of the tall boxes); ``--plan planner`` uses the body and step planners of the default
config. ``--variants`` also runs the fractal world with the rotation optimiser and the
configuration-space planner each on and off, and the report's torso height (terrain under
the torso + nominal) against the height chosen from the feet. Prints one line per run and a
Markdown table;
``rtf`` is motion seconds per wall second, ``rtf_cpu`` per second of this process's CPU time
(the same on an idle machine, steadier on a shared one).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "tests" / "gait"))

from conftest import option, world_and_maps  # noqa: E402

from quadnav.app.config import build  # noqa: E402
from quadnav.collision.base import CollisionChecker  # noqa: E402
from quadnav.gait.crawl import CrawlGait  # noqa: E402
from quadnav.gait.hand_plan import straight_crawl  # noqa: E402
from quadnav.pipeline import motion_metrics  # noqa: E402
from quadnav.robot.model import RobotModel  # noqa: E402
from quadnav.robot.reach_model import reach_band  # noqa: E402
from tests.world.worlds_from_conf import GENTLE_FRACTAL  # noqa: E402

HAND_LINE = {"flat": None, "obstacle": 5.2, "fractal": None}


def footsteps(world, maps, robot, how: str):
    if how == "hand":
        x0, y0, yaw = world.start
        y = HAND_LINE.get(world.name) or y0
        length = float(np.hypot(world.goal[0] - x0, world.goal[1] - y0))
        return straight_crawl(maps.height, robot.spec.base_state, (x0, y, yaw), length)
    from quadnav.planning.body.base import BodyPlanner
    from quadnav.planning.steps.base import StepPlanner

    body = build(option("planner/body", "astar"), BodyPlanner, "planner/body")
    steps = build(option("planner/steps", "astar"), StepPlanner, "planner/steps")
    path = body.plan(maps, world.region, robot.spec.base_state, world.start, world.goal)
    return steps.plan(maps, path, robot.spec, robot.reach, world.start, world.goal)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", nargs="+", default=["flat", "obstacle", "fractal"])
    ap.add_argument("--plan", choices=["hand", "planner"], default="hand")
    ap.add_argument("--collision", default="pybullet")
    ap.add_argument("--variants", action="store_true")
    ap.add_argument("--length", type=float, default=None, help="crawl only this far (hand plans)")
    args = ap.parse_args()
    robot = RobotModel("robosimian")
    _ = robot.reach  # sampled (or read from the cache) before the clock starts
    reach_band(robot)  # ... and the gait's hip-to-wrist bands
    rows = []
    for name in args.worlds:
        pin = GENTLE_FRACTAL if name == "fractal" else {}  # the gentle terrain, as first timed
        world, maps = world_and_maps(name, resolution=0.02, **pin)
        plan = footsteps(world, maps, robot, args.plan)
        if args.length is not None and args.plan == "hand":
            x0, y0, yaw = world.start
            plan = straight_crawl(
                maps.height,
                robot.spec.base_state,
                (x0, HAND_LINE.get(name) or y0, yaw),
                args.length,
            )
        variants = [("optimise", "ompl", "reach")]
        if args.variants and name == "fractal":
            variants = [
                ("fixed", "none", "reach"),
                ("optimise", "none", "reach"),
                ("fixed", "ompl", "reach"),
                ("optimise", "ompl", "terrain"),
                ("optimise", "ompl", "reach"),
            ]
        for rotation, cspace, height in variants:
            gait = CrawlGait(torso_rotation=rotation, cspace_planner=cspace, torso_height=height)
            coll = build(
                option("collision", args.collision),
                CollisionChecker,
                "collision",
                robot=robot,
                world=world,
            )
            t0, c0 = time.perf_counter(), time.process_time()
            motion = gait.run(plan, maps, robot, coll)
            wall = time.perf_counter() - t0
            cpu = time.process_time() - c0  # this process's CPU time: robust to a busy machine
            coll.close()
            m = motion_metrics(motion, world.goal, 0.2)
            row = {
                "world": name,
                "rotation": rotation,
                "cspace": cspace,
                "height": height,
                "steps": plan.n_steps,
                "ticks": motion.n_ticks,
                "motion_s": round(motion.duration_s, 2),
                "wall_s": round(wall, 2),
                "rtf": round(motion.duration_s / wall, 1),
                "cpu_s": round(cpu, 2),
                "rtf_cpu": round(motion.duration_s / cpu, 1),
                "ms_per_tick": round(1e3 * wall / motion.n_ticks, 3),
                "ik_failures": m["ik_failures"],
                "self_collision_s": m["self_collision_s"],
                "env_collision_s": m["env_collision_s"],
                "min_margin_m": round(m["min_stability_margin_m"], 3),
                "cspace_paths": motion.extras["cspace_paths"],
                "flags": len(motion.flags),
            }
            print(row, flush=True)
            rows.append(row)
    keys = list(rows[0])
    print("\n| " + " | ".join(keys) + " |\n|" + "---|" * len(keys))
    for row in rows:
        print("| " + " | ".join(str(row[k]) for k in keys) + " |")


if __name__ == "__main__":
    main()
