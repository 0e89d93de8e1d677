"""Random start and goal poses drawn from a seed (the report's "future testing").

``RandomPoses`` is a world's ``random_poses`` option (``experiment=random_trials`` sets it,
and ``experiment=terrain_suite`` on the flat world): start and goal ``[x, y, yaw]`` at least
``margin`` inside the region, ``min_distance`` apart, each at least ``clearance`` from every
obstacle footprint (the robot's footprint radius), any heading. The draw is a plain,
seeded step of the world stage: the same seed, region and obstacles give the same poses,
and start and goal come from one stream.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from quadnav.errors import ConfigError
from quadnav.validate import number

Footprint = tuple[float, float, float, float]  # (xmin, ymin, xmax, ymax)


@dataclass(frozen=True)
class RandomPoses:
    margin: float = 1.0  # poses at least this far inside the region (metres)
    min_distance: float = 3.0  # start and goal at least this far apart (metres)
    clearance: float = 1.0  # ... and this far from every obstacle footprint (metres)
    tries: int = 1000

    @classmethod
    def from_mapping(cls, node: Mapping[str, Any], key: str = "world.random_poses") -> RandomPoses:
        unknown = set(node) - {"margin", "min_distance", "clearance", "tries"}
        if unknown:
            raise ConfigError(
                f"{key}: unknown keys {sorted(unknown)} (it takes margin, min_distance, clearance)"
            )
        values = {
            k: number(node[k], f"{key}.{k}", ge=0.0, unit="metres")
            for k in ("margin", "min_distance", "clearance")
            if k in node
        }
        return cls(**values, tries=int(node.get("tries", 1000)))

    def draw(
        self,
        seed: int,
        region: Sequence[float],
        footprints: Sequence[Footprint] = (),
        accept: Callable[[list[float], list[float]], bool] | None = None,
    ) -> tuple[list[float], list[float]]:
        return trial_poses(
            seed,
            region,
            self.margin,
            self.min_distance,
            self.tries,
            footprints=footprints,
            clearance=self.clearance,
            accept=accept,
        )


def clearance_to(xy: np.ndarray, footprints: Sequence[Footprint]) -> float:
    """Distance from point ``xy`` to the nearest footprint (inf with none; 0 inside one)."""
    if not len(footprints):
        return float("inf")
    f = np.asarray(footprints, dtype=float)
    dx = np.maximum.reduce([f[:, 0] - xy[0], np.zeros(len(f)), xy[0] - f[:, 2]])
    dy = np.maximum.reduce([f[:, 1] - xy[1], np.zeros(len(f)), xy[1] - f[:, 3]])
    return float(np.min(np.hypot(dx, dy)))


def trial_poses(
    seed: int,
    region: Sequence[float],
    margin: float = 1.0,
    min_distance: float = 3.0,
    tries: int = 1000,
    footprints: Sequence[Footprint] = (),
    clearance: float = 0.0,
    accept: Callable[[list[float], list[float]], bool] | None = None,
) -> tuple[list[float], list[float]]:
    """Start and goal ``[x, y, yaw]``: ``margin`` inside ``region``, ``min_distance`` apart,
    each at least ``clearance`` from every obstacle footprint, and ``accept(start, goal)``.

    Raises ConfigError when ``tries`` draws find none.
    """
    xmin, ymin, xmax, ymax = (float(v) for v in region)
    lo, hi = np.array([xmin + margin, ymin + margin]), np.array([xmax - margin, ymax - margin])
    if np.any(hi <= lo):
        raise ConfigError(
            f"world.random_poses.margin={margin}: leaves no room inside world.region={list(region)}"
        )
    if min_distance > float(np.linalg.norm(hi - lo)):
        raise ConfigError(
            f"world.random_poses.min_distance={min_distance}: longer than the diagonal "
            "inside the margin"
        )
    rng = np.random.default_rng(int(seed))
    for _ in range(tries):
        start, goal = rng.uniform(lo, hi), rng.uniform(lo, hi)
        yaw = rng.uniform(-np.pi, np.pi, size=2)
        if np.linalg.norm(goal - start) < min_distance:
            continue
        if min(clearance_to(start, footprints), clearance_to(goal, footprints)) < clearance:
            continue
        s = [float(start[0]), float(start[1]), float(yaw[0])]
        g = [float(goal[0]), float(goal[1]), float(yaw[1])]
        if accept is None or accept(s, g):
            return s, g
    raise ConfigError(
        f"random trial poses (seed {seed}): no start and goal {min_distance} m apart and "
        f"{clearance} m clear of the obstacles in {tries} draws inside world.region="
        f"{list(region)}; lower world.random_poses.min_distance or .clearance"
    )
