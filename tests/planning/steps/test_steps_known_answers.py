"""Known answers of the step search's small parts that no plan pins (issue 19's survivors
of planning/steps/): the goal metric's yaw wrap, the desired foothold's terrain height on
the map's first row, the path track's batch projection and its rate's shape check."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from quadnav.errors import InputError
from quadnav.maps.grid_map import GridMap
from quadnav.planning.steps.heuristic import StepHeuristic
from quadnav.planning.steps.path_track import PathTrack
from quadnav.planning.steps.successors import _height_at


def test_the_goal_metric_wraps_the_yaw_difference_to_plus_minus_pi():
    """3.0 rad against -3.0 rad is 2 pi - 6 = 0.283 rad apart, not 6 (the long way round)."""
    h = StepHeuristic.__new__(StepHeuristic)  # goal_error reads only the weights and goal
    h.c = SimpleNamespace(h_wx=1.0, h_wy=1.0, h_wyaw=1.0)
    h.goal = (1.0, 2.0, -3.0)
    assert h.goal_error(1.0, 2.0, 3.0) == pytest.approx(2.0 * math.pi - 6.0, abs=1e-12)
    assert h.goal_error(4.0, 6.0, -3.0) == pytest.approx(5.0, abs=1e-12)  # 3-4-5
    h.goal = (0.0, 0.0, 0.0)
    assert h.goal_error(0.0, 0.0, 2.5 * math.pi) == pytest.approx(0.5 * math.pi, abs=1e-12)


def test_the_height_under_a_desired_foothold_on_every_edge_row_and_column():
    data = np.arange(12, dtype=np.float64).reshape(3, 4)  # row iy, column ix: 4 iy + ix
    height = GridMap(data, (10.0, 20.0), 0.5, "height")
    for iy in range(3):
        for ix in range(4):
            x, y = 10.0 + 0.5 * ix, 20.0 + 0.5 * iy
            assert _height_at(height, x + 0.2, y - 0.2) == 4 * iy + ix
    assert math.isnan(_height_at(height, 9.7, 20.0))  # off the map: NaN
    assert math.isnan(_height_at(height, 10.0, 21.3))


def test_the_path_track_projects_two_points_as_a_batch_and_one_as_a_number():
    track = PathTrack(np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 0.0]]))
    two = track.project(np.array([[1.0, 0.5], [3.0, -0.5]]))  # (2, 2): two points
    assert np.shape(two) == (2,) and two == pytest.approx([1.0, 3.0], abs=0.01)
    one = track.project(np.array([2.0, 0.4]))  # (2,): one point
    assert isinstance(one, float) and one == pytest.approx(2.0, abs=0.01)


def test_a_rate_of_the_wrong_shape_is_refused_by_name():
    track = PathTrack(np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]))
    with pytest.raises(
        InputError, match=r"rate must have one value per path vertex \(3,\), got \(2,\)"
    ):
        track.mean_rate_to_go(np.ones(2))
    np.testing.assert_allclose(track.mean_rate_to_go(np.full(3, 0.5))[:3], 0.5)
