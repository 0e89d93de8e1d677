"""Known answers for the report cost's edge-slope cut-off (``maps/report_cost.py``): cells
steeper than ``edge_slope_deg`` are edges, left out of the window's mean slope."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.maps.grid_map import GridMap
from quadnav.maps.report_cost import ReportCostModel

MODEL = ReportCostModel()  # a 57.352, b 99.36, grad_scale 0.01: slope = a atan(0.9936 grad)
RES = 0.02  # the 0.1 m foot is a 5-cell window


def _gradient_for(slope_deg: float) -> float:
    """The gradient whose report slope is ``slope_deg``."""
    return float(np.tan(slope_deg / MODEL.a) / (MODEL.b * MODEL.grad_scale))


def _maps(grad_x: np.ndarray) -> tuple[GridMap, GridMap]:
    height = GridMap(np.zeros(grad_x.shape), (0.0, 0.0), RES, name="height")
    grad = np.stack([grad_x, np.zeros_like(grad_x)], axis=-1)
    return height, height.with_data(grad, name="gradient", layers=("x", "y"))


def _ramp_with_a_cliff(cliff_deg: float) -> np.ndarray:
    """A 30 degree ramp along x (10 degrees over max_slope_deg 20) with one column of
    ``cliff_deg`` at x index 10."""
    g = np.full((9, 21), _gradient_for(30.0))
    g[:, 10] = _gradient_for(cliff_deg)
    return g


@pytest.mark.parametrize("cliff_deg", [-85.0, 80.0])
def test_edge_cells_are_left_out_of_the_mean_slope(cliff_deg):
    """Every cell's window mean is the ramp's 30 degrees, the cliff column's own included:
    its cells (either sign: the cut-off is on |slope|) are edges, outside the heuristic. So
    the slope heuristic is 30 - 20 = 10 degrees everywhere, 0 along y."""
    height, gradient = _maps(_ramp_with_a_cliff(cliff_deg))
    assert MODEL.slope_deg(_gradient_for(cliff_deg)) == pytest.approx(cliff_deg)
    slope = MODEL.heuristics(height, gradient, ("slope",))["slope"]
    np.testing.assert_allclose(slope, 10.0, atol=1e-9)


def test_without_the_cut_off_the_cliff_would_count():
    """The same map with the cut-off above the cliff (edge_slope_deg 89): the cliff's cells
    are then slopes like any other and the windows holding them average them in, a known
    answer: a 5-cell window holding one 80 degree column of five is (4 * 30 + 80) / 5 = 40
    degrees, 20 over the limit; away from the cliff still 10."""
    height, gradient = _maps(_ramp_with_a_cliff(80.0))
    steep_ok = ReportCostModel(edge_slope_deg=89.0)
    slope = steep_ok.heuristics(height, gradient, ("slope",))["slope"]
    np.testing.assert_allclose(slope[4, 8:13], 20.0, atol=1e-9)
    np.testing.assert_allclose(slope[4, :8], 10.0, atol=1e-9)
    np.testing.assert_allclose(slope[4, 13:], 10.0, atol=1e-9)


def test_a_slope_at_the_cut_off_is_not_an_edge():
    """``|slope| <= edge_slope_deg`` is gentle: a column at exactly the cut-off counts in the
    mean ((4 * 30 + 60) / 5 = 36 degrees: 16 over), one just past it does not (10)."""
    g = _ramp_with_a_cliff(60.0)
    height, gradient = _maps(g)
    at = float(MODEL.slope_deg(g[0, 10]))
    at_cut = ReportCostModel(edge_slope_deg=at).heuristics(height, gradient, ("slope",))
    np.testing.assert_allclose(at_cut["slope"][4, 8:13], 16.0, atol=1e-6)
    below = ReportCostModel(edge_slope_deg=float(np.nextafter(at, 0.0)))
    np.testing.assert_allclose(
        below.heuristics(height, gradient, ("slope",))["slope"][4, 8:13], 10.0, atol=1e-9
    )
