"""The step search's inner-loop validity (``move_is_valid``) against the plain rule
(``kinematically_valid`` of the stance it makes), on many random moves."""

from __future__ import annotations

import numpy as np
import pytest
from step_fixtures import BASE as BASE_STATE
from step_fixtures import make_reach

from quadnav.planning.steps.validity import invalid_reasons, kinematically_valid, move_is_valid
from quadnav.robot.model import RobotModel

BASE = np.array(BASE_STATE)  # FL, FR, BR, BL


def _random_moves(rng, pair, n_stances=300, n_cand=40):
    """Stances near the base state (valid ones only: the search's states are), a limb, and
    landings all round its foot: near and far, across the others, past the mirror line."""
    for _ in range(n_stances):
        yaw = rng.uniform(-np.pi, np.pi)
        c, s = np.cos(yaw), np.sin(yaw)
        feet = BASE @ np.array([[c, s], [-s, c]]) + rng.normal(0.0, 0.08, (4, 2))
        if not kinematically_valid(feet, pair):
            continue
        leg = int(rng.integers(1, 5))
        spread = rng.choice([0.1, 0.4, 1.2])
        cand = feet[leg - 1] + rng.normal(0.0, spread, (n_cand, 2))
        yield feet, leg, cand


@pytest.mark.parametrize("ranges", ["robosimian", "loose"])
def test_move_is_valid_agrees_with_the_whole_stance_rule(ranges):
    if ranges == "robosimian":
        pair = RobotModel("robosimian").reach.pair_distance
    else:  # every distance allowed: only crossing and mirroring can refuse
        pair = make_reach().pair_distance.copy()
        pair[..., 0], pair[..., 1] = 0.0, 100.0
    rng = np.random.default_rng(7)
    seen = {"crossed": 0, "mirrored": 0, "distance": 0, "valid": 0}
    for feet, leg, cand in _random_moves(rng, pair):
        stances = np.repeat(feet[None], len(cand), axis=0)
        stances[:, leg - 1] = cand
        expected = kinematically_valid(stances, pair)
        np.testing.assert_array_equal(move_is_valid(feet, leg, cand, pair), expected)
        reasons = invalid_reasons(stances, pair)
        for key in ("crossed", "mirrored", "distance"):
            seen[key] += int(reasons[key].sum())
        seen["valid"] += int(expected.sum())
    # not vacuous: every rule refused some moves, and many moves were valid
    assert seen["valid"] > 1000 and seen["crossed"] > 100 and seen["mirrored"] > 10
    if ranges == "robosimian":
        assert seen["distance"] > 100
    else:
        assert seen["distance"] == 0


def test_a_left_right_crossing_is_refused():
    """Front-left moved behind the back segment: the front segment (FL-FR) then crosses the
    back one (BL-BR), every distance still allowed. Refused, by the crossing rule alone,
    and the same foot moved 5 cm is kept."""
    pair = make_reach().pair_distance.copy()
    pair[..., 0], pair[..., 1] = 0.0, 100.0
    feet = BASE.copy()
    behind = np.array([-1.0, -0.3])
    inside = feet[0] + np.array([0.0, -0.05])
    ok = move_is_valid(feet, 1, np.array([behind, inside]), pair)
    assert ok.tolist() == [False, True]
    stance = feet.copy()
    stance[0] = behind
    reasons = invalid_reasons(stance, pair)
    assert reasons["crossed"] and not reasons["distance"]
