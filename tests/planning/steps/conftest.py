"""Fixtures of the step-planner tests (the builders live in step_fixtures.py)."""

from __future__ import annotations

import pytest
from step_fixtures import make_reach, make_robot

from quadnav.robot.spec import Reach, RobotSpec


@pytest.fixture
def robot() -> RobotSpec:
    return make_robot()


@pytest.fixture
def reach() -> Reach:
    return make_reach()
