"""State-Is-Kinematically-Valid (report section 2.5), vectorised over many stances.

A stance is valid when

1. the left-right segments (front-left/front-right and back-left/back-right) do not cross,
   and the front-back segments (front-left/back-left and front-right/back-right) do not
   cross: the feet form a simple quadrilateral FL, FR, BR, BL;
2. that quadrilateral keeps its handedness (FL, FR, BR, BL runs clockwise seen from above,
   as in the base state). This is an addition to the report: a mirror-image stance (left
   feet on the right) has no crossing segments and the same distances, yet no robot can
   stand in it;
3. every one of the six horizontal inter-foot distances lies in the robot's precomputed
   range ``Reach.pair_distance[i, j] = (min, max)``.
"""

from __future__ import annotations

import math

import numpy as np

from quadnav.planning.steps.stability import triangle_margin
from quadnav.robot.reach_model import VerticalReach, effective_range_radius

# limb indices (limb - 1): FL=0, FR=1, BR=2, BL=3
_LEFT_RIGHT = ((0, 1), (3, 2))  # front segment, back segment
_FRONT_BACK = ((0, 3), (1, 2))  # left segment, right segment
PAIRS = ((0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3))
_I, _J = np.array(PAIRS).T


def _cross(ox, oy, ax, ay, bx, by) -> np.ndarray:
    """z of (a - o) x (b - o), element-wise."""
    return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox)


def segments_cross(p1: np.ndarray, p2: np.ndarray, q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """True where segment p1-p2 meets segment q1-q2, over leading axes (points ``(..., 2)``).

    Touching counts as crossing. So do collinear segments, even apart: for a stance that
    means all four feet on one line, which is never valid.
    """
    p1x, p1y, p2x, p2y = p1[..., 0], p1[..., 1], p2[..., 0], p2[..., 1]
    q1x, q1y, q2x, q2y = q1[..., 0], q1[..., 1], q2[..., 0], q2[..., 1]
    d1 = _cross(q1x, q1y, q2x, q2y, p1x, p1y)
    d2 = _cross(q1x, q1y, q2x, q2y, p2x, p2y)
    d3 = _cross(p1x, p1y, p2x, p2y, q1x, q1y)
    d4 = _cross(p1x, p1y, p2x, p2y, q2x, q2y)
    return (d1 * d2 <= 0) & (d3 * d4 <= 0)


def pair_distances(feet_xy: np.ndarray) -> np.ndarray:
    """``(..., 6)`` horizontal distances between the feet in ``PAIRS`` order."""
    f = np.asarray(feet_xy, dtype=np.float64)[..., :2]
    i, j = _I, _J
    d = f[..., i, :] - f[..., j, :]
    return np.sqrt(d[..., 0] ** 2 + d[..., 1] ** 2)


def signed_area(feet_xy: np.ndarray) -> np.ndarray:
    """Shoelace area of FL, FR, BR, BL (negative: clockwise seen from above, as the base state)."""
    f = np.asarray(feet_xy, dtype=np.float64)[..., :2]
    x, y = f[..., 0], f[..., 1]
    # shoelace via the diagonals: 2A = (FL - BR) x (FR - BL)
    return 0.5 * (
        (x[..., 0] - x[..., 2]) * (y[..., 1] - y[..., 3])
        - (y[..., 0] - y[..., 2]) * (x[..., 1] - x[..., 3])
    )


def invalid_reasons(feet_xy: np.ndarray, pair_distance: np.ndarray) -> dict[str, np.ndarray]:
    """Each rule's failures: ``(...)`` booleans keyed ``crossed``, ``mirrored``, ``distance``."""
    f = np.asarray(feet_xy, dtype=np.float64)[..., :2]
    (a, b), (c, d) = _LEFT_RIGHT
    crossed = segments_cross(f[..., a, :], f[..., b, :], f[..., c, :], f[..., d, :])
    (a, b), (c, d) = _FRONT_BACK
    crossed |= segments_cross(f[..., a, :], f[..., b, :], f[..., c, :], f[..., d, :])
    mirrored = ~crossed & (signed_area(f) >= 0)
    rng = np.asarray(pair_distance, dtype=np.float64)
    lo, hi = rng[_I, _J, 0], rng[_I, _J, 1]
    dist = pair_distances(f)
    distance = np.any((dist < lo) | (dist > hi), axis=-1)
    return {"crossed": crossed, "mirrored": mirrored, "distance": distance}


def kinematically_valid(feet_xy: np.ndarray, pair_distance: np.ndarray) -> np.ndarray:
    """State-Is-Kinematically-Valid for stances ``(..., 4, 2|3)``: ``(...)`` booleans.

    ``pair_distance`` is ``Reach.pair_distance``, ``(4, 4, 2)`` of (min, max) metres.
    """
    reasons = invalid_reasons(feet_xy, pair_distance)
    return ~(reasons["crossed"] | reasons["mirrored"] | reasons["distance"])


def move_is_valid(
    feet_xy: np.ndarray, leg: int | np.ndarray, cand_xy: np.ndarray, pair_distance: np.ndarray
) -> np.ndarray:
    """``kinematically_valid`` of the stances ``feet_xy`` with limb ``leg`` moved to each
    ``cand_xy`` ``(n, 2|3)``: ``(n,)`` booleans.

    ``feet_xy`` is one stance ``(4, 2|3)`` or one per move ``(n, 4, 2|3)``, ``leg`` one limb
    (1..4) or one per move ``(n,)``: the step search scores a batch of expansions, each with
    its own stance and limb, in one call.
    """
    c = np.asarray(cand_xy, dtype=np.float64)[:, :2]
    n = len(c)
    moved = np.array(np.broadcast_to(np.asarray(feet_xy, dtype=np.float64)[..., :2], (n, 4, 2)))
    moved[np.arange(n), np.broadcast_to(np.asarray(leg) - 1, (n,))] = c
    return kinematically_valid(moved, pair_distance)


def _barycentric_grid(n: int) -> np.ndarray:
    """``(k, 3)`` weights of the points of an ``n``-subdivision grid over a triangle."""
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
    keep = i + j <= n
    a, b = i[keep] / n, j[keep] / n
    return np.column_stack([1.0 - a - b, a, b])


_GRID = _barycentric_grid(12)  # (91, 3) weights: a spacing of 1/12 of the triangle


def plane_offsets_moved(feet_xyz: np.ndarray, cand_xyz: np.ndarray, max_tilt: float) -> np.ndarray:
    """``(n, 5)``: the heights of the four feet ``feet_xyz`` (one stance ``(4, 3)`` or one
    per landing ``(n, 4, 3)``) and of each landing ``cand_xyz`` ``(n, 3)`` above the
    least-squares plane through those five points, its tilt clipped to ``max_tilt`` (rad):
    what is left for the limbs once the torso has tilted as far as it may towards the plane
    of its feet. The same numbers as the gait's ``support_region.plane_offsets`` on the
    five points, one landing per row (``plane_fit_moved``)."""
    return plane_fit_moved(feet_xyz, cand_xyz, max_tilt)[0]


def plane_fit_moved(
    feet_xyz: np.ndarray, cand_xyz: np.ndarray, max_tilt: float
) -> tuple[np.ndarray, np.ndarray]:
    """``plane_offsets_moved`` ``(n, 5)`` and the clipped plane's gradient (dz/dx, dz/dy)
    ``(n, 2)``: the plane's sums are the four feet's plus the landing's, so a 2x2 solve per
    row, in a few array operations for the whole batch."""
    c = np.asarray(cand_xyz, dtype=np.float64)[:, :3]  # (n, 3)
    f = np.broadcast_to(np.asarray(feet_xyz, dtype=np.float64)[..., :3], (len(c), 4, 3))
    mean = (f.sum(axis=1) + c) / 5.0  # (n, 3)
    d = f - mean[:, None, :]  # (n, 4, 3): the feet from the centroid
    e = c - mean  # (n, 3): the landing
    # centred second moments (x, y against x, y, z) of the five points
    v = np.einsum("nki,nkj->nij", d[..., :2], d) + e[:, :2, None] * e[:, None, :]  # (n, 2, 3)
    vxx, vyy, vxy, vxz, vyz = v[:, 0, 0], v[:, 1, 1], v[:, 0, 1], v[:, 0, 2], v[:, 1, 2]
    det = vxx * vyy - vxy * vxy
    inv = (det > 1e-12) / np.maximum(det, 1e-12)  # five points on a line: no plane (0)
    gx, gy = (vyy * vxz - vxy * vyz) * inv, (vxx * vyz - vxy * vxz) * inv
    clip = np.minimum(1.0, math.tan(max_tilt) / np.maximum(np.hypot(gx, gy), 1e-300))
    gx, gy = gx * clip, gy * clip
    out = np.empty((len(c), 5))
    out[:, :4] = d[..., 2] - gx[:, None] * d[..., 0] - gy[:, None] * d[..., 1]
    out[:, 4] = e[:, 2] - gx * e[:, 0] - gy * e[:, 1]
    return out, np.column_stack([gx, gy])


# the three limbs (index) that stay when limb index i moves, and the five range circles'
# limbs: the four feet now and the landing
STAYING = np.array([[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]])
_CIRCLES = np.array([[0, 1, 2, 3, i] for i in range(4)])


def triangle_grid(tri_xy: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray]:
    """The barycentric grid over triangles ``(b, 3, 2)``: points ``(b, g, 2)`` and whether
    each lies at least ``margin`` inside its triangle ``(b, g)`` (none of a degenerate one).
    The grid is symmetric in the three corners: their order does not matter."""
    tri = np.asarray(tri_xy, dtype=np.float64)[..., :2]
    grid = np.einsum("gk,bkd->bgd", _GRID, tri)
    return grid, triangle_margin(grid, tri[:, None]) >= margin


def torso_can_shift(
    feet_xy: np.ndarray,
    leg: int | np.ndarray,
    cand_xy: np.ndarray,
    yaw: np.ndarray,
    base_state: np.ndarray,
    range_radius: np.ndarray,
    margin: float,
    reach_margin: float = 0.0,
    vertical_range: float | VerticalReach | None = None,
    max_tilt: float = 0.0,
    offsets: np.ndarray | None = None,
    row: np.ndarray | None = None,
    samples: tuple[np.ndarray, np.ndarray] | None = None,
    centroid: bool = False,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """``(n,)``: whether the crawl gait can place the torso for limb ``leg`` moving from
    ``feet_xy`` to each ``cand_xy`` ``(n, 2|3)``: some point at least ``margin``
    inside the triangle of the three feet that stay lies in all five range circles (the
    four feet now and the landing, each centred on the foot minus its base-state offset
    turned to the torso heading ``yaw`` (n,); ``quadnav.gait.support_region.torso_target``'s
    region). ``reach_margin`` shrinks the circles: the point must be that far inside every
    limb's range, not on its rim, so the IK keeps some slack. ``feet_xy`` is one stance
    ``(4, 2|3)`` and ``leg`` one limb (1..4), or ``b`` of each, ``(b, 4, 2|3)`` and ``(b,)``,
    with ``row`` ``(n,)`` saying which of them each move starts from (the step search's
    batch of expansions: each stance's triangle is sampled once, not once per move).

    **3-D reach**: with ``vertical_range`` (``Reach.vertical``, the sampled profile, or
    the number ``RobotSpec.vertical_range``, its ellipse) and feet and
    landings given with their heights (x, y, z), each circle is first shrunk to the radius
    its limb has at its foot's vertical offset (``reach_model.effective_range_radius``),
    the offset being the foot's height above the plane of the five points with its tilt
    clipped to ``max_tilt`` (rad; the gait's ``rotation.max_tilt_rad``: the torso tilts
    that far towards its feet), as the gait's ``torso_target`` does. A 0.30 m circle sampled
    at nominal height on flat ground otherwise says yes to a foot 0.25 m below the others.

    ``offsets`` ``(n, 5)``: ``plane_offsets_moved(feet_xy, cand_xy, max_tilt)`` when the
    caller has it already; ``samples``: ``triangle_grid`` of the stances' staying
    triangles, likewise (the step search keeps them per triple of footholds).

    With ``centroid``, also ``(n, 2)``: the mean of the grid points that pass, about the
    torso target the gait will take (the region's centroid; NaN where none passes).

    Tested on a grid of points of the triangle, so a region smaller than the grid's spacing
    (1/12 of the triangle) can be missed: the rule errs towards rejecting."""
    c = np.asarray(cand_xy, dtype=np.float64)
    n = len(c)
    fb = np.asarray(feet_xy, dtype=np.float64)
    if fb.ndim == 2:  # one stance
        fb, row = fb[None], np.zeros(n, dtype=np.int64)
    lb = np.broadcast_to(np.asarray(leg, dtype=np.int64) - 1, fb.shape[:1])
    if samples is None:
        samples = triangle_grid(
            np.take_along_axis(fb[..., :2], STAYING[lb][..., None], axis=1), margin
        )
    grid, usable = samples
    f, li, pts, inside = fb[row], lb[row], grid[row], usable[row]
    base = np.asarray(base_state, dtype=np.float64)
    limbs = _CIRCLES[li]  # (n, 5)
    cs, sn = np.cos(yaw)[:, None], np.sin(yaw)[:, None]  # (n, 1)
    # circle centres (n, 5): each foot (the landing last) minus its turned base-state offset
    fx = np.concatenate([f[..., 0], c[:, :1]], axis=1)
    fy = np.concatenate([f[..., 1], c[:, 1:2]], axis=1)
    bx, by = base[limbs, 0], base[limbs, 1]
    cx, cy = fx - (cs * bx - sn * by), fy - (sn * bx + cs * by)
    radius = np.asarray(range_radius, dtype=np.float64)[limbs]
    if vertical_range is not None and f.shape[-1] >= 3 and c.shape[1] >= 3:
        dz = plane_offsets_moved(f, c, max_tilt) if offsets is None else offsets  # (n, 5)
        radius = effective_range_radius(radius, dz, vertical_range)
    r2 = np.maximum(radius - reach_margin, 0.0) ** 2
    dx = pts[:, :, None, 0] - cx[:, None, :]  # (n, g, 5)
    dy = pts[:, :, None, 1] - cy[:, None, :]
    passes = ((dx * dx + dy * dy) <= r2[:, None, :]).all(axis=2) & inside  # (n, g)
    ok = passes.any(axis=1)
    if not centroid:
        return ok
    count = passes.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        xy = np.einsum("ng,ngd->nd", passes, pts) / count[:, None]
    return ok, xy
