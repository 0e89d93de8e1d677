"""Worlds from their option files (``conf/world/*.yaml``), without composing the whole config."""

from __future__ import annotations

from omegaconf import OmegaConf

from quadnav.app.config import build
from quadnav.io.tables import WORLD_ORDER
from quadnav.paths import CONF_DIR
from quadnav.world.world import World, WorldGenerator

WORLD_NAMES = WORLD_ORDER  # every built-in world, in the tables' order

# The gentle fractal terrain of earlier versions (+-0.1 m, median slope ~3 deg), exactly as it
# was: for tests about something other than terrain difficulty. As world keyword arguments
# (for world_generator / make_world) and as command-line overrides (for compose).
GENTLE_FRACTAL: dict[str, object] = {
    "median_slope_deg": None,
    "amplitude": 0.1,
    "wavelength": 2.0,
    "octaves": 4,
    "pad_height": 0.0,
    "flatten_blend": 0.5,
    "region": [0.0, 0.0, 10.0, 6.0],
    "start": [1.5, 3.0, 0.0],
    "goal": [8.5, 3.0, 0.0],
}
GENTLE_FRACTAL_OVERRIDES: tuple[str, ...] = (
    "world.median_slope_deg=null",
    "world.amplitude=0.1",
    "world.wavelength=2.0",
    "world.octaves=4",
    "world.pad_height=0.0",
    "world.flatten_blend=0.5",
    "world.region=[0.0,0.0,10.0,6.0]",
    "world.start=[1.5,3.0,0.0]",
    "world.goal=[8.5,3.0,0.0]",
)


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
