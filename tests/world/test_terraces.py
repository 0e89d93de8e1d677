"""The terraces world: steps of the listed heights up and down, a few blocks on the terraces."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.errors import ConfigError
from quadnav.maps.pybullet_heightmap import PybulletHeightMapper
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from quadnav.world.terraces import TerracesWorld
from tests.world.worlds_from_conf import make_world, world_generator


def test_default_terraces_rise_and_fall_by_the_listed_steps():
    gen = world_generator("terraces")
    assert isinstance(gen, TerracesWorld)
    world = gen.build()
    assert gen.levels() == pytest.approx((0.15, 0.40, 0.75, 0.40, 0.15))
    edges = gen.edges(world.region)
    assert edges == pytest.approx((3.0037, 4.0037, 5.0037, 6.0037, 7.0037, 8.0037))
    assert world.start[0] < edges[0] - 1.2 and world.goal[0] > edges[-1] + 1.2
    assert np.hypot(world.goal[0] - world.start[0], world.goal[1] - world.start[1]) >= 7.0
    # 5 terraces spanning the width, 2 blocks on each
    terraces = [k for k in world.obstacles if k.startswith("terrace_")]
    blocks = [k for k in world.obstacles if k.startswith("block_")]
    assert len(terraces) == 5 and len(blocks) == len(gen.blocks()) == 10
    for key in terraces:
        (_, y0, _), (_, y1, _) = world.obstacles[key].bounds
        assert y0 < world.region[1] and y1 > world.region[3]


def test_height_map_is_the_terrace_profile_plus_the_blocks():
    gen = world_generator("terraces", seed=4)
    world = gen.build()
    height = TrimeshHeightMapper(0.02).build(world)
    gx, gy = height.mesh_xy()
    profile = np.vectorize(lambda x: gen.level_at(x, world.region))(gx)
    on_block = height.data > profile + 1e-9
    # everywhere the terrace's level or a block's top above it (never lower)
    assert np.all(height.data >= profile - 1e-12)
    tops = {round(b.z0 + b.height, 9) for b in gen.blocks()}
    assert set(np.round(height.data[on_block], 9)) <= tops
    # each step's rise, measured off the blocks along the middle of each tread
    edges = gen.edges(world.region)
    for i, level in enumerate(gen.levels()):
        cells = (gx > edges[i] + 0.02) & (gx < edges[i + 1] - 0.02) & ~on_block
        assert cells.sum() > 1000 and np.allclose(height.data[cells], level)
    # the floor before and after is flat and bare: the start and goal pads
    for x, y, _ in (world.start, world.goal):
        pad = np.hypot(gx - x, gy - y) <= 1.2
        assert np.all(height.data[pad] == 0.0)


def test_blocks_lie_wholly_on_their_terrace():
    gen = world_generator("terraces", seed=2)
    world = gen.build()
    edges = gen.edges(world.region)
    for b in gen.blocks():
        i = gen.levels().index(b.z0) if b.z0 in gen.levels() else -1
        assert i >= 0
        corners = b.corners()
        terrace = int(np.searchsorted(edges, b.x)) - 1
        assert gen.levels()[terrace] == b.z0
        assert edges[terrace] + 0.1 <= corners[:, 0].min()
        assert corners[:, 0].max() <= edges[terrace + 1] - 0.1
        assert 0.10 <= b.height <= 0.15


def test_both_ray_casters_agree():
    world = make_world("terraces", seed=1)
    for res in (0.02, 0.025):
        a = TrimeshHeightMapper(res).build(world)
        b = PybulletHeightMapper(res).build(world)
        assert np.abs(a.data - b.data).max() < 1e-9


def test_step_heights_and_tread_are_parameters():
    gen = world_generator("terraces", step_heights=[0.1, 0.4], tread=1.5, blocks_per_terrace=0)
    world = gen.build()
    assert gen.levels() == pytest.approx((0.1, 0.5, 0.1))
    assert list(world.obstacles) == ["terrace_1", "terrace_2", "terrace_3"]
    assert world.obstacles["terrace_2"].bounds[1, 2] == pytest.approx(0.5)
    x0, x1 = world.obstacles["terrace_2"].bounds[:, 0]
    assert x1 - x0 == pytest.approx(1.5)


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"step_heights": [0.5]}, r"world\.step_heights=\[0\.5\]: .*each in \[0\.10, 0\.40\] m"),
        ({"step_heights": [0.05, 0.2]}, r"world\.step_heights"),
        ({"step_heights": []}, r"world\.step_heights=\[\]"),
        ({"step_heights": 0.2}, r"world\.step_heights=0\.2"),
        ({"tread": 0.1}, r"world\.tread=0\.1"),
        ({"tread": 3.0}, r"world\.first_edge=3\.0, world\.tread=3\.0: .*outside"),
        ({"blocks_per_terrace": -1}, r"world\.blocks_per_terrace=-1"),
        ({"block_height": [0.2, 0.1]}, r"world\.block_height"),
    ],
)
def test_bad_terraces_parameters_name_the_key(overrides, message):
    with pytest.raises(ConfigError, match=message):
        make_world("terraces", **overrides)
