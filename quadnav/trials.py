"""Moved to ``quadnav.world.poses``. Kept only until the tests that import it from here are
updated; nothing in quadnav imports it."""

from quadnav.world.poses import trial_poses

__all__ = ["trial_poses"]
