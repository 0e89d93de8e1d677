"""Worlds and their maps for the gait tests, built from the option files (no planners).

A module of its own, not the conftest: conftest modules are not importable by name (two
folders' conftest.py files clash), so tests import these from here.
"""

from __future__ import annotations

import numpy as np
from omegaconf import DictConfig, OmegaConf

from quadnav.app.config import build
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.maps.terrain import terrain_maps
from quadnav.paths import CONF_DIR
from quadnav.world.world import WorldGenerator


def option(group: str, name: str, **changes) -> DictConfig:
    """One option file of a config group, with ``seed`` resolved and ``changes`` applied.

    Read directly (not composed), so the gait's tests need only the groups it uses.
    """
    cfg = OmegaConf.load(CONF_DIR / group / f"{name}.yaml")
    cfg = OmegaConf.merge(OmegaConf.create({"seed": 0}), {"opt": cfg}, {"opt": changes})
    return cfg.opt


def world_and_maps(world: str, resolution: float = 0.05, **changes):
    """Build a world and its four maps from the option files (no planners involved)."""
    built = build(option("world", world, **changes), WorldGenerator, "world").build()
    mapper = build(option("heightmap", "trimesh", resolution=resolution), HeightMapper, "heightmap")
    height = mapper.build(built, np.random.default_rng(0))
    cost_model = build(option("costmap", "report"), CostModel, "costmap")
    return built, terrain_maps(height, cost_model, granularity=0.1, max_cost=0.9)
