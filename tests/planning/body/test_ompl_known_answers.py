"""Known answers of the OMPL body planner's parts: its keys' messages, the state-cost
objective, the interpolation, a path that jumps a wall the motion checks missed, the seed
(issue 19's ompl_planner survivors)."""

from __future__ import annotations

import re

import numpy as np
import pytest
from body_worlds import BASE, GOAL, REGION, START, field, make_maps

from quadnav.errors import ConfigError, StageFailure
from quadnav.planning.body.base import BODY_REJECTIONS
from quadnav.planning.body.ompl_planner import (
    OmplBodyPlanner,
    OmplBodyPlannerConfig,
    _interpolated,
)


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("simplify_time_s", -1.0, "must be a finite number >= 0 (seconds)"),
        ("reference_step_m", 0.0, "must be a finite number > 0 (metres)"),
        ("planner", "FMTx", "must be one of RRTConnect, RRTstar, PRMstar, BITstar"),
        ("objective", "time", "must be one of state_cost, path_length"),
        ("seed", "abc", "must be an integer"),
    ],
)
def test_a_bad_ompl_key_states_what_it_must_be(key, value, message):
    pattern = "^" + re.escape(f"planner.body.{key}={value}: {message}") + "$"
    with pytest.raises(ConfigError, match=pattern):
        OmplBodyPlannerConfig(**{key: value})


def _wall_maps(floor_cost=0.3):
    """A floor of ``floor_cost`` with a 0.4 m band of cost 1 across the whole world at
    x = 5: no torso state can stand with a foot on it, and nothing goes round it."""
    x, _ = field()
    cost = np.where(np.abs(x - 5.0) < 0.2, 1.0, floor_cost)
    return make_maps(np.zeros_like(x), cost, REGION, 0.05)


def _space():
    from ompl import base as ob

    space = ob.SE2StateSpace()
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(10.0)
    space.setBounds(bounds)
    return ob, space, ob.SpaceInformation(space)


def _state(space, x, y, yaw):
    s = space.allocState()
    s.setX(x)
    s.setY(y)
    s.setYaw(yaw)
    return s


def test_the_state_cost_objective_is_the_foot_cost_per_reference_step_plus_the_step():
    """w_g / reference_step_m per unit of foot cost, plus w_g * step_weight, per metre
    (OMPL integrates it along the motion, interpolated); inf on an untraversable state."""
    ob, space, si = _space()
    planner = OmplBodyPlanner(w_g=2.0, step_weight=0.5, reference_step_m=0.2)
    trav = planner.cfg.traversability(_wall_maps(), BASE)
    objective = planner._objective(ob, si, trav)
    assert objective.isMotionCostInterpolationEnabled()
    assert trav.cost_one(2.0, 3.0, 0.3) == pytest.approx(4 * 0.3, abs=1e-12)
    cost = objective.stateCost(_state(space, 2.0, 3.0, 0.3)).value()
    assert cost == pytest.approx(2.0 / 0.2 * 1.2 + 2.0 * 0.5, rel=1e-12)
    assert objective.stateCost(_state(space, 5.6, 3.0, 0.0)).value() == float("inf")
    lengths = OmplBodyPlanner(objective="path_length")._objective(ob, si, trav)
    assert isinstance(lengths, ob.PathLengthOptimizationObjective)


def test_interpolation_cuts_each_segment_into_pieces_of_at_most_a_step():
    from ompl import geometric as og

    _, space, si = _space()
    path = og.PathGeometric(si)
    for pose in [(0.0, 0.0, 0.0), (0.05, 0.0, 0.1), (0.3, 0.0, 0.1)]:
        path.append(_state(space, *pose))
    poses = _interpolated(path, 0.1)
    # 0.05 m: one piece; 0.25 m: three of 0.0833 m
    np.testing.assert_allclose(poses[:, 0], [0.0, 0.05, 0.05 + 0.25 / 3, 0.05 + 0.5 / 3, 0.3])
    np.testing.assert_allclose(poses[:, 2], [0.0, 0.1, 0.1, 0.1, 0.1])


def test_a_path_that_jumps_a_wall_the_motion_checks_missed_is_no_body_path():
    """Motions checked every 1 m step over the 0.4 m band; the path, interpolated every
    0.1 m, lands on it: no_body_path, its refused states counted (under cost) with the
    checker's."""
    planner = OmplBodyPlanner(seed=1, check_resolution_m=1.0)
    message = (
        "^"
        + re.escape("OMPL's interpolated path has an untraversable state; lower check_resolution_m")
        + "$"
    )
    with pytest.raises(StageFailure, match=message) as info:
        planner.plan(_wall_maps(0.0), REGION, BASE, START, GOAL)
    metrics = info.value.metrics
    assert info.value.status == "no_body_path"
    assert metrics["hl_expansions"] > 0
    assert 0.0 <= metrics["hl_search_s"] < 60.0
    assert set(metrics["body_rejections"]) == set(BODY_REJECTIONS)
    # each pair of feet crosses the band, whose core (0.4 m less a 0.1 m foot slack each
    # side) is 0.2 m wide: at least two 0.1 m steps refused per pair
    assert metrics["body_rejections"]["cost"] >= 4


def test_different_seeds_sample_differently(obstacle_maps):
    a = OmplBodyPlanner(seed=5).plan(obstacle_maps, REGION, BASE, START, GOAL)
    b = OmplBodyPlanner(seed=7).plan(obstacle_maps, REGION, BASE, START, GOAL)
    assert not np.array_equal(a.poses, b.poses)


def test_prmstar_with_the_python_state_cost_is_refused_before_it_can_hang():
    """OMPL's PRM* checks for a solution in a second thread; with the state-cost objective
    (Python) that thread waits for the GIL that solve() holds while it joins it: a run that
    hung at 0 % CPU. The combination is a config error that says what to use instead."""
    with pytest.raises(
        ConfigError, match=r"planner.body.planner=PRMstar with objective=state_cost"
    ):
        OmplBodyPlannerConfig(planner="PRMstar")
    with pytest.raises(ConfigError, match="use planner.body.objective=path_length"):
        OmplBodyPlanner(planner="PRMstar", objective="state_cost")


def test_prmstar_with_path_length_plans_round_the_box():
    """PRM* with OMPL's own (C++) path length: no Python in its second thread. Run in a
    child process with a timeout, so that a hang fails the test instead of stalling CI."""
    import subprocess
    import sys
    from pathlib import Path

    code = (
        "import numpy as np\n"
        "from body_worlds import BASE, GOAL, REGION, START, box_world\n"
        "from quadnav.planning.body.ompl_planner import OmplBodyPlanner\n"
        "p = OmplBodyPlanner(planner='PRMstar', objective='path_length', seed=3)\n"
        "maps = box_world([(4.0, 2.6, 0.75, 0.75)])  # obstacle_maps: across the line\n"
        "path = p.plan(maps, REGION, BASE, START, GOAL)\n"
        "print(int(np.any(np.hypot(path.poses[:, 0] - 4.0, path.poses[:, 1] - 2.6) < 0.9)))\n"
        "print(len(path.poses), *np.round(path.poses[-1], 6))\n"
    )
    here = Path(__file__).parent
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=here, capture_output=True, text=True, timeout=120
    )
    assert out.returncode == 0, out.stderr[-2000:]
    crosses, n, *last = out.stdout.split()
    assert int(n) > 10 and [float(v) for v in last] == pytest.approx(list(GOAL), abs=1e-6)
    assert crosses == "0"  # round the box, never over it
