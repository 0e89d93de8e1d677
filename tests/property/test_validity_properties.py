"""Properties of the step planner's stance rules (``planning/steps/validity.py``).

``tests/planning/steps/test_move_validity.py`` checks ``move_is_valid`` against
``kinematically_valid`` on ~10,000 moves drawn from normal distributions round the base
state, with robosimian's ranges and loose ones. What such draws almost never hit is the
border of a rule: a foot exactly on another pair's segment, three feet on a line, a distance
exactly at its limit, random limits. Here hypothesis draws stances and limits on an integer
lattice, where all of those are common and every product in both functions is exact, so the
two must agree to the bit; and it crosses each pair of segments in every direction.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from quadnav.planning.steps.validity import (
    PAIRS,
    invalid_reasons,
    kinematically_valid,
    move_is_valid,
    segments_cross,
)

FAST = settings(max_examples=150, deadline=None, database=None)
LOOSE = np.zeros((4, 4, 2))
LOOSE[..., 1] = 1e6  # every distance allowed: only crossing and mirroring can refuse

coord = st.integers(-6, 6)
point = st.tuples(coord, coord)


@st.composite
def integer_ranges(draw):
    """``(4, 4, 2)`` symmetric (min, max) of integer distances: often binding on the lattice."""
    pair = np.zeros((4, 4, 2))
    for i, j in PAIRS:
        lo = draw(st.integers(0, 6))
        hi = draw(st.integers(lo, 18))
        pair[i, j] = pair[j, i] = lo, hi
    return pair


@st.composite
def lattice_moves(draw, loose: bool):
    """A valid stance on the lattice, a limb, and landings anywhere on the lattice."""
    pair = LOOSE if loose else draw(integer_ranges())
    # a rectangle-ish valid stance (FL, FR, BR, BL run clockwise), then jiggled by a cell
    half_l, half_w = draw(st.integers(1, 4)), draw(st.integers(1, 4))
    base = np.array([[half_l, half_w], [half_l, -half_w], [-half_l, -half_w], [-half_l, half_w]])
    jiggle = np.array(draw(st.lists(st.tuples(*[st.integers(-1, 1)] * 2), min_size=4, max_size=4)))
    feet = (base + jiggle).astype(np.float64)
    leg = draw(st.integers(1, 4))
    cand = np.array(draw(st.lists(point, min_size=1, max_size=30)), dtype=np.float64)
    return feet, leg, cand, pair


def _stances(feet, leg, cand):
    stances = np.repeat(feet[None], len(cand), axis=0)
    stances[:, leg - 1] = cand
    return stances


@FAST
@given(lattice_moves(loose=True))
def test_move_is_valid_is_the_whole_stance_rule_with_loose_ranges(move):
    feet, leg, cand, pair = move
    if not kinematically_valid(feet, pair):
        return  # the search only moves from valid stances (move_is_valid assumes it)
    expected = kinematically_valid(_stances(feet, leg, cand), pair)
    np.testing.assert_array_equal(move_is_valid(feet, leg, cand, pair), expected)


@FAST
@given(lattice_moves(loose=False))
def test_move_is_valid_is_the_whole_stance_rule_with_real_looking_ranges(move):
    feet, leg, cand, pair = move
    if not kinematically_valid(feet, pair):
        return
    expected = kinematically_valid(_stances(feet, leg, cand), pair)
    np.testing.assert_array_equal(move_is_valid(feet, leg, cand, pair), expected)


def test_the_lattice_draws_hit_every_rule_and_its_border():
    """Not vacuous: on the lattice, some landings touch a segment or sit exactly at a
    distance limit, and each rule alone refuses some (drawn with a fixed numpy seed)."""
    rng = np.random.default_rng(0)
    feet = np.array([[2.0, 2.0], [2.0, -2.0], [-2.0, -2.0], [-2.0, 2.0]])
    pair = LOOSE.copy()
    pair[0, 1] = pair[1, 0] = 3.0, 5.0
    cand = rng.integers(-6, 7, (400, 2)).astype(np.float64)
    reasons = invalid_reasons(_stances(feet, 1, cand), pair)
    d = np.hypot(*(cand - feet[1]).T)
    assert np.any(d == 3.0) and np.any(d == 5.0)  # exactly at both limits
    assert np.any(cand[:, 0] == -2.0)  # on the back segment's line
    for key in ("crossed", "mirrored", "distance"):
        assert reasons[key].any()
    np.testing.assert_array_equal(
        move_is_valid(feet, 1, cand, pair), kinematically_valid(_stances(feet, 1, cand), pair)
    )


# ---- crossings, every limb, both pairs of segments, the stance at any pose ----------------
_LR = (1, 0, 3, 2)  # the limb across the left-right segment (FL<->FR, BR<->BL)
_FB = (3, 2, 1, 0)  # the limb along the front-back segment (FL<->BL, FR<->BR)


def _turned(points, yaw, shift):
    c, s = np.cos(yaw), np.sin(yaw)
    return points @ np.array([[c, s], [-s, c]]) + shift


@FAST
@given(
    half_l=st.floats(0.2, 1.0),
    half_w=st.floats(0.2, 1.0),
    past=st.floats(0.05, 0.95),  # how far past the other segment, as a fraction
    yaw=st.floats(-np.pi, np.pi),
    shift=st.tuples(st.floats(-5, 5), st.floats(-5, 5)),
    leg=st.integers(1, 4),
    across=st.sampled_from(["left-right", "front-back"]),
)
def test_a_foot_moved_past_the_opposite_segment_is_refused_as_crossed(
    half_l, half_w, past, yaw, shift, leg, across
):
    """Limb ``leg`` of a rectangle stance moved past the segment of the other two feet
    (behind the back pair or in front of the front pair: a left-right crossing; beyond the
    other side's pair: a front-back one) makes its own segment cross that one. Refused as
    crossed, though no distance rule refuses and the stance is not mirrored (moved less
    than the rectangle's half size past the line), at any pose of the stance."""
    i = leg - 1
    rect = np.array([[half_l, half_w], [half_l, -half_w], [-half_l, -half_w], [-half_l, half_w]])
    if across == "left-right":  # past the other end's pair, along the body
        far = [k for k in range(4) if k not in (i, _LR[i])]
        axis, size = np.array([1.0, 0.0]), half_l
    else:  # past the other side's pair, across the body
        far = [k for k in range(4) if k not in (i, _FB[i])]
        axis, size = np.array([0.0, 1.0]), half_w
    mid = rect[far].mean(0)
    target = mid + np.sign(mid @ axis) * axis * past * size
    stance = rect.copy()
    stance[i] = target
    feet, moved = _turned(rect, yaw, shift), _turned(stance, yaw, shift)
    reasons = invalid_reasons(moved, LOOSE)
    assert reasons["crossed"] and not reasons["mirrored"] and not reasons["distance"]
    assert not kinematically_valid(moved, LOOSE)
    assert move_is_valid(feet, leg, moved[i][None], LOOSE).tolist() == [False]
    # the same foot moved only half way towards that segment's line is kept
    inside = rect[i] + 0.5 * ((mid - rect[i]) @ axis) * axis
    halfway = rect.copy()
    halfway[i] = inside
    assert kinematically_valid(_turned(halfway, yaw, shift), LOOSE)
    assert move_is_valid(feet, leg, _turned(inside[None], yaw, shift), LOOSE).tolist() == [True]


@FAST
@given(p1=point, p2=point, q1=point, q2=point, quarter_turns=st.integers(0, 3), shift=point)
def test_segments_cross_is_symmetric_and_does_not_depend_on_the_pose(
    p1, p2, q1, q2, quarter_turns, shift
):
    p1, p2, q1, q2 = (np.array(v, dtype=np.float64) for v in (p1, p2, q1, q2))
    got = bool(segments_cross(p1, p2, q1, q2))
    assert bool(segments_cross(q1, q2, p1, p2)) == got
    assert bool(segments_cross(p2, p1, q2, q1)) == got
    turn = np.linalg.matrix_power(np.array([[0.0, -1.0], [1.0, 0.0]]), quarter_turns)
    moved = [v @ turn.T + shift for v in (p1, p2, q1, q2)]  # exact on the lattice
    assert bool(segments_cross(*moved)) == got
    # a shared end point is a touch, and touching counts as crossing
    assert segments_cross(p1, p2, p2, q2)
