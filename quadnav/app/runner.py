"""One composed config in, one run directory out: the stages built, then quadnav.pipeline.

``run(cfg, out_dir)`` is what the ``quadnav`` command calls for each job. It skips a run
directory that already holds a finished run (so a re-started sweep only runs what is
missing), builds every stage from the config (a typo fails here, before any work), and
hands plain values to ``quadnav.pipeline.run``.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from quadnav import pipeline
from quadnav.app.config import build
from quadnav.app.rows import base_row, overrides_of
from quadnav.collision.base import CollisionChecker
from quadnav.errors import ConfigError, QuadnavError
from quadnav.gait.base import Gait
from quadnav.io.results import empty_row, is_complete, read_result, write_result
from quadnav.io.stage_cache import StageCache, content_key
from quadnav.io.trace_options import TraceOptions
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.planning.body.base import BodyPlanner
from quadnav.planning.steps.base import StepPlanner
from quadnav.robot.model import RobotModel
from quadnav.sim.base import Simulator
from quadnav.world.world import WorldGenerator

log = logging.getLogger(__name__)


def build_components(cfg: DictConfig) -> pipeline.Components:
    """Every stage of ``cfg``, built (the robot and collision backend as factories)."""
    parts = pipeline.Components(
        world=build(cfg.world, WorldGenerator, "world"),
        heightmap=build(cfg.heightmap, HeightMapper, "heightmap"),
        costmap=build(cfg.costmap, CostModel, "costmap"),
        body=build(cfg.planner.body, BodyPlanner, "planner/body"),
        steps=build(cfg.planner.steps, StepPlanner, "planner/steps"),
        gait=build(cfg.gait, Gait, "gait"),
        sim=build(cfg.sim, Simulator, "sim"),
        robot=lambda: build(cfg.robot, RobotModel, "robot"),
        collision=lambda robot, world: build(
            cfg.collision, CollisionChecker, "collision", robot=robot, world=world
        ),
    )
    region = getattr(parts.world, "region", None)
    if region is not None:  # a map too large to allocate is refused now, not after the world
        parts.heightmap.check_region(region)
    return parts


def settings_of(cfg: DictConfig) -> pipeline.RunSettings:
    """The run's top-level settings as plain values (ConfigError names a bad one)."""
    scatter = cfg.get("scatter") or {}
    trace = cfg.get("trace")
    return pipeline.RunSettings(
        seed=int(cfg.seed),
        goal_tolerance_m=cfg.goal_tolerance_m,
        stop_after=cfg.get("stop_after"),
        scatter_granularity=scatter.get("granularity"),  # null: the robot's spacing
        scatter_max_cost=scatter.get("max_cost", 0.9),
        trace=TraceOptions.from_mapping(None if trace is None else dict(trace)),
        save_motion=bool(cfg.get("save_motion", False)),
        config_text=config_yaml(cfg),
        cache=stage_cache(cfg.get("cache")),
        cache_keys=cache_keys(cfg),
    )


def stage_cache(value: Any) -> StageCache | None:
    """The top-level ``cache`` key: a folder, or ``off`` (also false or null)."""
    if value in (None, False, "off", "none", "null"):
        return None
    if not isinstance(value, str) or not value.strip():
        raise ConfigError(f"cache={value!r}: must be a folder or off")
    return StageCache(value)


def cache_keys(cfg: DictConfig) -> dict[str, str]:
    """The content keys of the cached stages: what made the maps, and the body path."""

    def plain(key: str) -> Any:
        node = OmegaConf.select(cfg, key)
        return OmegaConf.to_container(node, resolve=True) if node is not None else None

    maps = content_key(
        "maps",
        {k: plain(k) for k in ("world", "heightmap", "costmap", "scatter")} | {"seed": cfg.seed},
    )
    body = content_key(
        "body", {"maps": maps, "planner": plain("planner.body"), "robot": plain("robot")}
    )
    return {"maps": maps, "body": body}


def config_yaml(cfg: DictConfig) -> str:
    """The composed config as YAML (without Hydra's own node), resolved where it can be."""
    job = OmegaConf.masked_copy(cfg, [k for k in cfg if k != "hydra"])
    try:
        return OmegaConf.to_yaml(job, resolve=True)
    except Exception:  # an interpolation only Hydra's runtime can resolve
        return OmegaConf.to_yaml(job, resolve=False)


def run(
    cfg: DictConfig,
    out_dir: str | Path,
    skip_complete: bool = True,
    state: pipeline.RunState | None = None,
) -> dict[str, Any]:
    """Run the whole pipeline for ``cfg`` into ``out_dir``; return the result row.

    A finished run directory (complete ``result.json``) is returned as is when
    ``skip_complete``. Config and input errors are written to the row and re-raised.
    """
    out_dir = Path(out_dir)
    if skip_complete and is_complete(out_dir):
        done = read_result(out_dir / "result.json")
        if sorted(done.get("overrides") or []) != sorted(overrides_of(cfg)):
            raise ConfigError(
                f"the run directory {out_dir} already holds a finished run with other overrides "
                f"({' '.join(done.get('overrides') or []) or 'none'}); choose another directory"
            )
        log.info("%s: complete result.json found, skipping", out_dir)
        return done | {"skipped": True}
    row = base_row(cfg)
    try:
        parts, settings = build_components(cfg), settings_of(cfg)
    except QuadnavError as exc:  # before any work: the row says so, the caller prints it
        failed = {**empty_row(), **row, "status": "error", "success": False}
        failed.update(failure_reasons=[], failed_stage="config", message=str(exc))
        write_result(out_dir, failed, complete=False)
        raise
    return pipeline.run(parts, settings, out_dir, row, state)
