"""The blocks world: low blocks of the report's sizes, so dense that every route steps on them."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import ndimage

from quadnav.errors import ConfigError
from quadnav.maps.grid_map import GridMap
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from quadnav.world.blocks import Block, BlocksWorld
from tests.world.worlds_from_conf import make_world, world_generator

FOOT_RADIUS = 0.05  # robosimian


def floor_joins(height: GridMap, start, goal, radius: float = FOOT_RADIUS) -> bool:
    """Whether a foot-sized disc can slide from start to goal on bare floor (z = 0): the floor
    cells eroded by a disc of ``radius`` (the blocks dilated by it), flood filled from start."""
    floor = np.abs(height.data) < 1e-6
    k = int(np.ceil(radius / height.resolution))
    yy, xx = np.mgrid[-k : k + 1, -k : k + 1]
    disc = (xx**2 + yy**2) * height.resolution**2 <= radius**2
    free = ndimage.binary_erosion(floor, disc, border_value=1)
    labels, _ = ndimage.label(free)
    sx, sy = height.world_to_cell(start[0], start[1])
    gx, gy = height.world_to_cell(goal[0], goal[1])
    return bool(labels[sy, sx] != 0 and labels[sy, sx] == labels[gy, gx])


def test_default_layout_counts_and_sizes():
    gen = world_generator("blocks")
    assert isinstance(gen, BlocksWorld)
    world = gen.build()
    blocks = gen.blocks()
    # density 6 per m^2 of the region grown by 0.2 m on each side: 6 * 10.4 * 4.4
    assert gen.count == len(blocks) == len(world.obstacles) == 275
    sizes = np.array([(b.length, b.width, b.height) for b in blocks])
    assert np.all((sizes[:, 0] >= 0.1) & (sizes[:, 0] <= 0.9))
    assert np.all((sizes[:, 1] >= 0.1) & (sizes[:, 1] <= 0.35))
    assert np.all((sizes[:, 2] >= 0.10) & (sizes[:, 2] <= 0.25))
    yaws = np.array([b.yaw for b in blocks])
    assert yaws.min() < -2.5 and yaws.max() > 2.5  # any yaw
    assert np.hypot(world.goal[0] - world.start[0], world.goal[1] - world.start[1]) >= 7.0
    for b, mesh in zip(blocks, world.obstacles.values(), strict=True):
        # a solid box: the collision backends take a watertight convex mesh as a solid
        assert mesh.is_watertight and mesh.is_convex
        assert mesh.volume == pytest.approx(b.length * b.width * b.height)
        assert mesh.bounds[0, 2] == 0.0 and mesh.bounds[1, 2] == pytest.approx(b.height)


def test_heights_are_the_block_tops_and_the_pads_are_bare_floor():
    gen = world_generator("blocks", seed=3)
    world = gen.build()
    height = TrimeshHeightMapper(0.02).build(world)
    assert np.nanmin(height.data) == 0.0
    assert np.nanmax(height.data) == pytest.approx(max(b.height for b in gen.blocks()), abs=1e-9)
    # every map cell is the floor or the top of a block over it
    tops = {round(b.height, 9) for b in gen.blocks()} | {0.0}
    assert set(np.round(height.data.ravel(), 9)) <= tops
    gx, gy = height.mesh_xy()
    for x, y, _ in (world.start, world.goal):
        pad = np.hypot(gx - x, gy - y) <= gen.pose_clearance - 0.02
        assert pad.sum() > 3000 and np.all(height.data[pad] == 0.0)


@pytest.mark.parametrize("seed", range(8))
def test_every_route_must_step_over_or_onto_blocks(seed):
    world = make_world("blocks", seed=seed)
    height = TrimeshHeightMapper(0.02).build(world)
    assert not floor_joins(height, world.start, world.goal)


def test_a_sparse_floor_can_be_crossed_on_bare_floor():
    """The flood fill finds a way when there is one: at density 1 there always is."""
    world = make_world("blocks", seed=0, density=1.0)
    assert len(world.obstacles) == round(1.0 * 10.4 * 4.4)
    assert floor_joins(TrimeshHeightMapper(0.02).build(world), world.start, world.goal)


def test_layout_is_seeded():
    a = [b for b in world_generator("blocks", seed=5).blocks()]
    b = [b for b in world_generator("blocks", seed=5).blocks()]
    c = [b for b in world_generator("blocks", seed=6).blocks()]
    assert a == b and a != c


def test_block_footprint_is_its_rotated_rectangle():
    block = Block(1.0, 2.0, np.pi / 2, 0.8, 0.2, 0.15)
    corners = block.corners()
    assert np.allclose(sorted(corners[:, 0]), [0.9, 0.9, 1.1, 1.1])
    assert np.allclose(sorted(corners[:, 1]), [1.6, 1.6, 2.4, 2.4])
    assert block.mesh().volume == pytest.approx(0.8 * 0.2 * 0.15)


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        ({"density": -1.0}, r"world\.density=-1"),
        ({"density": 201.0}, r"world\.density=201\.0: must be in \[0, 200\]"),
        ({"height": [0.3, 0.1]}, r"world\.height=\[0\.3, 0\.1\]"),
        ({"length": [0.1]}, r"world\.length"),
        ({"width": [0.0, 0.2]}, r"world\.width"),
        ({"pose_clearance": -0.5}, r"world\.pose_clearance"),
        ({"pose_clearance": 9.0}, r"world\.pose_clearance=9\.0: leaves no room"),
    ],
)
def test_bad_blocks_parameters_name_the_key(overrides, key):
    with pytest.raises(ConfigError, match=key):
        make_world("blocks", **overrides)


def test_a_course_scaled_to_a_small_robot_is_dense_and_low():
    """robosimian's course at go1's scale (0.44: every length times it, the density over
    its square, 31 per m^2, above the old bound of 20): the density times the region grown
    by 0.2 m each way (blocks spill past its sides), and blocks at most 0.11 m high."""
    s = 0.44
    small = world_generator(
        "blocks",
        region=[0.0, 0.0, 10.0 * s, 4.0 * s],
        start=[1.5 * s, 2.0 * s, 0.0],
        goal=[8.5 * s, 2.0 * s, 0.0],
        density=6.0 / s**2,
        height=[0.10 * s, 0.25 * s],
        length=[0.1 * s, 0.9 * s],
        width=[0.1 * s, 0.35 * s],
        pose_clearance=1.2 * s,
    )
    assert small.count == round(6.0 / s**2 * (10.0 * s + 0.4) * (4.0 * s + 0.4)) == 321
    assert max(b.height for b in small.blocks()) <= 0.25 * s


def test_block_sides_stay_off_the_cell_lattices_and_both_ray_casters_agree():
    from quadnav.maps.pybullet_heightmap import PybulletHeightMapper
    from quadnav.world.primitives import LATTICE_CLEARANCE, lattice_clearance

    gen = world_generator("blocks", seed=1)
    corners = np.array([b.corners() for b in gen.blocks()])
    assert lattice_clearance(corners).min() >= LATTICE_CLEARANCE
    world = gen.build()
    for res in (0.02, 0.025):
        embree = TrimeshHeightMapper(res).build(world)
        bullet = PybulletHeightMapper(res).build(world)
        assert np.abs(embree.data - bullet.data).max() < 1e-9


def test_lattice_clearance_is_the_distance_to_the_nearest_cell_centre():
    from quadnav.world.primitives import lattice_clearance

    # a rectangle with sides at x = 0.0137, 0.2137 and y = 0.0021, 0.0903: the nearest 1 cm
    # lattice point is 0.3 mm from y = 0.0903 (0.09); on the 2.5 cm one 2.1 mm from y = 0.0021
    square = np.array([[0.0137, 0.0021], [0.2137, 0.0021], [0.2137, 0.0903], [0.0137, 0.0903]])
    assert lattice_clearance(square[None], spacings=(0.01,))[0] == pytest.approx(0.0003)
    assert lattice_clearance(square[None], spacings=(0.025,))[0] == pytest.approx(0.0021)
