"""Properties and known answers of the torso-shift target (``gait/support_region.py``)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from quadnav.gait.support_region import (
    plane_offsets,
    polygon_of,
    stability_margins,
    torso_target,
)

FAST = settings(max_examples=60, deadline=None, database=None)
BASE = np.array([[0.67, 0.61], [0.67, -0.61], [-0.67, -0.61], [-0.67, 0.61]])  # robosimian's
FAR = np.full(4, 1e3)  # range radii so large the circles contain everything


def _incircle(tri: np.ndarray) -> tuple[np.ndarray, float]:
    """Incentre and inradius of a triangle ``(3, 2)``."""
    a = np.linalg.norm(tri[1] - tri[2])
    b = np.linalg.norm(tri[0] - tri[2])
    c = np.linalg.norm(tri[0] - tri[1])
    if a + b + c == 0.0:  # three feet on one point (hypothesis tries it): no triangle
        return tri[0], 0.0
    centre = (a * tri[0] + b * tri[1] + c * tri[2]) / (a + b + c)
    s = 0.5 * (a + b + c)
    area = math.sqrt(max(s * (s - a) * (s - b) * (s - c), 0.0))
    return centre, area / s


coord = st.floats(-1.5, 1.5, allow_subnormal=False)


@FAST
@given(
    feet=st.lists(st.tuples(coord, coord), min_size=4, max_size=4),
    leg=st.integers(1, 4),
    fraction=st.floats(0.05, 0.8),
)
def test_the_support_triangle_shrinks_by_exactly_the_margin(feet, leg, fraction):
    """With circles that do not bind, the region is the triangle of the three staying feet
    moved in by ``margin``: every corner exactly ``margin`` inside, and the triangle shrunk
    about its incentre by (r - margin) / r (r the inradius), area and centroid alike."""
    before = np.column_stack([np.array(feet), np.zeros(4)])
    stay = [k for k in range(4) if k != leg - 1]
    tri = before[stay, :2]
    centre, r = _incircle(tri)
    assume(r > 0.05)
    margin = fraction * r
    target = torso_target(before, before, leg, 0.0, BASE, FAR, margin=margin)
    assert not target.empty
    corners = np.array(target.region.exterior.coords[:-1])
    np.testing.assert_allclose(stability_margins(corners, polygon_of(tri)), margin, atol=1e-9)
    k = (r - margin) / r
    assert target.region.area == pytest.approx(polygon_of(tri).area * k * k, rel=1e-9)
    np.testing.assert_allclose(target.xy, centre + k * (tri.mean(0) - centre), atol=1e-9)
    # no margin: the whole triangle, its centroid the feet's mean
    plain = torso_target(before, before, leg, 0.0, BASE, FAR)
    assert plain.region.area == pytest.approx(polygon_of(tri).area, rel=1e-12)
    np.testing.assert_allclose(plain.xy, tri.mean(0), atol=1e-9)


def _segment_centroid(radius: float, h: float) -> float:
    """Distance from a circle's centre to the centroid of its part beyond a chord ``h`` away."""
    area = radius**2 * math.acos(h / radius) - h * math.sqrt(radius**2 - h**2)
    return 2.0 / 3.0 * (radius**2 - h**2) ** 1.5 / area


@pytest.mark.parametrize("margin", [0.0, 0.05, 0.1])
def test_range_circles_that_reach_the_triangles_edge_make_the_margin_matter(margin):
    """Feet at robosimian's base state, the back-right limb about to step: the support
    triangle FL, FR, BL has its long edge FR-BL through the torso's centre, where all five
    range circles are centred (feet at their base state, the landing where the foot is).
    With radius 0.2 m the circles reach far beyond that edge and nowhere near the other two,
    so the region is the circle's part at least ``margin`` inside that edge: a half disc at
    margin 0, a circular segment above a chord ``margin`` away otherwise, its centroid
    ``_segment_centroid`` along the edge's inward normal (32-gon circles: within 2 mm)."""
    before = np.column_stack([BASE, np.zeros(4)])
    target = torso_target(before, before, 3, 0.0, BASE, np.full(4, 0.2), margin=margin)
    assert not target.empty
    edge = BASE[3] - BASE[1]  # FR -> BL
    inward = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)  # towards FL
    assert inward @ (BASE[0] - BASE[1]) > 0
    expected = 4 * 0.2 / (3 * math.pi) if margin == 0 else _segment_centroid(0.2, margin)
    np.testing.assert_allclose(target.xy, expected * inward, atol=2e-3)
    # the region keeps the margin from the edge and reaches it when the margin is 0
    corners = np.array(target.region.exterior.coords)
    assert (corners @ inward).min() == pytest.approx(margin, abs=1e-9)
    assert target.region.area < shapely.Point(0, 0).buffer(0.2).area / 2 + 1e-9


@FAST
@given(points=st.lists(st.tuples(coord, coord), min_size=1, max_size=20))
def test_stability_margin_is_the_signed_distance_to_the_triangles_edges(points):
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    p = np.array(points)
    got = stability_margins(p, polygon_of(tri))
    eps = 1e-9  # closer to an edge than this, the sign is rounding's
    inside = (p[:, 0] > eps) & (p[:, 1] > eps) & (p.sum(1) < 1 - eps)
    outside = (p[:, 0] < -eps) | (p[:, 1] < -eps) | (p.sum(1) > 1 + eps)
    assert np.all(got[inside] > 0) and np.all(got[outside] < 0)
    edge_distance = np.minimum(np.minimum(p[:, 0], p[:, 1]), (1 - p.sum(1)) / math.sqrt(2))
    np.testing.assert_allclose(got[inside], edge_distance[inside], atol=1e-9)
    # on an edge (to rounding): 0 either way
    np.testing.assert_allclose(got[~inside & ~outside], 0.0, atol=1e-9)


point3 = st.tuples(coord, coord, st.floats(-0.5, 0.5, allow_subnormal=False))


@FAST
@given(
    slope=st.tuples(st.floats(-1, 1), st.floats(-1, 1)),
    offset=st.floats(-2, 2),
    xy=st.lists(st.tuples(coord, coord), min_size=3, max_size=6, unique=True),
    max_tilt=st.floats(0.0, 1.2),
)
def test_plane_offsets_are_what_is_left_after_the_tilt_the_torso_may_take(
    slope, offset, xy, max_tilt
):
    """Feet on a plane: nothing is left if the plane tilts less than ``max_tilt``; if it
    tilts more, each foot keeps its height above the plane clipped to that tilt, the
    same one whichever constant is added to every height."""
    xy = np.array(xy)
    a = np.column_stack([xy[:, 0] - xy[:, 0].mean(), xy[:, 1] - xy[:, 1].mean()])
    assume(np.linalg.matrix_rank(a) == 2 and np.linalg.svd(a, compute_uv=False).min() > 0.05)
    g = np.array(slope)
    feet = np.column_stack([xy, xy @ g + offset])
    got = plane_offsets(feet, max_tilt)
    tilt, limit = float(np.hypot(*g)), float(np.tan(max_tilt))
    clipped = g if tilt <= limit else g * limit / tilt
    np.testing.assert_allclose(got, a @ (g - clipped), atol=1e-9)
    np.testing.assert_allclose(plane_offsets(feet + [0.0, 0.0, 3.0], max_tilt), got, atol=1e-9)
    assert abs(got.sum()) < 1e-9  # heights measured from the feet's mean
    # two feet: no plane, the heights from their mean
    np.testing.assert_allclose(plane_offsets(feet[:2], max_tilt), feet[:2, 2] - feet[:2, 2].mean())


@FAST
@given(
    feet=st.lists(point3, min_size=4, max_size=4),
    landings=st.lists(point3, min_size=1, max_size=6),
    max_tilt=st.floats(0.0, 1.2),
)
def test_the_step_planners_plane_offsets_are_the_gaits(feet, landings, max_tilt):
    """``planning.steps.validity.plane_offsets_moved`` (one 2x2 solve per landing, the step
    search's inner loop) gives the gait's ``plane_offsets`` of the five points."""
    from quadnav.planning.steps.validity import plane_offsets_moved

    feet, landings = np.array(feet), np.array(landings)
    five = [np.vstack([feet, c]) for c in landings]
    for pts in five:
        a = pts[:, :2] - pts[:, :2].mean(0)
        assume(np.linalg.svd(a, compute_uv=False).min() > 0.05)  # not (nearly) on a line
    got = plane_offsets_moved(feet, landings, max_tilt)
    expected = np.array([plane_offsets(pts, max_tilt) for pts in five])
    np.testing.assert_allclose(got, expected, atol=1e-7)


@pytest.mark.parametrize("offset", [0.0, 0.1, 0.16])
def test_a_foot_off_its_nominal_height_shrinks_its_circle_on_the_ellipse(offset):
    """The same stance as above with a vertical range of 0.2 m and every foot ``offset``
    above nominal: each circle's radius is 0.2 sqrt(1 - (offset / 0.2)^2), so the half
    disc's centroid moves in to 4 r / (3 pi). Either argument alone changes nothing."""
    before = np.column_stack([BASE, np.zeros(4)])
    edge = BASE[3] - BASE[1]
    inward = np.array([edge[1], -edge[0]]) / np.linalg.norm(edge)
    radii = np.full(4, 0.2)
    target = torso_target(
        before, before, 3, 0.0, BASE, radii, vertical_offset=np.full(5, offset), vertical_range=0.2
    )
    r = 0.2 * math.sqrt(1 - (offset / 0.2) ** 2)
    np.testing.assert_allclose(target.xy, 4 * r / (3 * math.pi) * inward, atol=2e-3)
    assert target.region.area == pytest.approx(math.pi * r * r / 2, rel=0.02)
    flat = torso_target(before, before, 3, 0.0, BASE, radii)
    for only in ({"vertical_offset": np.full(5, offset)}, {"vertical_range": 0.2}):
        alone = torso_target(before, before, 3, 0.0, BASE, radii, **only)
        np.testing.assert_array_equal(alone.xy, flat.xy)


def test_the_fallbacks_in_order():
    """Circles too small to meet: the target is the centroid of the (shrunk) triangle ∩ the
    three stance feet's circles, else of the shrunk triangle, else of the triangle; three
    feet on a line: their mean. Each says it fell back, with an empty region."""
    before = np.column_stack([BASE, np.zeros(4)])
    after = before.copy()
    after[2, :2] += [5.0, 0.0]  # the landing's circle far from the others
    tri = polygon_of(BASE[[0, 1, 3]])
    stance_circles = torso_target(before, after, 3, 0.0, BASE, np.full(4, 0.2), margin=0.05)
    assert stance_circles.empty and stance_circles.region.is_empty
    assert stance_circles.triangle.equals(tri)
    # feet at the base state: the three stance circles meet round the centre, inside
    assert np.linalg.norm(stance_circles.xy) < 0.2
    tiny = torso_target(before, after, 3, 0.0, BASE, np.full(4, 1e-4), margin=0.05)
    np.testing.assert_allclose(tiny.xy, tri.buffer(-0.05).centroid.coords[0], atol=1e-9)
    assert tiny.empty
    np.testing.assert_allclose(
        torso_target(before, after, 3, 0.0, BASE, np.full(4, 1e-4), margin=5.0).xy,
        tri.centroid.coords[0],
        atol=1e-9,
    )
    line = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [9.0, 9.0, 0.0], [2.0, 0.0, 0.0]])
    flat = torso_target(line, line, 3, 0.0, BASE, np.full(4, 0.3))
    assert flat.empty and flat.triangle.is_empty and flat.xy.tolist() == [1.0, 0.0]
    assert stability_margins(np.zeros((3, 2)), flat.triangle).tolist() == [-np.inf] * 3


def test_fit_torso_recovers_a_pose_from_an_off_centre_base_state():
    """A base state whose centre is not the torso's: the fit moves the torso, not the
    centre, to where the feet say (x, y, yaw)."""
    from quadnav.gait.support_region import fit_torso_xy_yaw, rot2

    base = BASE + [0.1, -0.05]
    xy, yaw = np.array([1.5, -0.7]), 0.4
    feet = base @ rot2(yaw).T + xy
    got_xy, got_yaw = fit_torso_xy_yaw(feet, base)
    np.testing.assert_allclose(got_xy, xy, atol=1e-12)
    assert got_yaw == pytest.approx(yaw, abs=1e-12)
