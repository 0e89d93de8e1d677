"""Properties of the gradient map and the scatter list (``maps/gradient.py``,
``maps/scatter.py``) on random grids with unknown cells."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from quadnav.errors import ConfigError
from quadnav.maps.gradient import gradient_map
from quadnav.maps.grid_map import GridMap
from quadnav.maps.scatter import build_scatter

FAST = settings(max_examples=50, deadline=None, database=None)


@st.composite
def planes_with_holes(draw):
    ny, nx = draw(st.integers(2, 10)), draw(st.integers(2, 10))
    res = draw(st.sampled_from([0.02, 0.05, 0.1]))
    a, b, c = draw(st.floats(-3, 3)), draw(st.floats(-3, 3)), draw(st.floats(-1, 1))
    holes = np.array(draw(st.lists(st.booleans(), min_size=nx * ny, max_size=nx * ny)))
    m = GridMap(np.zeros((ny, nx)), (draw(st.floats(-5, 5)), draw(st.floats(-5, 5))), res)
    xs, ys = m.mesh_xy()
    h = a * xs + b * ys + c
    h[holes.reshape(ny, nx)] = np.nan
    return m.with_data(h, name="height"), a, b


@FAST
@given(planes_with_holes())
def test_a_planes_gradient_is_its_slope_wherever_a_neighbour_is_known(case):
    """Central, forward and backward differences are all exact on a plane; the gradient is
    NaN exactly where the cell is unknown or has no known neighbour along that axis."""
    height, a, b = case
    g = gradient_map(height)
    assert g.layers == ("x", "y") and g.name == "gradient" and g.shape == height.shape
    known = np.isfinite(height.data)
    for axis, slope, layer in ((1, a, 0), (0, b, 1)):
        k = np.moveaxis(known, axis, 0)
        ahead = np.concatenate([k[1:], np.zeros_like(k[:1])])
        behind = np.concatenate([np.zeros_like(k[:1]), k[:-1]])
        expect_known = np.moveaxis(k & (ahead | behind), 0, axis)
        got = g.data[..., layer]
        np.testing.assert_array_equal(np.isfinite(got), expect_known)
        np.testing.assert_allclose(got[expect_known], slope, atol=1e-6)


@FAST
@given(
    planes_with_holes(),
    st.sampled_from([1, 2, 3]),
    st.floats(0.0, 1.0),
    st.lists(st.floats(0.0, 1.0), min_size=100, max_size=100),
)
def test_the_scatter_list_is_the_known_cheap_cells_of_its_grid(case, every, max_cost, costs):
    """With the granularity a multiple of the resolution, the footholds are exactly the
    cells of that coarser grid with a known height and a cost <= max_cost, each with that
    cell's height and cost."""
    height, _, _ = case
    ny, nx = height.shape
    cost = height.with_data(np.resize(np.array(costs), (ny, nx)), name="cost")
    scatter = build_scatter(height, cost, granularity=every * height.resolution, max_cost=max_cost)
    sub = (slice(None, None, every), slice(None, None, every))
    h, c = height.data[sub], cost.data[sub]
    keep = np.isfinite(h) & (c <= max_cost)
    assert len(scatter) == int(keep.sum())
    xs, ys = height.mesh_xy()
    np.testing.assert_allclose(scatter.xy, np.column_stack([xs[sub][keep], ys[sub][keep]]))
    np.testing.assert_array_equal(scatter.xyz[:, 2], h[keep])
    np.testing.assert_array_equal(scatter.cost, c[keep])
    assert scatter.granularity == every * height.resolution
    if len(scatter):
        d, i = scatter.nearest(scatter.xy[0])
        assert d == 0.0 and i == 0
        near = scatter.within(scatter.xy[0], 1e-9)
        assert near.tolist() == [0]


@pytest.mark.parametrize("granularity", [0.0, -0.1, float("nan")])
def test_a_bad_granularity_names_the_key(granularity):
    m = GridMap(np.zeros((3, 3)), (0.0, 0.0), 0.1)
    with pytest.raises(ConfigError, match=r"scatter.granularity=.*: must be > 0 \(metres\)"):
        build_scatter(m, m, granularity=granularity)
