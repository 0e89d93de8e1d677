"""Worlds from their option files (``conf/world/*.yaml``), without composing the whole config."""

from __future__ import annotations

from omegaconf import OmegaConf

from quadnav.config import build
from quadnav.paths import CONF_DIR
from quadnav.world.world import World, WorldGenerator

WORLD_NAMES = ("flat", "obstacle", "fractal", "ramp", "step", "mesh")


def world_generator(name: str, seed: int = 0, **overrides) -> WorldGenerator:
    """The generator of ``conf/world/<name>.yaml`` with ``world.<key>=value`` overrides."""
    cfg = OmegaConf.create(
        {"seed": seed, "world": OmegaConf.load(CONF_DIR / "world" / f"{name}.yaml")}
    )
    for key, value in overrides.items():
        OmegaConf.update(cfg, f"world.{key}", value, force_add=True)
    return build(cfg.world, WorldGenerator, "world")


def make_world(name: str, seed: int = 0, **overrides) -> World:
    return world_generator(name, seed, **overrides).build()
