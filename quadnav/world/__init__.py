"""Worlds: terrain meshes and obstacles with a region, start and goal.

The built-in generators (``world`` config group): FlatWorld, ObstacleWorld, BlocksWorld,
TerracesWorld, FractalWorld, CinderBlocksWorld, RampWorld, StepWorld and MeshFileWorld, all
RegionWorldGenerator subclasses.
"""

from quadnav.world.blocks import BlocksWorld
from quadnav.world.cinder_blocks import CinderBlocksWorld
from quadnav.world.flat import FlatWorld
from quadnav.world.fractal import FractalWorld
from quadnav.world.generator import RegionWorldGenerator
from quadnav.world.mesh_file import MeshFileWorld
from quadnav.world.obstacle import ObstacleWorld
from quadnav.world.ramp import RampWorld
from quadnav.world.step import StepWorld
from quadnav.world.terraces import TerracesWorld
from quadnav.world.world import Pose2, Region, World, WorldGenerator

__all__ = [
    "BlocksWorld",
    "CinderBlocksWorld",
    "FlatWorld",
    "FractalWorld",
    "MeshFileWorld",
    "ObstacleWorld",
    "Pose2",
    "RampWorld",
    "Region",
    "RegionWorldGenerator",
    "StepWorld",
    "TerracesWorld",
    "World",
    "WorldGenerator",
]
