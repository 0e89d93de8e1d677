"""The report's foothold cost map (``costmap=report``, section 2.2), as array operations.

Per cell the slope in degrees along x and y is the report's regression
``slope = a * atan(b * grad_scale * grad)`` (a = 57.352, b = 99.36). Over a square window
the width of the end effector (``foot_width``) three heuristics are computed:

- **slope**: the mean x and y slope over the window, ignoring cells steeper than
  ``edge_slope_deg`` (those are edges of platforms and boxes, "outside the scope of the
  heuristic"); cost = sum over x and y of ``max(|mean slope| - max_slope_deg, 0)`` (degrees).
- **slope difference**: the cumulative |slope - window mean slope| over the window's cells,
  x plus y (degrees). Near the border or NaN cells the mean over the known cells is scaled
  to the full window, so the border is not cheaper than the interior.
- **step height** (the author's published code, and traversability stacks such as
  ``elevation_mapping``): ``max(height range in the window - critical_step, 0)`` (metres);
  weight 0 by default.

The weighted sum is normalised by its maximum (all zeros when the maximum is 0: a
cost-free world), then averaged over a ``box_size`` square.

Windows are the odd number of cells nearest to the width (at least 3). The result is NaN
where the height is NaN; NaN cells are left out of every window.

**Edge keep-out** (an addition): a foothold next to a block face lets the swinging foot's
sphere cut into the face at lift-off or touch-down (the report's cost accepted footholds
1-5 cm from a face: the box average dilutes the edge's cost). Cells within
``edge_clearance_m`` of a face (two neighbouring cells whose heights differ by more than
``edge_step_m``) cost 1, so the scatter list and the body planner keep the foot's centre at
least a foot radius plus a margin away (robosimian: 0.05 + 0.01 m). 0 turns it off.
"""

from __future__ import annotations

import numpy as np
from scipy.ndimage import distance_transform_edt, maximum_filter, minimum_filter, uniform_filter

from quadnav.errors import ConfigError
from quadnav.maps.cost import CostModel
from quadnav.maps.grid_map import GridMap


def window_cells(width: float, resolution: float) -> int:
    """The odd number of cells (>= 3) nearest to ``width`` metres."""
    n = 2 * int(np.floor((width / resolution - 1.0) / 2.0 + 0.5)) + 1
    return max(3, n)


def window_fraction(valid: np.ndarray, size: int) -> np.ndarray:
    """Fraction of each ``size`` square (zero padded outside the map) whose cells are valid."""
    if valid.all():
        # separable and cheap: the 1-D fractions of rows and columns multiplied
        ny, nx = valid.shape
        fy = uniform_filter(np.ones(ny), size=size, mode="constant", cval=0.0)
        fx = uniform_filter(np.ones(nx), size=size, mode="constant", cval=0.0)
        return np.outer(fy, fx)
    return uniform_filter(valid.astype(np.float64), size=size, mode="constant", cval=0.0)


def nan_window_mean(
    values: np.ndarray, valid: np.ndarray, size: int, fraction: np.ndarray | None = None
) -> np.ndarray:
    """Mean of ``values`` over the valid cells of each ``size`` square; NaN where none is valid."""
    v = np.where(valid, values, 0.0)
    total = uniform_filter(v, size=size, mode="constant", cval=0.0)
    return _ratio(total, window_fraction(valid, size) if fraction is None else fraction)


# Heuristic values below this are rounding noise, not cost: the slope-difference sums run in
# float32 (half the memory traffic), so a plane's differences come out ~1e-5 degrees rather
# than 0, and normalising noise by its own maximum would turn it into cost 1. 1e-3 degrees
# (or mm) is far below anything that matters for a foothold.
NOISE_FLOOR = 1e-3
_TINY = 1e-20  # degrees: flushed to 0 before the float32 window sums (see _cumulative_difference)


def _ratio(total: np.ndarray, count: np.ndarray) -> np.ndarray:
    """total / count, NaN where the count is 0 (no known cell in the window)."""
    if count.min() > 1e-9:  # the usual case: every window holds a known cell
        return total / count
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 1e-9, total / np.maximum(count, 1e-12), np.nan)


def _nan_to_zero(a: np.ndarray, known_everywhere: bool) -> np.ndarray:
    return a if known_everywhere else np.where(np.isnan(a), 0.0, a)


def _cumulative_difference(
    s0: np.ndarray, count: np.ndarray, mean: np.ndarray, n: int
) -> np.ndarray:
    """Sum over each n x n window of |s - window mean| over its known cells, scaled to n * n cells.

    ``s0`` is the slope with unknown cells (and the padding outside the map) set to 0, so each
    unknown cell adds exactly |mean|; that is subtracted instead of masking every shift.
    ``count`` is the window's fraction of known cells (a ``uniform_filter`` of the mask).
    """
    r = n // 2
    ny, nx = s0.shape
    padded = np.pad(s0.astype(np.float32), r, mode="constant", constant_values=0.0)
    mean32 = mean.astype(np.float32)
    # A plane's box-filter means are ~1e-40 instead of 0: subnormal floats, which x86 does
    # arithmetic on ~5x slower. Far below NOISE_FLOOR, so flush them to 0 first.
    padded[np.abs(padded) < _TINY] = 0.0
    mean32[np.abs(mean32) < _TINY] = 0.0
    total = np.zeros(s0.shape, dtype=np.float32)
    tmp = np.empty_like(total)
    # n * n shifted whole-map operations (25 at the defaults), not a loop per cell
    for dy in range(n):
        for dx in range(n):
            np.subtract(padded[dy : dy + ny, dx : dx + nx], mean32, out=tmp)
            np.abs(tmp, out=tmp)
            total += tmp
    cells = n * n
    known_cells = count * cells
    total = total.astype(np.float64) - (cells - known_cells) * np.abs(mean)
    with np.errstate(invalid="ignore", divide="ignore"):
        scaled = np.where(known_cells > 0.5, total * cells / np.maximum(known_cells, 1e-12), 0.0)
    return np.maximum(scaled, 0.0)


class ReportCostModel(CostModel):
    """The report's slope + slope-difference cost (+ step height), normalised, box averaged."""

    def __init__(
        self,
        a: float = 57.352,
        b: float = 99.36,
        grad_scale: float = 0.01,
        foot_width: float = 0.1,
        max_slope_deg: float = 20.0,
        edge_slope_deg: float = 60.0,
        critical_step: float = 0.05,
        slope_weight: float = 1.0,
        slope_difference_weight: float = 1.0,
        step_weight: float = 0.0,
        box_size: float = 0.2,
        edge_step_m: float = 0.05,
        edge_clearance_m: float = 0.06,
    ) -> None:
        values = dict(
            a=a,
            b=b,
            grad_scale=grad_scale,
            foot_width=foot_width,
            max_slope_deg=max_slope_deg,
            edge_slope_deg=edge_slope_deg,
            critical_step=critical_step,
            slope_weight=slope_weight,
            slope_difference_weight=slope_difference_weight,
            step_weight=step_weight,
            box_size=box_size,
            edge_step_m=edge_step_m,
            edge_clearance_m=edge_clearance_m,
        )
        for key, value in values.items():
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise ConfigError(f"costmap.{key}={value!r}: must be a number") from None
            if not np.isfinite(number):
                raise ConfigError(f"costmap.{key}={value!r}: must be finite")
            values[key] = number
        for key in ("a", "b", "grad_scale", "foot_width", "box_size", "edge_step_m"):
            if values[key] <= 0:
                raise ConfigError(f"costmap.{key}={values[key]:g}: must be > 0")
        for key in (
            "max_slope_deg",
            "critical_step",
            "slope_weight",
            "slope_difference_weight",
            "step_weight",
            "edge_clearance_m",
        ):
            if values[key] < 0:
                raise ConfigError(f"costmap.{key}={values[key]:g}: must be >= 0")
        if not values["max_slope_deg"] < values["edge_slope_deg"]:
            raise ConfigError(
                f"costmap.edge_slope_deg={values['edge_slope_deg']:g}: must be above "
                f"costmap.max_slope_deg={values['max_slope_deg']:g}"
            )
        for key, number in values.items():
            setattr(self, key, number)

    def slope_deg(self, grad: np.ndarray) -> np.ndarray:
        """The report's slope (degrees) of a gradient: ``a * atan(b * grad_scale * grad)``."""
        return self.a * np.arctan(self.b * self.grad_scale * grad)

    def heuristics(
        self,
        height: GridMap,
        gradient: GridMap,
        which: tuple[str, ...] = ("slope", "slope_difference", "step"),
    ) -> dict[str, np.ndarray]:
        """The raw (unweighted, unnormalised) heuristics per cell, for the names in ``which``.

        ``slope`` and ``slope_difference`` are in degrees (x plus y), ``step`` in metres.
        """
        h = np.asarray(height.data, dtype=np.float64)
        if gradient.layers != ("x", "y") or gradient.shape != height.shape:
            raise ValueError(
                "cost needs a gradient map with layers ('x', 'y') on the height grid "
                f"{height.shape}, got layers {gradient.layers} on {gradient.shape}"
            )
        n = window_cells(self.foot_width, height.resolution)
        out: dict[str, np.ndarray] = {}
        if "slope" in which:
            out["slope"] = np.zeros_like(h)
        if "slope_difference" in which:
            out["slope_difference"] = np.zeros_like(h)
        for axis in range(2):
            if not ({"slope", "slope_difference"} & set(which)):
                break
            s = self.slope_deg(np.asarray(gradient.data[..., axis], dtype=np.float64))
            known = np.isfinite(s)
            everywhere = bool(known.all())
            s0 = s if everywhere else np.where(known, s, 0.0)
            count = window_fraction(known, n)
            mean = _ratio(uniform_filter(s0, size=n, mode="constant", cval=0.0), count)
            if "slope" in which:
                # inclines only: cells steeper than the cut-off are edges, left out of the mean
                gentle = known & (np.abs(s) <= self.edge_slope_deg)
                mean_gentle = (
                    mean if np.array_equal(gentle, known) else nan_window_mean(s, gentle, n)
                )
                mean_gentle = np.where(np.isnan(mean_gentle), 0.0, mean_gentle)
                out["slope"] += np.maximum(np.abs(mean_gentle) - self.max_slope_deg, 0.0)
            if "slope_difference" in which:
                out["slope_difference"] += _cumulative_difference(
                    s0, count, _nan_to_zero(mean, everywhere), n
                )
        if "step" in which:
            out["step"] = self._step_height(h, n)
        return out

    def _step_height(self, h: np.ndarray, n: int) -> np.ndarray:
        known = np.isfinite(h)
        top = maximum_filter(np.where(known, h, -np.inf), size=n, mode="nearest")
        bottom = minimum_filter(np.where(known, h, np.inf), size=n, mode="nearest")
        with np.errstate(invalid="ignore"):
            span = np.where(np.isfinite(top) & np.isfinite(bottom), top - bottom, 0.0)
        return np.maximum(span - self.critical_step, 0.0)

    def build(self, height: GridMap, gradient: GridMap) -> GridMap:
        """The cost map (GridMap ``cost``, values in [0, 1], NaN where the height is NaN)."""
        known = np.isfinite(np.asarray(height.data, dtype=np.float64))
        weights = {
            "slope": self.slope_weight,
            "slope_difference": self.slope_difference_weight,
            "step": self.step_weight,
        }
        # a heuristic switched off by its weight is not computed at all
        parts = self.heuristics(height, gradient, tuple(k for k, w in weights.items() if w > 0))
        total = np.zeros(height.shape)
        for key, part in parts.items():
            total += weights[key] * part
        total = np.where(known, np.where(total < NOISE_FLOOR, 0.0, total), np.nan)
        peak = float(np.nanmax(total)) if np.any(known) else 0.0
        # a cost-free world has peak 0: its map is all zeros, not 0/0
        normalised = total / peak if peak > 0 else np.where(known, 0.0, np.nan)
        boxed = nan_window_mean(normalised, known, window_cells(self.box_size, height.resolution))
        # the box filter's running sums leave ~1e-17 where the window holds only zeros
        boxed = np.where(boxed < 1e-12, 0.0, boxed)
        cost = np.clip(np.where(known, boxed, np.nan), 0.0, 1.0)
        if self.edge_clearance_m > 0:
            cost[known & self.near_edge(height)] = 1.0
        return height.with_data(cost, name="cost")

    def edge_cells(self, h: np.ndarray) -> np.ndarray:
        """Cells on a block face: a 4-neighbour's height differs by more than ``edge_step_m``
        (both cells of the pair; unknown neighbours are not faces)."""
        edge = np.zeros(h.shape, dtype=bool)
        with np.errstate(invalid="ignore"):
            jump_x = np.abs(np.diff(h, axis=1)) > self.edge_step_m  # NaN compares False
            jump_y = np.abs(np.diff(h, axis=0)) > self.edge_step_m
        edge[:, :-1] |= jump_x
        edge[:, 1:] |= jump_x
        edge[:-1, :] |= jump_y
        edge[1:, :] |= jump_y
        return edge

    def near_edge(self, height: GridMap) -> np.ndarray:
        """Cells whose centre is closer than ``edge_clearance_m`` to a block face. An edge
        cell's centre lies half a cell from the face, so the distance to the face is the
        distance to the nearest edge cell's centre plus half a cell."""
        edge = self.edge_cells(np.asarray(height.data, dtype=np.float64))
        if not edge.any():
            return edge
        res = height.resolution
        dist = distance_transform_edt(~edge, sampling=res)  # to the nearest edge cell's centre
        return dist + 0.5 * res < self.edge_clearance_m
