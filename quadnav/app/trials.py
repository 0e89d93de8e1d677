"""Random trials (the report's "future testing"): seeded random start and goal poses.

``experiment=random_trials`` sets ``world.start`` and ``world.goal`` to
``${trial_pose:start,${seed},${world.region},${trial.margin},${trial.min_distance},
${trial.clearance}}`` (and ``goal``). ``register_resolvers()`` must run before a config is
resolved (``quadnav.app.cli`` and ``quadnav.app.config.compose`` call it). The same seed always
gives the same poses, and the start and goal of one trial come from one stream, so they
are at least ``min_distance`` apart.

Poses stand clear of the world's obstacles: the resolver builds the world generator from
its own config node (start and goal left out) and asks it for its obstacles' footprints
(``footprints()`` of the obstacle world, else the x-y bounds of ``obstacles(region)``); a
pose closer than ``clearance`` (the robot's footprint radius) to one is drawn again. An
obstacle world with ``layout=random`` places its boxes around the poses instead, so there
the poses are drawn until that layout exists.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Callable, Sequence
from functools import lru_cache

import numpy as np
from omegaconf import DictConfig, ListConfig, OmegaConf

from quadnav.errors import ConfigError

log = logging.getLogger(__name__)

RESOLVER = "trial_pose"
Footprint = tuple[float, float, float, float]  # (xmin, ymin, xmax, ymax)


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
            f"trial.margin={margin}: leaves no room inside world.region={list(region)}"
        )
    if min_distance > float(np.linalg.norm(hi - lo)):
        raise ConfigError(
            f"trial.min_distance={min_distance}: longer than the diagonal inside trial.margin"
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
        f"{list(region)}; lower trial.min_distance or trial.clearance"
    )


def world_generator(world_cfg: dict):
    """The world generator of a world config (a plain dict) built without start and goal."""
    from hydra.utils import get_class

    kwargs = {
        k: v for k, v in world_cfg.items() if not k.startswith("_") and k not in ("start", "goal")
    }
    return get_class(world_cfg["_target_"])(start=None, goal=None, **kwargs)


def obstacle_footprints(generator) -> list[Footprint]:
    """The x-y footprints of a world generator's obstacles (empty for a world with none)."""
    if hasattr(generator, "footprints"):
        return list(generator.footprints().values())
    region = getattr(generator, "region", None)
    if region is None or not hasattr(generator, "obstacles"):
        return []
    return [
        (m.bounds[0][0], m.bounds[0][1], m.bounds[1][0], m.bounds[1][1])
        for m in generator.obstacles(region).values()
    ]


@lru_cache(maxsize=256)
def _cached_poses(
    seed: int,
    region: tuple[float, ...],
    margin: float,
    min_distance: float,
    clearance: float,
    world_json: str,
) -> tuple[list[float], list[float]]:
    world_cfg = json.loads(world_json)
    footprints: list[Footprint] = []
    accept = None
    if world_cfg.get("_target_"):
        try:
            generator = world_generator(world_cfg)
        except ConfigError:
            raise
        except Exception as exc:  # a plugin world that cannot be built without poses
            log.warning("trial poses: cannot look at the world's obstacles (%s)", exc)
            generator = None
        if getattr(generator, "layout", "fixed") == "random":
            # its boxes are placed around the poses: keep poses for which a layout exists
            def accept(s, g):
                return generator.random_layout(s, g) is not None
        elif generator is not None:
            footprints = obstacle_footprints(generator)
    return trial_poses(
        seed,
        region,
        margin,
        min_distance,
        footprints=footprints,
        clearance=clearance,
        accept=accept,
    )


def _plain(value):
    return (
        OmegaConf.to_container(value, resolve=True)
        if isinstance(value, DictConfig | ListConfig)
        else value
    )


def _resolve(
    which: str, seed, region, margin=1.0, min_distance=3.0, clearance=0.0, *, _parent_=None
) -> list[float]:
    if which not in ("start", "goal"):
        raise ConfigError(f"${{{RESOLVER}:{which},...}}: the first argument must be start or goal")
    world_cfg = {}
    if isinstance(_parent_, DictConfig) and "_target_" in _parent_:
        # the world node this pose belongs to, without its poses (they are what is resolving)
        world_cfg = {k: _plain(_parent_[k]) for k in _parent_ if k not in ("start", "goal")}
    start, goal = _cached_poses(
        int(seed),
        tuple(float(v) for v in region),
        float(margin),
        float(min_distance),
        float(clearance),
        json.dumps(world_cfg, sort_keys=True),
    )
    return list(start if which == "start" else goal)


def register_resolvers() -> None:
    """Register ``${trial_pose:...}`` with OmegaConf (idempotent)."""
    if not OmegaConf.has_resolver(RESOLVER):
        OmegaConf.register_new_resolver(RESOLVER, _resolve)


try:  # the callback is only needed under Hydra; the pose maths above works without it
    from hydra.experimental.callback import Callback
except ImportError:  # pragma: no cover
    Callback = object  # type: ignore[assignment,misc]


class TrialResolvers(Callback):  # type: ignore[misc,valid-type]
    """Registers ``${trial_pose:...}`` in every process that runs a job of the sweep.

    ``on_job_start`` runs inside Hydra's ``run_job`` before the task function, in the
    launching process (basic launcher) or in the worker (joblib, submitit), so the resolver
    exists wherever the job's config is resolved.
    """

    def on_multirun_start(self, config, **kwargs) -> None:
        register_resolvers()

    def on_run_start(self, config, **kwargs) -> None:
        register_resolvers()

    def on_job_start(self, config, **kwargs) -> None:
        register_resolvers()
