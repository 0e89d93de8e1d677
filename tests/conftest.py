"""Shared fixtures: composing quadnav's config with outputs under tmp_path."""

from __future__ import annotations

import pytest
from hydra.core.global_hydra import GlobalHydra

from quadnav.app.config import compose
from quadnav.robot.model import RobotModel


@pytest.fixture
def cfg_factory(tmp_path):
    """``cfg_factory(*overrides)`` composes the config (Hydra state cleared after the test)."""

    def make(*overrides: str):
        # a stage cache of the test's own, so no test reuses another's (or the user's) maps
        isolated = [f"hydra.run.dir={tmp_path / 'run'}", f"cache={tmp_path / 'stage_cache'}"]
        return compose([*isolated, *overrides])

    yield make
    GlobalHydra.instance().clear()


# Robot models shared by the robot and collision tests, built once per session (reading
# URDFs and sampling the reach costs seconds).
@pytest.fixture(scope="session")
def models(tmp_path_factory):
    cache: dict[str, RobotModel] = {}
    reach_dir = str(tmp_path_factory.mktemp("reach"))  # never the user's ~/.cache

    def get(name: str) -> RobotModel:
        if name not in cache:
            cache[name] = RobotModel(name, reach_cache_dir=reach_dir)
        return cache[name]

    return get
