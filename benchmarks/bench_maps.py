"""Time each map stage on each built-in world: height (both ray casters), gradient, cost, scatter.

Usage: ``PYTHONPATH=. python benchmarks/bench_maps.py [--resolution 0.02] [--repeat 3]``.
Prints one row per world with the best of ``--repeat`` runs of each stage (seconds) and the
whole map stage with each backend (height + gradient + cost + scatter, as the runner times
it into ``map_build_s``), and the largest difference between the two backends' height maps
(NaN if their unknown cells differ). Targets on the 2-core reference machine, for the
10 m x 6 m worlds at 0.02 m: whole map stage < 1 s, cost map < 50 ms.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np
from omegaconf import OmegaConf

from quadnav.app.config import build
from quadnav.maps.gradient import gradient_map
from quadnav.maps.pybullet_heightmap import PybulletHeightMapper
from quadnav.maps.report_cost import ReportCostModel
from quadnav.maps.scatter import build_scatter
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from quadnav.paths import CONF_DIR
from quadnav.world.world import World, WorldGenerator
from tests.world.worlds_from_conf import GENTLE_FRACTAL

WORLDS = ("flat", "obstacle", "fractal", "ramp", "step", "mesh")


def load_world(name: str, seed: int = 0) -> World:
    cfg = OmegaConf.create(
        {"seed": seed, "world": OmegaConf.load(CONF_DIR / "world" / f"{name}.yaml")}
    )
    if name == "fractal":  # the gentle terrain these timings were first taken on
        cfg.world = OmegaConf.merge(cfg.world, GENTLE_FRACTAL)
    return build(cfg.world, WorldGenerator, "world").build()


def best_of(repeat: int, fn: Callable[[], object]) -> tuple[float, object]:
    best, value = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resolution", type=float, default=0.02)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--worlds", nargs="*", default=list(WORLDS))
    args = parser.parse_args()
    cost_model = ReportCostModel()
    header = (
        f"{'world':9s} {'cells':>8s} {'world_s':>8s} {'h_trimesh':>9s} {'h_pybullet':>10s} "
        f"{'gradient':>8s} {'cost':>7s} {'scatter':>7s} {'stage_tm':>8s} {'stage_pb':>8s} "
        f"{'Mray/s_tm':>9s} {'|tm-pb|max':>10s}"
    )
    print(f"resolution {args.resolution} m, best of {args.repeat}")
    print(header)
    print("-" * len(header))
    for name in args.worlds:
        t_world, world = best_of(1, lambda name=name: load_world(name))
        t_tm, height = best_of(
            args.repeat, lambda w=world: TrimeshHeightMapper(args.resolution).build(w)
        )
        t_pb, bullet = best_of(
            args.repeat, lambda w=world: PybulletHeightMapper(args.resolution).build(w)
        )
        t_grad, gradient = best_of(args.repeat, lambda h=height: gradient_map(h))
        t_cost, cost = best_of(args.repeat, lambda h=height, g=gradient: cost_model.build(h, g))
        t_scat, _ = best_of(args.repeat, lambda h=height, c=cost: build_scatter(h, c))
        cells = height.shape[0] * height.shape[1]
        rest = t_grad + t_cost + t_scat
        same_nan = np.array_equal(np.isnan(height.data), np.isnan(bullet.data))
        diff = float(np.nanmax(np.abs(height.data - bullet.data))) if same_nan else float("nan")
        print(
            f"{name:9s} {cells:8d} {t_world:8.3f} {t_tm:9.3f} {t_pb:10.3f} "
            f"{t_grad:8.4f} {t_cost:7.4f} {t_scat:7.4f} {t_tm + rest:8.3f} {t_pb + rest:8.3f} "
            f"{cells / t_tm / 1e6:9.2f} {diff:10.1e}"
        )


if __name__ == "__main__":
    main()
