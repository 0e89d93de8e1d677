"""Robot models shared by the robot tests (built once per session: reading URDFs costs)."""

from __future__ import annotations

import pytest

from quadnav.robot.model import RobotModel


@pytest.fixture(scope="session")
def models(tmp_path_factory):
    cache: dict[str, RobotModel] = {}
    reach_dir = str(tmp_path_factory.mktemp("reach"))  # never the user's ~/.cache

    def get(name: str) -> RobotModel:
        if name not in cache:
            cache[name] = RobotModel(name, reach_cache_dir=reach_dir)
        return cache[name]

    return get
