"""The torso-state cost and validity test shared by every body planner (report Algorithm 2).

A torso state (x, y, yaw) puts the four feet at the robot's base state rotated by yaw and
shifted to (x, y). Its foot cost is the sum of the foothold cost map (bilinear) at those
four points, plus the relief terms below; the planners' step cost is
``w_g * (foot cost + step_weight * move length)``.

**Relief, relative to the feet's own plane** (an addition). The cost map only sees slope,
so the flat top of a 0.8 m box costs 0 and the report's test would let one foot stand on it
while the others stay on the ground. The feet's heights (nearest height cell: no height
borrowed across a box edge) are fitted with a least-squares plane in the torso frame,
``z = a + g_x u + g_y v`` (u along the heading, v to the left). For a fixed base state the
fit is a fixed linear map of the four heights, so it costs a few array operations per
lattice. Then:

- the **side slope** ``g_y`` (the tangent of the roll across the heading) costs
  ``w_side_slope * g_y^2``: a route across a steep side slope stretches the downhill limbs;
  climbing straight up the same slope costs nothing extra;
- the **reach test at the crawl's torso height**: the crawl tilts the torso with the foot
  plane up to ``torso_tilt_deg`` and picks its height from the feet (the middle of the band
  every limb reaches), so each limb is off its nominal height by its foot's distance from
  the plane (the plane's twist) plus the tilt the torso does not follow. Half the range of
  those offsets, ``need``, is what the most stretched limb must take up. A state is
  untraversable when ``need > max_leg_offset_m`` (robosimian 0.15 m: the shared reach
  model, ``reach_model.effective_range_radius``, shrinks its 0.30 m range circles to 0.24 m
  there and to 0 at 0.25 m), and otherwise
  pays ``w_roughness * need / max_leg_offset_m``. A plane alone (a 15 degree ramp, at any
  yaw) needs nothing; one foot on a 0.8 m box needs 0.28 m; a 0.3 m step under the front
  feet is a 13 degree plane.
- *(optional)* the ground under the torso (centre and the midpoints towards each foot) may
  rise at most ``body_clearance_m`` above the foot plane there: a box narrow enough to fit
  between the feet would otherwise pass under the torso.
- *(optional, the old absolute rule)* the four heights may spread at most
  ``max_height_spread_m``; off by default: it refuses a 15 degree ramp (0.36-0.48 m).

A state is untraversable (foot cost ``inf``) when a foot is outside the map or over an
unknown (NaN) cost cell, a foot's cost is above ``cost_threshold`` (both the report), or a
relief rule above refuses it. *(Addition)* with ``foot_slack_m`` a foot's cost is the
cheapest cost within that distance (``slack_cost``): the step planner places feet, the
base-state feet only say where.

``cost`` is the vectorised form (any array shapes, one ``value_at`` call for all feet),
``cost_one`` the scalar form for per-state callbacks (OMPL's validity checker), 10x faster
than a numpy call on one state and equal to ``cost`` to rounding.
"""

from __future__ import annotations

import functools
import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import minimum_filter

from quadnav.errors import ConfigError, InputError, StageFailure
from quadnav.maps.grid_map import GridMap
from quadnav.maps.lattice_sampler import LatticeSampler, nan_outside
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.body.base import BODY_REJECTIONS


def wrap_angle(a):
    """Angle(s) wrapped to [-pi, pi) (floats or arrays)."""
    return (a + np.pi) % (2 * np.pi) - np.pi


def check_number(key: str, value, unit: str, minimum: float = 0.0, strict: bool = True) -> float:
    """``value`` as a float, or a ConfigError naming ``planner.body.<key>``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if not (math.isfinite(v) and (v > minimum if strict else v >= minimum)):
        bound = f"> {minimum:g}" if strict else f">= {minimum:g}"
        raise ConfigError(f"planner.body.{key}={value}: must be a finite number {bound} ({unit})")
    return v


@dataclass
class StateCostConfig:
    """The state-cost and validity keys every body planner shares (report Algorithm 2)."""

    w_g: float = 1.0  # the report's travelling weight (multiplies every step cost)
    step_weight: float = 1.0  # step cost per unit of weighted move length (metric below)
    w_x: float = 1.0  # metric weights of x, y (per m^2) and yaw (per rad^2)
    w_y: float = 1.0
    w_yaw: float = 1.0
    cost_threshold: float = 0.9  # a foot over a cost above this is untraversable
    foot_slack_m: float = 0.1  # a foot's cost: the cheapest cost within this of it (0: at it)
    max_height_spread_m: float | None = None  # feet's absolute height range limit (None: off)
    body_clearance_m: float | None = 0.4  # ground rise above the foot plane limit (None: off)
    max_leg_offset_m: float | None = 0.15  # reach test: a limb's vertical offset limit (None: off)
    torso_tilt_deg: float = 15.0  # the crawl's torso follows the foot plane up to this tilt
    w_side_slope: float = 2.0  # cost per tan^2 of the foot plane's roll across the heading
    w_roughness: float = 1.0  # cost of the reach test's need, per max_leg_offset_m

    def __post_init__(self) -> None:
        check_number("w_g", self.w_g, "weight", strict=False)
        check_number("step_weight", self.step_weight, "weight", strict=False)
        for key in ("w_x", "w_y", "w_yaw"):
            check_number(key, getattr(self, key), "metric weight", strict=False)
        check_number("cost_threshold", self.cost_threshold, "normalised cost", strict=False)
        check_number("foot_slack_m", self.foot_slack_m, "metres", strict=False)
        if self.max_height_spread_m is not None:
            check_number("max_height_spread_m", self.max_height_spread_m, "metres")
        if self.body_clearance_m is not None:
            check_number("body_clearance_m", self.body_clearance_m, "metres")
        if self.max_leg_offset_m is not None:
            check_number("max_leg_offset_m", self.max_leg_offset_m, "metres")
        tilt = check_number("torso_tilt_deg", self.torso_tilt_deg, "degrees", strict=False)
        if not tilt < 90.0:
            raise ConfigError(f"planner.body.torso_tilt_deg={tilt}: must be < 90 (degrees)")
        check_number("w_side_slope", self.w_side_slope, "weight", strict=False)
        check_number("w_roughness", self.w_roughness, "weight", strict=False)
        if self.w_roughness > 0 and self.max_leg_offset_m is None:
            raise ConfigError(
                f"planner.body.w_roughness={self.w_roughness} needs max_leg_offset_m (it is "
                "the roughness's unit); set w_roughness=0 or give max_leg_offset_m"
            )

    @property
    def metric(self) -> tuple[float, float, float]:
        return (self.w_x, self.w_y, self.w_yaw)

    def traversability(self, maps: TerrainMaps, base_state: np.ndarray) -> Traversability:
        return Traversability(
            maps,
            base_state,
            self.cost_threshold,
            self.max_height_spread_m,
            self.body_clearance_m,
            max_leg_offset_m=self.max_leg_offset_m,
            torso_tilt_deg=self.torso_tilt_deg,
            w_side_slope=self.w_side_slope,
            w_roughness=self.w_roughness,
            foot_slack_m=self.foot_slack_m,
        )


def _combine(op, arrays: list[np.ndarray]) -> np.ndarray:
    """``op`` (a binary ufunc) folded over the arrays into a new array."""
    out = op(arrays[0], arrays[1])
    if np.ndim(out) == 0:  # scalars: no buffer to fold into
        return functools.reduce(op, arrays)
    for a in arrays[2:]:
        op(out, a, out=out)
    return out


def slack_cost(cost: GridMap, slack_m: float) -> GridMap:
    """The cost map with each cell the cheapest known cost within ``slack_m`` (a square of
    that half-width; NaN where the whole square is unknown); the map itself for 0.

    The step planner puts each foot on the cheapest foothold near its base-state place
    (its successor radius is ~0.3 m), so a torso state whose foot falls in the 0.12 m
    keep-out band along a block face (the cost model's ``edge_clearance_m``) is not
    blocked: without the slack, every lattice row of torso states crossing a step puts a
    foot in the band, and the route turns 22.5 degrees to straddle it."""
    n = int(round(float(slack_m) / cost.resolution))
    if n < 1:
        return cost
    data = np.asarray(cost.data, dtype=np.float64)
    known = np.isfinite(data)
    low = minimum_filter(np.where(known, data, np.inf), size=2 * n + 1, mode="nearest")
    return cost.with_data(np.where(np.isfinite(low), low, np.nan))


def _dot(weights: list[float], arrays: list) -> np.ndarray:
    """``sum(w * a)`` over the weights and arrays (a new array; the arrays are unchanged)."""
    out = weights[0] * arrays[0]
    for w, a in zip(weights[1:], arrays[1:], strict=True):
        out = out + w * a
    return out


class Traversability:
    """Foot cost and validity of torso states on one set of maps (see the module docstring).

    Receives the TerrainMaps (``cost`` and ``height`` are read) and the ``(4, 2)`` base
    state; the thresholds are the planner's config. Raises ``InputError`` for a base state
    of the wrong shape.
    """

    def __init__(
        self,
        maps: TerrainMaps,
        base_state: np.ndarray,
        cost_threshold: float = 0.9,
        max_height_spread_m: float | None = None,
        body_clearance_m: float | None = None,
        max_leg_offset_m: float | None = None,
        torso_tilt_deg: float = 15.0,
        w_side_slope: float = 0.0,
        w_roughness: float = 0.0,
        foot_slack_m: float = 0.0,
    ) -> None:
        base = np.asarray(base_state, dtype=np.float64)
        if base.shape != (4, 2) or not np.all(np.isfinite(base)):
            raise InputError(f"base_state must be a finite (4, 2) array, got shape {base.shape}")
        self.base = base
        self.cost_map = slack_cost(maps.cost, foot_slack_m)
        self.height_map = maps.height
        self.cost_threshold = float(cost_threshold)
        self.max_spread = None if max_height_spread_m is None else float(max_height_spread_m)
        self.clearance = None if body_clearance_m is None else float(body_clearance_m)
        self.max_offset = None if max_leg_offset_m is None else float(max_leg_offset_m)
        self.tan_tilt = math.tan(math.radians(float(torso_tilt_deg)))
        self.w_side = float(w_side_slope)
        self.w_rough = float(w_roughness) if self.max_offset is not None else 0.0
        # ground points under the torso: its centre and halfway towards each foot
        self.body_pts = np.vstack([np.zeros((1, 2)), 0.5 * base])
        # the least-squares plane z = a + g_x u + g_y v of the four foot heights is a fixed
        # linear map of them (the feet always sit at the base state in the torso frame)
        design = np.column_stack([np.ones(4), base])
        fit = np.linalg.pinv(design)  # (3, 4): a, g_x, g_y
        self._fit = fit.tolist()
        # the plane's height under each torso point, as weights of the four foot heights
        self._under = (np.column_stack([np.ones(len(self.body_pts)), self.body_pts]) @ fit).tolist()
        self._relief_on = (
            self.max_offset is not None or self.w_side > 0 or self.clearance is not None
        )
        self._lists: tuple[list[float], list[float]] | None = None  # see _scalar_lists
        self._cost_frame = self._frame(self.cost_map)
        self._height_frame = self._frame(self.height_map)
        self._base_list = self.base.tolist()
        self._body_list = self.body_pts.tolist()

    @property
    def needs_height(self) -> bool:
        return self._relief_on or self.max_spread is not None

    def _relief(
        self, z: list, body_z: list | None = None, rules: dict | None = None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(untraversable, extra cost) of states whose four foot heights are the arrays
        ``z`` (limb order; NaN: untraversable) and, with ``body_clearance_m``, whose ground
        under the torso points is ``body_z`` (see the module docstring). ``rules``, when
        given, receives each rule's own mask under its BODY_REJECTIONS name."""
        gx = _dot(self._fit[1], z)
        gy = _dot(self._fit[2], z)
        bad = np.zeros(np.shape(z[0]), dtype=bool)
        extra = np.zeros(np.shape(z[0]))
        if self.max_spread is not None:
            spread = _combine(np.maximum, z) - _combine(np.minimum, z)
            rule = ~(spread <= self.max_spread)
            bad |= rule
            if rules is not None:
                rules["height_spread"] = rule
        if self.max_offset is not None:
            # the torso follows the plane up to the crawl's tilt; the rest of the tilt, and
            # the plane's twist, is what the limbs take up in height (mid-band torso)
            tilt = np.sqrt(gx * gx + gy * gy)
            with np.errstate(divide="ignore", invalid="ignore"):
                follow = np.minimum(1.0, self.tan_tilt / tilt)  # tilt 0: 1 (inf -> 1)
            ux, uy = follow * gx, follow * gy
            dz = [zi - ux * bx - uy * by for zi, (bx, by) in zip(z, self._base_list, strict=True)]
            need = 0.5 * (_combine(np.maximum, dz) - _combine(np.minimum, dz))
            rule = ~(need <= self.max_offset)  # NaN compares False
            bad |= rule
            if rules is not None:
                rules["reach"] = rule
            if self.w_rough > 0:
                extra += (self.w_rough / self.max_offset) * need
        if self.w_side > 0:
            extra += self.w_side * (gy * gy)
        if self.clearance is not None and body_z is not None:
            rise = _combine(
                np.maximum, [hb - _dot(w, z) for hb, w in zip(body_z, self._under, strict=True)]
            )
            rule = ~(rise <= self.clearance)
            bad |= rule
            if rules is not None:
                rules["body_clearance"] = rule
        return bad, extra

    # ---- vectorised -----------------------------------------------------------------------
    def feet(self, x, y, yaw) -> tuple[np.ndarray, np.ndarray]:
        """World x and y of the four feet, each of shape ``broadcast(x, y, yaw) + (4,)``."""
        return self._rotate(self.base, x, y, yaw)

    def _rotate(self, pts: np.ndarray, x, y, yaw) -> tuple[np.ndarray, np.ndarray]:
        x, y, yaw = (np.asarray(v, dtype=np.float64)[..., None] for v in (x, y, yaw))
        c, s = np.cos(yaw), np.sin(yaw)
        return x + c * pts[:, 0] - s * pts[:, 1], y + s * pts[:, 0] + c * pts[:, 1]

    def _heights(self, px: np.ndarray, py: np.ndarray) -> np.ndarray:
        """Nearest-cell height (NaN outside the map): no height borrowed across a box edge."""
        hm = self.height_map
        ny, nx = hm.shape
        ix = np.clip(np.rint((px - hm.origin[0]) / hm.resolution).astype(np.int64), 0, nx - 1)
        iy = np.clip(np.rint((py - hm.origin[1]) / hm.resolution).astype(np.int64), 0, ny - 1)
        return np.where(hm.contains(px, py), hm.data[iy, ix], np.nan)

    def cost(self, x, y, yaw) -> np.ndarray:
        """Foot cost (the cost map summed at the four feet, plus the relief terms) per state;
        ``inf``: untraversable."""
        fx, fy = self.feet(x, y, yaw)
        foot_cost = self.cost_map.value_at(fx, fy, outside=np.nan)
        bad = ~np.all(foot_cost <= self.cost_threshold, axis=-1)  # NaN compares False
        total = foot_cost.sum(axis=-1)
        if self.needs_height:
            hz = self._heights(fx, fy)
            body_z = None
            if self.clearance is not None:
                bx, by = self._rotate(self.body_pts, x, y, yaw)
                zb = self._heights(bx, by)
                body_z = [zb[..., p] for p in range(zb.shape[-1])]
            rb, extra = self._relief([hz[..., i] for i in range(4)], body_z)
            bad |= rb
            total = total + extra
        return np.where(bad, np.inf, total)

    def reasons(self, x, y, yaw) -> np.ndarray:
        """Why each state is untraversable: an index into ``BODY_REJECTIONS`` (the first rule
        that refuses it, in that order: region (a point off the map), unknown, cost,
        height_spread, reach, body_clearance), -1 for a traversable state. The rules are
        ``cost``'s, on arrays of any shape; the planners call it on the few states they
        turned down, after the search."""
        fx, fy = self.feet(x, y, yaw)
        foot_cost = self.cost_map.value_at(fx, fy, outside=np.nan)
        off = ~self.cost_map.contains(fx, fy).all(axis=-1)
        unknown = np.isnan(foot_cost).any(axis=-1)
        code = np.full(unknown.shape, -1, dtype=np.int64)
        found = [("cost", ~np.all(foot_cost <= self.cost_threshold, axis=-1))]
        if self.needs_height:
            hz = self._heights(fx, fy)
            off |= ~self.height_map.contains(fx, fy).all(axis=-1)
            unknown |= np.isnan(hz).any(axis=-1)
            body_z = None
            if self.clearance is not None:
                bx, by = self._rotate(self.body_pts, x, y, yaw)
                zb = self._heights(bx, by)
                off |= ~self.height_map.contains(bx, by).all(axis=-1)
                unknown |= np.isnan(zb).any(axis=-1)
                body_z = [zb[..., p] for p in range(zb.shape[-1])]
            rules: dict = {}
            self._relief([hz[..., i] for i in range(4)], body_z, rules)
            found += [(name, rules[name]) for name in BODY_REJECTIONS if name in rules]
        # the last assignment wins: write the rules in reverse order of precedence
        for name, mask in [("region", off), ("unknown", unknown), *found][::-1]:
            code[mask] = BODY_REJECTIONS.index(name)
        return code

    def count_reasons(self, x, y, yaw, counts: dict) -> dict:
        """Add to ``counts`` (BODY_REJECTIONS names) one per untraversable state of the
        arrays ``x, y, yaw``, under its ``reasons``; returns ``counts``."""
        code = self.reasons(x, y, yaw).ravel()
        n = np.bincount(code[code >= 0], minlength=len(BODY_REJECTIONS))
        for name, k in zip(BODY_REJECTIONS, n.tolist(), strict=True):
            counts[name] = counts.get(name, 0) + k
        return counts

    def yaw_symmetry(self, n_yaw: int) -> int:
        """The largest ``s`` of 4 and 2 that divides ``n_yaw`` such that turning the four
        feet by ``360 / s`` degrees lands each on a foot: every rule here then gives the
        state ``(x, y, yaw)`` and ``(x, y, yaw + 360 / s)`` the same cost (the feet are the
        same points, and the torso points are the centre and halfway to the feet). 1 when
        the footprint has no such symmetry. The side-slope cost (the plane's roll across the
        heading) is the same a half turn apart but not a quarter turn apart, so with it on
        only 2 qualifies."""
        for s in (4, 2) if self.w_side == 0 else (2,):
            if n_yaw % s:
                continue
            a = 2 * math.pi / s
            turned = self.base @ np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
            gap = np.linalg.norm(turned[:, None, :] - self.base[None, :, :], axis=-1).min(axis=1)
            if gap.max() < 1e-9:
                return s
        return 1

    def _yaw_fold(self, yaws: np.ndarray) -> int:
        """``yaw_symmetry`` when ``yaws`` are a full turn in even steps (so yaw ``k`` and
        ``k + n / s`` are a symmetry apart), else 1."""
        n = len(yaws)
        if n < 2:
            return 1
        step = 2 * np.pi / n
        if np.abs(wrap_angle(np.diff(yaws) - step)).max() > 1e-9:
            return 1
        return self.yaw_symmetry(n)

    def footprint_region(
        self, region: tuple, yaws: np.ndarray
    ) -> tuple[float, float, float, float]:
        """``region`` (xmin, ymin, xmax, ymax) shrunk to where a state at one of ``yaws`` can
        have all four feet on the cost map: outside it, every such state is untraversable
        (rule 1), so a planner's lattice need not reach there."""
        ox, oy = self._offsets(self.base, yaws)  # (K, 4) foot offsets
        xmin, ymin, xmax, ymax = self.cost_map.bounds
        h = 0.5 * self.cost_map.resolution
        tol = 1e-9  # keep states exactly on the edge
        return (
            max(region[0], xmin - h + float((-ox.min(axis=1)).min()) - tol),
            max(region[1], ymin - h + float((-oy.min(axis=1)).min()) - tol),
            min(region[2], xmax + h - float(ox.max(axis=1).min()) + tol),
            min(region[3], ymax + h - float(oy.max(axis=1).min()) + tol),
        )

    def cost_grid(self, xs: np.ndarray, ys: np.ndarray, yaws: np.ndarray) -> np.ndarray:
        """``cost`` of every state of the lattice ``xs`` x ``ys`` x ``yaws``: ``(n_yaw, ny, nx)``.

        Equal to ``cost`` on the meshgrid (to rounding), but much faster: for one yaw and
        one foot the feet sit on a shifted copy of the x-y lattice, so the lookups are
        strided views of the maps when the lattice steps are whole cells (``LatticeSampler``)
        and 1-D outer sums of indices otherwise. When ``yaws`` turn full circle in even steps
        and the footprint is symmetric (``yaw_symmetry``), the yaws a symmetry apart share
        one computation.
        """
        xs, ys = np.asarray(xs, np.float64), np.asarray(ys, np.float64)
        yaws = np.asarray(yaws, np.float64).reshape(-1)
        fold = self._yaw_fold(yaws)
        if fold > 1:
            q = len(yaws) // fold
            return np.tile(self.cost_grid(xs, ys, yaws[:q]), (fold, 1, 1))
        maps = (self.cost_map, self.height_map)
        if all(LatticeSampler.fits(m, xs, ys) for m in maps):
            return self._cost_grid_strided(xs, ys, yaws)
        out = np.empty((len(yaws), len(ys), len(xs)))
        # several yaws per numpy call, in chunks of ~2M cells so memory stays small
        per_yaw = len(self.base) * len(ys) * len(xs)
        chunk = max(1, 120_000 // max(per_yaw, 1))
        for k0 in range(0, len(yaws), chunk):
            out[k0 : k0 + chunk] = self._cost_chunk(xs, ys, yaws[k0 : k0 + chunk])
        return out

    def _cost_grid_strided(self, xs, ys, yaws) -> np.ndarray:
        """``cost_grid`` when the lattice steps are whole map cells: strided map views.

        Lookups outside a map are not masked one by one: a state with any point outside
        (a foot off the cost map, a foot or torso point off the height map when the height
        rules are on) is untraversable, so the runs of states inside are intersected and
        everything outside them is set to ``inf`` once."""
        reach = float(np.abs(self.base).max()) * math.sqrt(2.0)
        cost = LatticeSampler(self.cost_map, xs, ys, reach)
        height = LatticeSampler(self.height_map, xs, ys, reach) if self.needs_height else None
        feet_x, feet_y = self._offsets(self.base, yaws)  # (K, 4)
        runs = [cost.inside(feet_x, feet_y)]  # (K, 4 feet, 4)
        if height is not None:
            runs.append(height.inside(feet_x, feet_y))
        if self.clearance is not None:
            body_x, body_y = self._offsets(self.body_pts, yaws)
            runs.append(height.inside(body_x, body_y))
        runs = np.concatenate(runs, axis=1)
        # the states with every lookup inside the maps: one run of rows and columns per yaw
        j0, i0 = runs[..., 0].max(axis=1), runs[..., 2].max(axis=1)
        j1, i1 = np.maximum(runs[..., 1].min(axis=1), j0), np.maximum(runs[..., 3].min(axis=1), i0)
        out = np.empty((len(yaws), len(ys), len(xs)))
        for k in range(len(yaws)):
            feet = list(zip(feet_x[k].tolist(), feet_y[k].tolist(), strict=True))
            v = [cost.bilinear(ox, oy, masked=False) for ox, oy in feet]
            total, worst = v[0].copy(), v[0].copy()
            for vf in v[1:]:
                total += vf
                np.maximum(worst, vf, out=worst)  # NaN propagates
            bad = ~(worst <= self.cost_threshold)  # NaN compares False
            if height is not None:
                z = [height.nearest(ox, oy, masked=False) for ox, oy in feet]
                body_z = None
                if self.clearance is not None:
                    body = zip(body_x[k].tolist(), body_y[k].tolist(), strict=True)
                    body_z = [height.nearest(ox, oy, masked=False) for ox, oy in body]
                rb, extra = self._relief(z, body_z)
                bad |= rb
                total += extra
            total[bad] = np.inf
            out[k] = nan_outside(total, (j0[k], j1[k], i0[k], i1[k]), np.inf)
        return out

    @staticmethod
    def _offsets(pts: np.ndarray, yaws) -> tuple[np.ndarray, np.ndarray]:
        """World x and y offsets ``(K, P)`` of the body-frame points ``pts`` (P, 2) turned to
        each of the yaws ``(K,)``."""
        yaws = np.asarray(yaws, np.float64).reshape(-1, 1)
        c, s = np.cos(yaws), np.sin(yaws)
        return c * pts[:, 0] - s * pts[:, 1], s * pts[:, 0] + c * pts[:, 1]

    def _points(self, pts: np.ndarray, xs, ys, yaws) -> tuple[np.ndarray, np.ndarray]:
        """x ``(K*P, nx)``, y ``(K*P, ny)`` of the body-frame points ``pts`` (P, 2) at each yaw."""
        ox, oy = self._offsets(pts, yaws)
        return xs + ox.reshape(-1, 1), ys + oy.reshape(-1, 1)

    def _cost_chunk(self, xs, ys, yaws) -> np.ndarray:
        k, f, ny, nx = len(yaws), len(self.base), len(ys), len(xs)
        fx, fy = self._points(self.base, xs, ys, yaws)
        v = self._bilinear_grid(fx, fy).reshape(k, f, ny, nx)
        bad = ~np.all(v <= self.cost_threshold, axis=1)  # NaN compares False
        total = v.sum(axis=1)
        if self.needs_height:
            z = self._height_grid(fx, fy).reshape(k, f, ny, nx)
            body_z = None
            if self.clearance is not None:
                bx, by = self._points(self.body_pts, xs, ys, yaws)
                zb = self._height_grid(bx, by).reshape(k, len(self.body_pts), ny, nx)
                body_z = [zb[:, p] for p in range(len(self.body_pts))]
            rb, extra = self._relief([z[:, i] for i in range(f)], body_z)
            bad |= rb
            total += extra
        return np.where(bad, np.inf, total)

    def _axis(self, grid, v: np.ndarray, axis: int) -> tuple[np.ndarray, np.ndarray]:
        """Per-axis (fractional index clipped as in value_at, inside-the-map mask)."""
        lo, hi = grid.bounds[axis], grid.bounds[axis + 2]
        h = 0.5 * grid.resolution
        n = grid.shape[1 - axis]
        f = np.clip((v - grid.origin[axis]) / grid.resolution, 0.0, n - 1.0)
        return f, (v >= lo - h) & (v <= hi + h)

    @staticmethod
    def _flat_index(data: np.ndarray, iy: np.ndarray, ix: np.ndarray) -> np.ndarray:
        """Flat indices of the cells ``data[iy[p, j], ix[p, i]]``: ``(P, ny, nx)``."""
        return (iy * data.shape[1])[:, :, None] + ix[:, None, :]

    @staticmethod
    def _take(data: np.ndarray, flat_index: np.ndarray, shift: int = 0) -> np.ndarray:
        """The cells at ``flat_index + shift`` (one flat gather; the shift is a view's start,
        so the neighbouring corners of a bilinear lookup need no index arithmetic)."""
        return np.take(data.ravel()[shift:], flat_index)

    @staticmethod
    def _mask(v: np.ndarray, inx: np.ndarray, iny: np.ndarray) -> np.ndarray:
        if inx.all() and iny.all():
            return v
        return np.where(iny[:, :, None] & inx[:, None, :], v, np.nan)

    def _bilinear_grid(self, fx_w: np.ndarray, fy_w: np.ndarray) -> np.ndarray:
        """Bilinear cost at (fx_w[p, i], fy_w[p, j]): ``(P, ny, nx)``, value_at's maths."""
        cm = self.cost_map
        ny, nx = cm.shape
        fx, inx = self._axis(cm, fx_w, 0)
        fy, iny = self._axis(cm, fy_w, 1)
        ix0 = np.minimum(np.floor(fx).astype(np.int64), nx - 2)
        iy0 = np.minimum(np.floor(fy).astype(np.int64), ny - 2)
        tx, ty = (fx - ix0)[:, None, :], (fy - iy0)[:, :, None]
        at = self._flat_index(cm.data, iy0, ix0)  # ix0 <= nx - 2, iy0 <= ny - 2: in the map
        v00, v01 = self._take(cm.data, at), self._take(cm.data, at, 1)
        v10, v11 = self._take(cm.data, at, nx), self._take(cm.data, at, nx + 1)
        v = (v00 * (1 - tx) + v01 * tx) * (1 - ty) + (v10 * (1 - tx) + v11 * tx) * ty
        return self._mask(v, inx, iny)

    def _height_grid(self, px: np.ndarray, py: np.ndarray) -> np.ndarray:
        """Nearest-cell height at the points (px[p, i], py[p, j]): ``(P, ny, nx)``."""
        hm = self.height_map
        ny, nx = hm.shape
        _, inx = self._axis(hm, px, 0)
        _, iny = self._axis(hm, py, 1)
        ix = np.clip(np.rint((px - hm.origin[0]) / hm.resolution).astype(np.int64), 0, nx - 1)
        iy = np.clip(np.rint((py - hm.origin[1]) / hm.resolution).astype(np.int64), 0, ny - 1)
        return self._mask(self._take(hm.data, self._flat_index(hm.data, iy, ix)), inx, iny)

    # ---- scalar ---------------------------------------------------------------------------
    def _scalar_lists(self) -> tuple[list[float], list[float]]:
        """The cost and height cells as flat Python lists (indexed ~5x faster than numpy
        items), made on the first scalar query: the vectorised paths never need them."""
        if self._lists is None:
            self._lists = (
                np.asarray(self.cost_map.data, dtype=np.float64).ravel().tolist(),
                np.asarray(self.height_map.data, dtype=np.float64).ravel().tolist(),
            )
        return self._lists

    def cost_one(self, x: float, y: float, yaw: float, counts: dict | None = None) -> float:
        """``cost`` for one state, in plain Python (the OMPL callbacks call it per state).

        ``counts``, when given, gets one added under the BODY_REJECTIONS name of the rule
        that refuses an untraversable state (``reasons``' order); a traversable state costs
        nothing extra."""
        if self._lists is None:
            self._scalar_lists()
        c, s = math.cos(yaw), math.sin(yaw)
        total = 0.0
        zs = []
        for bx, by in self._base_list:
            px, py = x + c * bx - s * by, y + s * bx + c * by
            v = self._bilinear_one(px, py)
            if not v <= self.cost_threshold:  # NaN, outside or too costly
                if counts is not None:
                    self._count(counts, self._foot_reason(x, y, c, s), x, y, c, s)
                return math.inf
            total += v
            zs.append(self._height_one(px, py))
        if not (self._relief_on or self.max_spread is not None):
            return total
        z_sum = zs[0] + zs[1] + zs[2] + zs[3]
        if z_sum != z_sum:  # a foot over unknown height (max and min below would skip a NaN)
            if counts is not None:
                self._count(counts, self._height_reason(self._base_list, x, y, c, s), x, y, c, s)
            return math.inf
        if self.max_spread is not None and not max(zs) - min(zs) <= self.max_spread:
            if counts is not None:
                self._count(counts, "height_spread", x, y, c, s)
            return math.inf
        fit = self._fit
        gx = sum(w * z for w, z in zip(fit[1], zs, strict=True))
        gy = sum(w * z for w, z in zip(fit[2], zs, strict=True))
        if self.max_offset is not None:
            tilt = math.sqrt(gx * gx + gy * gy)
            follow = min(1.0, self.tan_tilt / tilt) if tilt > 0 else 1.0
            ux, uy = follow * gx, follow * gy
            dz = [z - ux * bx - uy * by for z, (bx, by) in zip(zs, self._base_list, strict=True)]
            need = 0.5 * (max(dz) - min(dz))
            if not need <= self.max_offset:  # NaN compares False
                if counts is not None:
                    self._count(counts, "reach", x, y, c, s)
                return math.inf
            total += (self.w_rough / self.max_offset) * need
        total += self.w_side * gy * gy
        if self.clearance is not None:
            for (bx, by), w in zip(self._body_list, self._under, strict=True):
                z = self._height_one(x + c * bx - s * by, y + s * bx + c * by)
                plane = sum(wi * zi for wi, zi in zip(w, zs, strict=True))
                if not z - plane <= self.clearance:
                    if counts is not None:  # (a torso point off or over unknown height first)
                        self._count(counts, "body_clearance", x, y, c, s)
                    return math.inf
        return total

    def _count(self, counts: dict, why: str, x: float, y: float, c: float, s: float) -> None:
        """Add one to ``counts[why]``, or to ``region``/``unknown`` when body clearance is on
        and a torso point of the state is off or over unknown height: ``reasons`` ranks
        those first, and ``cost_one`` refuses a foot before it looks at the torso points."""
        if self.clearance is not None and why not in ("region", "unknown"):
            for bx, by in self._body_list:
                z = self._height_one(x + c * bx - s * by, y + s * bx + c * by)
                if z != z:
                    why = self._height_reason(self._body_list, x, y, c, s)
                    break
        elif self.clearance is not None and why == "unknown":
            why = self._height_reason(self._body_list, x, y, c, s)  # a torso point off: region
        counts[why] += 1

    def _foot_reason(self, x: float, y: float, c: float, s: float) -> str:
        """Why ``cost_one`` refused a foot of the state: ``region`` when a foot is off the
        maps, else ``unknown`` when one is over NaN cost or height, else ``cost``
        (``cost_one`` stops at the first foot it refuses; ``reasons`` ranks in this order)."""
        why = "cost"
        height = self.needs_height
        for bx, by in self._base_list:
            px, py = x + c * bx - s * by, y + s * bx + c * by
            if self._off(self._cost_frame, px, py) or (
                height and self._off(self._height_frame, px, py)
            ):
                return "region"
            v = self._bilinear_one(px, py)
            z = self._height_one(px, py) if height else 0.0
            if v != v or z != z:
                why = "unknown"
        return why

    def _height_reason(self, pts: list, x: float, y: float, c: float, s: float) -> str:
        """``region`` when one of the body-frame points ``pts`` of the state is off the
        height map, else ``unknown`` (one of them is over NaN height)."""
        for bx, by in pts:
            if self._off(self._height_frame, x + c * bx - s * by, y + s * bx + c * by):
                return "region"
        return "unknown"

    @staticmethod
    def _off(frame: tuple, px: float, py: float) -> bool:
        """Whether (px, py) lies off the grid of ``frame`` (``_frame``'s tuple)."""
        xlo, xhi, ylo, yhi = frame[5:]
        return not (xlo <= px <= xhi and ylo <= py <= yhi)

    @staticmethod
    def _frame(grid) -> tuple[float, float, float, int, int, float, float, float, float]:
        """(origin x, origin y, resolution, nx, ny, x lo, x hi, y lo, y hi) as plain numbers."""
        xmin, ymin, xmax, ymax = grid.bounds
        h = 0.5 * grid.resolution
        ny, nx = grid.shape
        ox, oy = grid.origin
        return ox, oy, grid.resolution, nx, ny, xmin - h, xmax + h, ymin - h, ymax + h

    def _bilinear_one(self, px: float, py: float) -> float:
        ox, oy, res, nx, ny, xlo, xhi, ylo, yhi = self._cost_frame
        if not (xlo <= px <= xhi and ylo <= py <= yhi):
            return math.nan
        fx = min(max((px - ox) / res, 0.0), nx - 1.0)
        fy = min(max((py - oy) / res, 0.0), ny - 1.0)
        ix0, iy0 = min(int(fx), nx - 2), min(int(fy), ny - 2)  # fx, fy >= 0: int() is floor
        tx, ty = fx - ix0, fy - iy0
        d, k = self._lists[0], iy0 * nx + ix0
        v00, v01, v10, v11 = d[k], d[k + 1], d[k + nx], d[k + nx + 1]
        return (v00 * (1 - tx) + v01 * tx) * (1 - ty) + (v10 * (1 - tx) + v11 * tx) * ty

    def _height_one(self, px: float, py: float) -> float:
        ox, oy, res, nx, ny, xlo, xhi, ylo, yhi = self._height_frame
        if not (xlo <= px <= xhi and ylo <= py <= yhi):
            return math.nan
        ix = min(max(round((px - ox) / res), 0), nx - 1)
        iy = min(max(round((py - oy) / res), 0), ny - 1)
        return self._lists[1][iy * nx + ix]

    def why_untraversable(self, x: float, y: float, yaw: float) -> str:
        """A short reason a state is untraversable (for invalid_start / invalid_goal messages)."""
        fx, fy = self.feet(x, y, yaw)
        foot_cost = self.cost_map.value_at(fx, fy, outside=np.nan)
        if not np.all(self.cost_map.contains(fx, fy)):
            return "a foot is outside the map"
        if np.any(np.isnan(foot_cost)):
            return "a foot is over unknown terrain (NaN cost)"
        if np.any(foot_cost > self.cost_threshold):
            worst = float(np.max(foot_cost))
            return f"a foot's cost {worst:.3g} exceeds cost_threshold={self.cost_threshold}"
        hz = self._heights(fx, fy)
        if np.any(np.isnan(hz)):
            return "a foot is over unknown height"
        spread = float(np.max(hz) - np.min(hz))
        if self.max_spread is not None and not spread <= self.max_spread:
            return (
                f"the feet's heights spread {spread:.3g} m > max_height_spread_m={self.max_spread}"
            )
        if self.max_offset is not None:
            zs = hz.tolist()
            gx = sum(w * z for w, z in zip(self._fit[1], zs, strict=True))
            gy = sum(w * z for w, z in zip(self._fit[2], zs, strict=True))
            tilt = math.sqrt(gx * gx + gy * gy)
            follow = min(1.0, self.tan_tilt / tilt) if tilt > 0 else 1.0
            dz = [
                z - follow * (gx * bx + gy * by)
                for z, (bx, by) in zip(zs, self._base_list, strict=True)
            ]
            need = 0.5 * (max(dz) - min(dz))
            if not need <= self.max_offset:
                return (
                    f"a limb would be {need:.3g} m off its nominal height at the crawl's torso "
                    f"height (the feet's plane tilts {math.degrees(math.atan(tilt)):.1f} deg, "
                    f"the torso follows up to {math.degrees(math.atan(self.tan_tilt)):.1f}) "
                    f"> max_leg_offset_m={self.max_offset}"
                )
        if self.clearance is not None:
            return (
                f"the ground under the torso rises more than body_clearance_m={self.clearance} "
                "above the feet's plane"
            )
        return "traversable"

    def check_endpoints(self, start: tuple, goal: tuple, t0: float) -> np.ndarray:
        """The foot costs of ``start`` and ``goal``; raises ``StageFailure`` (``invalid_start``
        / ``invalid_goal``) naming why a pose's feet are untraversable. ``t0`` is the plan's
        start time, for ``hl_search_s``."""
        ends = np.array([start, goal], dtype=np.float64)
        end_cost = self.cost(ends[:, 0], ends[:, 1], ends[:, 2])
        names = ("invalid_start", "invalid_goal")
        for status, pose, c in zip(names, (start, goal), end_cost, strict=True):
            if not math.isfinite(c):
                raise StageFailure(
                    status,
                    f"the {status.split('_')[1]} pose {list(pose)} is untraversable: "
                    f"{self.why_untraversable(*pose)}",
                    hl_search_s=time.perf_counter() - t0,
                    hl_expansions=0,
                    body_rejections=self.count_reasons(*pose, dict.fromkeys(BODY_REJECTIONS, 0)),
                )
        return end_cost


def path_cost(
    trav: Traversability,
    poses: np.ndarray,
    w_g: float = 1.0,
    step_weight: float = 1.0,
    metric: tuple[float, float, float] = (1.0, 1.0, 1.0),
) -> float:
    """The A* cost of a pose sequence: sum over moves of ``w_g * (foot cost of the new
    state + step_weight * weighted move length)`` (weights ``metric`` = w_x, w_y, w_yaw).

    Both planners report their path's cost with this, so their costs compare directly.
    """
    poses = np.asarray(poses, dtype=np.float64)
    if len(poses) < 2:
        return 0.0
    d = np.diff(poses, axis=0)
    d[:, 2] = wrap_angle(d[:, 2])
    w = np.asarray(metric, dtype=np.float64)
    step = np.sqrt((w * d * d).sum(axis=1))
    return float(
        w_g * (trav.cost(poses[1:, 0], poses[1:, 1], poses[1:, 2]) + step_weight * step).sum()
    )
