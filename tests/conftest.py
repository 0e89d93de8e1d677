"""Shared fixtures: composing quadnav's config with outputs under tmp_path."""

from __future__ import annotations

import pytest
from hydra.core.global_hydra import GlobalHydra

from quadnav.config import compose


@pytest.fixture
def cfg_factory(tmp_path):
    """``cfg_factory(*overrides)`` composes the config (Hydra state cleared after the test)."""

    def make(*overrides: str):
        return compose([*overrides, f"hydra.run.dir={tmp_path / 'run'}"])

    yield make
    GlobalHydra.instance().clear()
