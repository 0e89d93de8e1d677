"""Worlds: terrain meshes and obstacles with a region, start and goal."""

from quadnav.world.world import Pose2, Region, World, WorldGenerator

__all__ = ["Pose2", "Region", "World", "WorldGenerator"]
