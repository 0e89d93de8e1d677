"""gradient_map: central differences with one-sided borders, NaN-aware (report 2.2)."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.maps.gradient import gradient_map
from quadnav.maps.grid_map import GridMap
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from tests.world.worlds_from_conf import make_world


@pytest.mark.parametrize(("slope", "yaw"), [(10.0, 0.0), (30.0, 0.0), (-20.0, 90.0), (25.0, 35.0)])
def test_ramp_gradient_is_tan_slope_everywhere(slope, yaw):
    world = make_world("ramp", slope_deg=slope, yaw_deg=yaw)
    g = gradient_map(TrimeshHeightMapper(0.05).build(world))
    t = np.tan(np.radians(slope))
    assert g.layers == ("x", "y") and g.name == "gradient"
    assert np.allclose(g.data[..., 0], t * np.cos(np.radians(yaw)), atol=1e-9)
    assert np.allclose(g.data[..., 1], t * np.sin(np.radians(yaw)), atol=1e-9)


def test_central_in_the_interior_one_sided_at_the_border():
    h = GridMap.from_region((0.0, 0.0, 1.0, 0.5), 0.1, fill=0.0)
    gx, gy = h.mesh_xy()
    g = gradient_map(h.with_data(gx**2 + 3.0 * gy))
    dx = g.data[..., 0]
    # central differences of x^2 are exact: 2x
    assert np.allclose(dx[:, 1:-1], 2.0 * gx[:, 1:-1])
    # one-sided at the border: (h1 - h0) / dx = 0.1 at x = 0, (1 - 0.81) / 0.1 = 1.9 at x = 1
    assert np.allclose(dx[:, 0], 0.1) and np.allclose(dx[:, -1], 1.9)
    assert np.allclose(g.data[..., 1], 3.0)


def test_nan_cells_stay_nan_and_their_neighbours_use_the_other_side():
    h = GridMap.from_region((0.0, 0.0, 0.6, 0.3), 0.1, fill=0.0)
    gx, _ = h.mesh_xy()
    data = 2.0 * gx
    data[1, 3] = np.nan
    data[2, 1] = data[2, 3] = np.nan  # (2, 2) has no x neighbour at all
    g = gradient_map(h.with_data(data))
    dx = g.data[..., 0]
    assert np.isnan(dx[1, 3]) and np.isnan(dx[2, 1]) and np.isnan(dx[2, 3])
    assert dx[1, 2] == pytest.approx(2.0) and dx[1, 4] == pytest.approx(2.0)  # one-sided
    assert np.isnan(dx[2, 2])  # both neighbours unknown
    assert np.isfinite(g.data[..., 1][2, 2])  # y neighbours are known
    assert np.isnan(g.data[1, 3, 1])
