"""The torso-shift target (report section 2.6): support triangle ∩ range circles.

The support triangle is formed by the three feet that stay during the next step. A range
circle is centred on where the torso would sit, at the target heading, for a foot to be in
its base state (the foot's position minus its rotated base-state offset), with the radius
the torso can move from there before that limb runs out of range (``Reach.range_radius``).
The report uses five circles: the four feet now, and the moving foot where it lands. The
crawl shrinks each circle by its foot's vertical offset (``reach_model``): the report's
circles are sampled at the nominal height on flat ground.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import MultiPoint, Point, Polygon

from quadnav.robot.reach_model import VerticalReach, effective_range_radius

CIRCLE_SEGMENTS = 32  # quarter-circle segments of the range circles' polygons


def rot2(yaw: float) -> np.ndarray:
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s], [s, c]])


def fit_torso_xy_yaw(feet_xy: np.ndarray, base_state: np.ndarray) -> tuple[np.ndarray, float]:
    """Torso (x, y) and yaw that best place the base state on the feet (2-D Kabsch).

    ``feet_xy`` and ``base_state`` are ``(4, 2)`` in limb order: the pose the robot's own
    stance suggests, used for the heading and for the final settle.
    """
    fc, bc = feet_xy.mean(0), base_state.mean(0)
    a, b = base_state - bc, feet_xy - fc
    h = a.T @ b
    yaw = float(np.arctan2(h[0, 1] - h[1, 0], h[0, 0] + h[1, 1]))
    return fc - rot2(yaw) @ bc, yaw


def polygon_of(points_xy: np.ndarray) -> Polygon:
    """The convex hull of the points, as a polygon (degenerate hulls give an empty polygon)."""
    hull = MultiPoint([tuple(p) for p in np.asarray(points_xy)]).convex_hull
    return hull if isinstance(hull, Polygon) else Polygon()


def range_circle_centres(
    feet_xy: np.ndarray, limbs: np.ndarray, yaw: float, base_state: np.ndarray
) -> np.ndarray:
    """``(k, 2)``: foot minus its base-state offset rotated to ``yaw``, for each (foot, limb)."""
    offsets = base_state[np.asarray(limbs) - 1] @ rot2(yaw).T
    return np.asarray(feet_xy) - offsets


@dataclass(frozen=True)
class TorsoTarget:
    xy: np.ndarray  # (2,) where the torso goes
    region: Polygon  # the region it is the centroid of (empty when the fallback was used)
    triangle: Polygon  # the support triangle (unshrunk)
    empty: bool  # the intersection was empty: the fallback was used


def plane_offsets(feet: np.ndarray, max_tilt: float) -> np.ndarray:
    """``(k,)``: each foot's height above the least-squares plane through ``feet (k, 3)``,
    the plane's tilt clipped to ``max_tilt`` (rad): what is left for the limbs once the
    torso has tilted as far as it may towards the plane of its feet."""
    f = np.asarray(feet, dtype=np.float64)
    a = np.column_stack([f[:, 0] - f[:, 0].mean(), f[:, 1] - f[:, 1].mean()])
    z = f[:, 2] - f[:, 2].mean()
    g = np.linalg.lstsq(a, z, rcond=None)[0] if len(f) >= 3 else np.zeros(2)
    slope = float(np.hypot(*g))
    limit = float(np.tan(max_tilt))
    if slope > limit:
        g = g * limit / slope
    return z - a @ g


def torso_target(
    before: np.ndarray,
    after: np.ndarray,
    leg: int,
    yaw: float,
    base_state: np.ndarray,
    range_radius: np.ndarray,
    margin: float = 0.0,
    vertical_offset: np.ndarray | None = None,
    vertical_range: float | VerticalReach | None = None,
) -> TorsoTarget:
    """The centroid of (support triangle shrunk by ``margin``) ∩ the five range circles.

    ``before``/``after``: ``(4, 3)`` feet before and after the step, ``leg`` the moving
    limb (1..4). With ``vertical_offset`` ``(5,)`` (the four feet now and the landing, each
    off its nominal height, m) and ``vertical_range``, each circle is shrunk to the radius
    its limb has at that vertical offset (``reach_model.effective_range_radius``): a circle
    taken at nominal height on flat ground says yes to feet far above or below it. When the
    intersection is empty the target falls back to the centroid of the shrunk triangle ∩
    the circles of the three stance feet, then of the shrunk triangle, then of the triangle
    itself; ``empty`` says the fallback was used.
    """
    stay = [i for i in range(4) if i != leg - 1]
    triangle = polygon_of(before[stay, :2])
    safe = triangle.buffer(-margin) if margin > 0 else triangle
    feet = np.vstack([before[:, :2], after[leg - 1, :2]])
    limbs = np.array([1, 2, 3, 4, leg])
    centres = range_circle_centres(feet, limbs, yaw, base_state)
    radii = np.asarray(range_radius, dtype=np.float64)[limbs - 1]
    if vertical_offset is not None and vertical_range is not None:
        radii = effective_range_radius(radii, vertical_offset, vertical_range)
    circles = [
        Point(*c).buffer(float(r), quad_segs=CIRCLE_SEGMENTS // 4)
        for c, r in zip(centres, radii, strict=True)
    ]
    region = safe
    for circle in circles:
        region = region.intersection(circle)
    if not region.is_empty and region.area > 1e-10:
        return TorsoTarget(np.array(region.centroid.coords[0]), region, triangle, False)
    for fallback in (shapely.intersection_all([safe, *[circles[i] for i in stay]]), safe, triangle):
        if not fallback.is_empty and fallback.area > 1e-10:
            return TorsoTarget(np.array(fallback.centroid.coords[0]), Polygon(), triangle, True)
    return TorsoTarget(before[stay, :2].mean(0), Polygon(), triangle, True)


def stability_margins(points_xy: np.ndarray, polygon: Polygon) -> np.ndarray:
    """Signed distance of each point ``(n, 2)`` to the polygon's boundary: + inside, − outside."""
    points_xy = np.asarray(points_xy, dtype=np.float64).reshape(-1, 2)
    if polygon.is_empty:
        return np.full(len(points_xy), -np.inf)
    pts = shapely.points(points_xy)
    dist = shapely.distance(pts, polygon.exterior)
    inside = shapely.contains_xy(polygon, points_xy[:, 0], points_xy[:, 1])
    return np.where(inside, dist, -dist)
