"""Known answers of ``torso_target`` where the range circles decide the region: which radius
goes with which circle, the circles' polygon, a sliver of an intersection, a degenerate
triangle, a negative margin (issue 19's support-region survivors)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from quadnav.gait.support_region import CIRCLE_SEGMENTS, polygon_of, torso_target

BASE = np.array([[0.67, 0.61], [0.67, -0.61], [-0.67, -0.61], [-0.67, 0.61]])  # robosimian's
BEFORE = np.column_stack([BASE, np.zeros(4)])
LEG = 2  # the moving limb: feet 1, 3 and 4 stay
STAY = [0, 2, 3]


def _incentre(tri: np.ndarray) -> np.ndarray:
    a = np.linalg.norm(tri[1] - tri[2])
    b = np.linalg.norm(tri[0] - tri[2])
    c = np.linalg.norm(tri[0] - tri[1])
    return (a * tri[0] + b * tri[1] + c * tri[2]) / (a + b + c)


P = _incentre(BASE[STAY])  # 0.374 m from each side of the support triangle
# a base state that puts every foot's range circle on P: the circles are concentric there
CONCENTRIC = BASE - P


def _polygon_area(radius: float) -> float:
    """Area of the regular CIRCLE_SEGMENTS-gon inscribed in a circle of ``radius``."""
    n = CIRCLE_SEGMENTS
    return 0.5 * n * radius * radius * math.sin(2.0 * math.pi / n)


def test_the_region_is_the_smallest_circles_polygon_with_each_limbs_own_radius():
    """The four circles of the feet now sit on P (the smallest, limb 1's 0.20 m, decides);
    the landing circle, 0.1 m off P with limb 2's 0.36 m, contains it. The region is then
    exactly the 32-gon of 0.20 m about P. Limb 1's radius on the landing circle would cut
    it, and a coarser polygon would have another area."""
    after = BEFORE.copy()
    after[LEG - 1, 0] += 0.1
    radii = np.array([0.20, 0.36, 0.30, 0.30])
    target = torso_target(BEFORE, after, LEG, 0.0, CONCENTRIC, radii)
    assert target.empty is False
    assert target.region.area == pytest.approx(_polygon_area(0.20), rel=1e-12)
    assert len(target.region.exterior.coords) == CIRCLE_SEGMENTS + 1
    np.testing.assert_allclose(target.xy, P, atol=1e-12)
    assert target.triangle.equals(polygon_of(BASE[STAY]))
    assert target.triangle.area == pytest.approx(0.5 * 1.34 * 1.22, rel=1e-12)


def test_the_landing_circle_takes_the_moving_limbs_radius_at_a_turned_heading():
    """The same at yaw 0.4, every foot and the landing turned with the torso: only the
    landing circle's radius is changed, from containing to cutting."""
    yaw = 0.4
    rot = np.array([[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]])
    before = np.column_stack([BASE @ rot.T, np.zeros(4)])
    centre = P @ rot.T
    base = (before[:, :2] - centre) @ rot  # the base state seen from a torso turned by yaw
    after = before.copy()
    after[LEG - 1, :2] += rot @ [0.1, 0.0]
    big = torso_target(before, after, LEG, yaw, base, np.array([0.20, 0.36, 0.30, 0.30]))
    assert big.region.area == pytest.approx(_polygon_area(0.20), rel=1e-9)
    np.testing.assert_allclose(big.xy, centre, atol=1e-9)
    # limb 2 given 0.20 m too: the landing circle, 0.1 m off, now cuts the region in two
    # equal circles' lens, whose centroid is half-way between them
    cut = torso_target(before, after, LEG, yaw, base, np.array([0.20, 0.20, 0.30, 0.30]))
    assert cut.empty is False
    assert cut.region.area < 0.7 * _polygon_area(0.20)
    np.testing.assert_allclose(cut.xy, centre + rot @ [0.05, 0.0], atol=1e-9)


def test_a_sliver_of_an_intersection_is_an_empty_one():
    """Limb 1's circle (0.10 m) touches limb 3's (0.20 m, on P) only in a sliver 1e-6 m
    wide (5e-12 m²): the region and the first fallback (stance circles ∩ triangle) are that
    sliver, so the target is the second fallback, the triangle's centroid."""
    base = CONCENTRIC.copy()
    base[0] -= [0.3 - 1e-6, 0.0]  # limb 1's circle centred 0.3 - 1e-6 m to the +x of P
    radii = np.array([0.10, 0.30, 0.20, 0.30])
    target = torso_target(BEFORE, BEFORE, LEG, 0.0, base, radii)
    assert target.empty is True
    assert target.region.is_empty
    np.testing.assert_allclose(target.xy, BASE[STAY].mean(0), atol=1e-12)


def test_collinear_stance_feet_give_their_mean():
    """Three staying feet on one line: no triangle, no region, no fallback with an area;
    the target is the feet's mean and the region an empty polygon."""
    before = np.array([[0.6, 0.0, 0.0], [0.5, -0.5, 0.0], [-0.6, 0.0, 0.0], [0.0, 0.0, 0.0]])
    target = torso_target(before, before, LEG, 0.0, BASE, np.full(4, 1e3))
    assert target.empty is True
    assert target.triangle.is_empty and target.region.is_empty
    np.testing.assert_allclose(target.xy, [0.0, 0.0], atol=1e-15)


def test_a_negative_margin_never_grows_the_triangle():
    far = np.full(4, 1e3)
    none = torso_target(BEFORE, BEFORE, LEG, 0.0, BASE, far, margin=0.0)
    negative = torso_target(BEFORE, BEFORE, LEG, 0.0, BASE, far, margin=-0.1)
    assert none.region.area == pytest.approx(0.5 * 1.34 * 1.22, rel=1e-12)
    assert negative.region.area == pytest.approx(none.region.area, rel=1e-12)
    np.testing.assert_allclose(negative.xy, BASE[STAY].mean(0), atol=1e-12)
