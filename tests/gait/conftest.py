"""Fixtures for the gait tests: the robosimian model and small worlds' terrain maps."""

from __future__ import annotations

import pytest

from tests.gait.gait_worlds import world_and_maps


@pytest.fixture(scope="session")
def robot():
    from quadnav.robot.model import RobotModel

    model = RobotModel("robosimian")
    yield model
    model.close()


@pytest.fixture(scope="session")
def flat():
    return world_and_maps("flat")


@pytest.fixture(scope="session")
def obstacle():
    return world_and_maps("obstacle")
