"""Fixtures of the body-planner tests (the maps themselves are built in body_worlds.py)."""

from body_worlds import flat_maps, obstacle_maps, walled_maps  # noqa: F401
