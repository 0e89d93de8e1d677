"""Moved to ``quadnav.app.trials``. Kept only until the tests that import it from here are
updated; nothing in quadnav imports it."""

from quadnav.app.trials import trial_poses

__all__ = ["trial_poses"]
