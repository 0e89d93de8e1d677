"""Properties of the swing foot's paths (``gait/swing.py``): the report's arc, the
minimum-jerk profile and the crawl's lifted arc, at random footholds and times."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quadnav.gait.swing import (
    ACROSS,
    LIFT,
    LOWER,
    lift_clearance,
    lifted_arc,
    smooth_profile,
    swing_arc,
)

FAST = settings(max_examples=60, deadline=None, database=None)
foothold = st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(-0.5, 0.5)).map(np.array)
times = st.lists(st.floats(0, 1), min_size=1, max_size=20).map(np.array)


@FAST
@given(start=foothold, end=foothold, h=st.floats(0, 0.3), t=times)
def test_the_arc_is_the_chord_plus_a_parabola_of_apex_h(start, end, h, t):
    arc = swing_arc(start, end, h, t)
    chord = start + t[:, None] * (end - start)
    np.testing.assert_allclose(arc[:, :2], chord[:, :2], atol=1e-12)
    np.testing.assert_allclose(arc[:, 2] - chord[:, 2], 4 * h * t * (1 - t), atol=1e-12)
    ends = swing_arc(start, end, h, np.array([0.0, 0.5, 1.0]))
    np.testing.assert_allclose(ends[0], start, atol=1e-12)
    np.testing.assert_allclose(ends[2], end, atol=1e-12)
    assert ends[1, 2] == pytest.approx(0.5 * (start[2] + end[2]) + h, abs=1e-12)


@FAST
@given(t=times)
def test_the_minimum_jerk_profile_is_symmetric_monotone_and_rests_at_both_ends(t):
    s = smooth_profile(t)
    assert np.all((s >= 0) & (s <= 1))
    np.testing.assert_allclose(smooth_profile(1 - t), 1 - s, atol=1e-12)
    order = np.argsort(t)
    assert np.all(np.diff(s[order]) >= -1e-15)
    np.testing.assert_allclose(s, t**3 * (10 - 15 * t + 6 * t * t), atol=1e-12)
    # clipped outside [0, 1], and flat (zero velocity) at both ends
    np.testing.assert_array_equal(smooth_profile(np.array([-1.0, -1e-3, 1.001, 2.0])), [0, 0, 1, 1])
    eps = 1e-4
    assert smooth_profile(np.array([eps]))[0] < 1e-10
    assert 1 - smooth_profile(np.array([1 - eps]))[0] < 1e-10


@FAST
@given(
    start=foothold,
    end=foothold,
    lift=st.floats(0, 0.4),
    tau=times,
    min_fraction=st.sampled_from([0.05, 0.15, 0.3]),  # the crawl's range: (0, 1/3)
)
def test_the_lifted_arc_goes_up_across_and_down(start, end, lift, tau, min_fraction):
    top = max(start[2], end[2]) + lift
    tau = np.sort(np.concatenate([tau, [0.0, 1.0]]))
    arc, phase = lifted_arc(start, end, lift, tau, min_fraction)
    np.testing.assert_allclose(arc[0], start, atol=1e-12)
    np.testing.assert_allclose(arc[-1], end, atol=1e-9)
    assert phase[0] == LIFT and phase[-1] == LOWER
    assert np.all(np.diff(phase) >= 0)  # one lift, one crossing, one descent, in order
    lifting, lowering, crossing = phase == LIFT, phase == LOWER, phase == ACROSS
    np.testing.assert_allclose(arc[lifting, :2] - start[:2], 0.0, atol=1e-12)
    np.testing.assert_allclose(arc[lowering, :2] - end[:2], 0.0, atol=1e-12)
    np.testing.assert_allclose(arc[crossing, 2], top, atol=1e-12)
    assert np.all(arc[:, 2] <= top + 1e-12)
    assert np.all(arc[lifting, 2] >= start[2] - 1e-12)
    assert np.all(arc[lowering, 2] >= end[2] - 1e-12)
    # along the crossing the foot stays on the segment between the footholds
    if crossing.any():
        d = end[:2] - start[:2]
        off = (arc[crossing, 0] - start[0]) * d[1] - (arc[crossing, 1] - start[1]) * d[0]
        np.testing.assert_allclose(off, 0.0, atol=1e-9)


@pytest.mark.parametrize("min_fraction", [0.15, 0.3])
def test_each_phase_gets_its_share_of_the_time(min_fraction):
    """A 0.4 m step down 0.1 m with a 0.1 m lift (from (1, 2, 0.3)): lengths 0.1, 0.4, 0.2,
    so shares 1/7, 4/7, 2/7 of the time, each raised to ``min_fraction`` and renormalised."""
    share = np.maximum(np.array([0.1, 0.4, 0.2]) / 0.7, min_fraction)
    share /= share.sum()
    tau = np.linspace(0, 1, 7001)
    start, end = np.array([1.0, 2.0, 0.3]), np.array([1.4, 2.0, 0.2])
    _, phase = lifted_arc(start, end, 0.1, tau, min_fraction)
    fractions = [np.mean(phase == p) for p in (LIFT, ACROSS, LOWER)]
    np.testing.assert_allclose(fractions, share, atol=1e-3)
    if min_fraction == 0.15:  # the default
        np.testing.assert_array_equal(lifted_arc(start, end, 0.1, tau)[1], phase)
    # times outside [0, 1] are held at the end points
    points, _ = lifted_arc(start, end, 0.1, np.array([-0.5, 1.5]), min_fraction)
    np.testing.assert_allclose(points, [start, end], atol=1e-12)
    # a step straight up 0.2 m: lengths 0.3, 0, 0.1; no crossing to speak of, and yet
    # min_fraction of the time before renormalising, as the descent (1/4 < 0.3) may get
    share = np.maximum(np.array([0.75, 0.0, 0.25]), min_fraction)
    share /= share.sum()
    _, phase = lifted_arc(np.zeros(3), np.array([0.0, 0.0, 0.2]), 0.1, tau, min_fraction)
    fractions = [np.mean(phase == p) for p in (LIFT, ACROSS, LOWER)]
    np.testing.assert_allclose(fractions, share, atol=1e-3)


@FAST
@given(
    start=foothold,
    end=foothold,
    h=st.floats(0, 0.3),
    ground=st.lists(st.floats(-0.6, 0.8), max_size=10).map(np.array),
    clearance=st.floats(0, 0.1),
    max_height=st.floats(-0.1, 0.5),
)
def test_the_lift_clears_the_ground_and_the_apex_within_its_bound(
    start, end, h, ground, clearance, max_height
):
    lift = lift_clearance(start, end, h, ground, clearance, max_height)
    top = max(start[2], end[2])
    assert 0.0 <= lift <= max(max_height, 0.0) + 1e-12
    need = max(0.5 * (start[2] + end[2]) + h, ground.max() + clearance if len(ground) else -9)
    if need - top <= max(max_height, 0.0):  # within the bound: clears both, exactly
        assert lift == pytest.approx(max(need - top, 0.0), abs=1e-12)
    else:
        assert lift == pytest.approx(max(max_height, 0.0))


def test_integer_footholds_and_times_are_taken_as_metres_and_fractions():
    """Plain integer lists work: the arc is computed in floats (an integer array would
    truncate the lift, or refuse it)."""
    arc = swing_arc([0, 0, 0], [2, 0, 0], 0.5, [0, 1])
    np.testing.assert_array_equal(arc, [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0]])
    mid = swing_arc([0, 0, 0], [2, 0, 0], 0.25, [0.5])
    np.testing.assert_allclose(mid, [[1.0, 0.0, 0.25]])
    points, phase = lifted_arc(np.array([0, 0, 0]), np.array([1, 0, 0]), 1, np.array([0, 1]))
    np.testing.assert_array_equal(points, [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    assert phase.tolist() == [LIFT, LOWER] and phase.dtype == np.int8
