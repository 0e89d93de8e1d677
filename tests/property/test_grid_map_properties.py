"""Properties of ``GridMap`` (``maps/grid_map.py``): world <-> cell round trips, the border's
half cell of slack, and the bilinear lookup."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quadnav.maps.grid_map import GridMap, OutOfBounds

FAST = settings(max_examples=50, deadline=None, database=None)


@st.composite
def grids(draw, layers: tuple[str, ...] = ()):
    ny, nx = draw(st.integers(2, 12)), draw(st.integers(2, 12))
    res = draw(st.sampled_from([0.01, 0.02, 0.05, 0.1, 0.25, 1.0]))
    origin = (draw(st.floats(-50, 50)), draw(st.floats(-50, 50)))
    shape = (ny, nx, len(layers)) if layers else (ny, nx)
    values = draw(
        st.lists(st.floats(-10, 10), min_size=int(np.prod(shape)), max_size=int(np.prod(shape)))
    )
    return GridMap(np.array(values).reshape(shape), origin, res, layers, "m")


@FAST
@given(grids(), st.data())
def test_cell_to_world_to_cell_is_the_identity(m, data):
    ny, nx = m.shape
    ix = np.array(data.draw(st.lists(st.integers(0, nx - 1), min_size=1, max_size=20)))
    iy = np.array(data.draw(st.lists(st.integers(0, ny - 1), min_size=len(ix), max_size=len(ix))))
    x, y = m.cell_to_world(ix, iy)
    np.testing.assert_allclose(x, m.xs[ix])
    np.testing.assert_allclose(y, m.ys[iy])
    jx, jy = m.world_to_cell(x, y)
    np.testing.assert_array_equal(jx, ix)
    np.testing.assert_array_equal(jy, iy)
    # a cell centre's value is the cell's (to the rounding of x / resolution)
    np.testing.assert_allclose(m.value_at(x, y), m.data[iy, ix], rtol=0, atol=1e-9)


@FAST
@given(grids(), st.floats(0, 1), st.floats(0, 1))
def test_world_to_cell_is_the_nearest_cell_centre(m, u, v):
    """Any point of the map (half a cell of slack round the border) maps to the cell whose
    centre is at most half a cell away along each axis; just past the slack is refused."""
    xmin, ymin, xmax, ymax = m.bounds
    h = 0.5 * m.resolution
    # (clipped: the sum can round a hair past the slack)
    x = min(xmin - h + u * (xmax - xmin + 2 * h), xmax + h)
    y = min(ymin - h + v * (ymax - ymin + 2 * h), ymax + h)
    ix, iy = m.world_to_cell(x, y)
    cx, cy = m.cell_to_world(ix, iy)
    assert abs(cx - x) <= h * (1 + 1e-9) + 1e-9 and abs(cy - y) <= h * (1 + 1e-9) + 1e-9
    assert 0 <= ix < m.shape[1] and 0 <= iy < m.shape[0]
    assert m.contains(x, y)
    past = 1e-6 + 1e-9 * max(abs(xmin), abs(xmax), abs(ymin), abs(ymax))
    for px, py in (
        (xmin - h - past, y),
        (xmax + h + past, y),
        (x, ymin - h - past),
        (x, ymax + h + past),
    ):
        assert not m.contains(px, py)
        with pytest.raises(OutOfBounds, match="outside map 'm'"):
            m.world_to_cell(px, py)
        with pytest.raises(OutOfBounds):
            m.value_at(px, py)
        assert m.value_at(px, py, outside=-7.0) == -7.0


@FAST
@given(grids(), st.data())
def test_bilinear_value_lies_within_its_cells_corner_values(m, data):
    ny, nx = m.shape
    ix, iy = data.draw(st.integers(0, nx - 2)), data.draw(st.integers(0, ny - 2))
    tx, ty = data.draw(st.floats(0, 1)), data.draw(st.floats(0, 1))
    x = m.origin[0] + (ix + tx) * m.resolution
    y = m.origin[1] + (iy + ty) * m.resolution
    corners = m.data[iy : iy + 2, ix : ix + 2]
    got = float(m.value_at(x, y))
    assert corners.min() - 1e-9 <= got <= corners.max() + 1e-9
    # and is the bilinear formula of those corners
    (v00, v01), (v10, v11) = corners
    fx = (x - m.origin[0]) / m.resolution - ix
    fy = (y - m.origin[1]) / m.resolution - iy
    expected = (v00 * (1 - fx) + v01 * fx) * (1 - fy) + (v10 * (1 - fx) + v11 * fx) * fy
    assert got == pytest.approx(expected, abs=1e-6)


@FAST
@given(
    grids(),
    st.floats(-3, 3),
    st.floats(-3, 3),
    st.floats(-5, 5),
    st.lists(st.tuples(st.floats(-0.5, 1.5), st.floats(-0.5, 1.5)), min_size=1, max_size=10),
)
def test_a_plane_is_interpolated_exactly_and_held_flat_in_the_border_slack(m, a, b, c, uv):
    """Bilinear interpolation reproduces a plane anywhere inside the cell centres; in the
    half cell of slack outside them the border value is held (the lookup is clamped)."""
    xs, ys = m.mesh_xy()
    plane = m.with_data(a * (xs - m.origin[0]) + b * (ys - m.origin[1]) + c)
    xmin, ymin, xmax, ymax = m.bounds
    uv = np.array(uv)
    x = xmin + uv[:, 0] * (xmax - xmin)
    y = ymin + uv[:, 1] * (ymax - ymin)
    h = 0.5 * m.resolution
    x, y = np.clip(x, xmin - h, xmax + h), np.clip(y, ymin - h, ymax + h)
    got = plane.value_at(x, y)
    cx, cy = np.clip(x, xmin, xmax), np.clip(y, ymin, ymax)
    expected = a * (cx - m.origin[0]) + b * (cy - m.origin[1]) + c
    np.testing.assert_allclose(got, expected, atol=1e-6)


@FAST
@given(grids(layers=("x", "y")), st.floats(0, 1), st.floats(0, 1))
def test_a_layers_value_is_that_layers_map(m, u, v):
    xmin, ymin, xmax, ymax = m.bounds
    x, y = xmin + u * (xmax - xmin), ymin + v * (ymax - ymin)
    for name in ("x", "y"):
        assert m.value_at(x, y, layer=name) == m.layer(name).value_at(x, y)
    with pytest.raises(ValueError, match="name one with layer="):
        m.value_at(x, y)


def test_a_nan_corner_makes_the_cells_values_nan_and_no_other():
    m = GridMap(np.zeros((4, 4)), (0.0, 0.0), 1.0)
    m.data[1, 1] = np.nan
    assert np.isnan(m.value_at(1.5, 1.5)) and np.isnan(m.value_at(0.5, 0.5))
    assert m.value_at(2.5, 2.5) == 0.0 and m.value_at(2.0, 0.0) == 0.0
