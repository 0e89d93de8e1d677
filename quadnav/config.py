"""Moved to ``quadnav.app.config`` (the Hydra edge). Kept only until the tests and
benchmarks that import it from here are updated; nothing in quadnav imports it."""

from quadnav.app.config import build, compose

__all__ = ["build", "compose"]
