"""GridMap: geometry, bilinear lookup, bounds errors, equality and pickling."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

from quadnav.errors import InputError
from quadnav.io import pickles
from quadnav.maps.grid_map import GridMap, OutOfBounds


def linear_map(res: float = 0.1) -> GridMap:
    grid = GridMap.from_region((1.0, -1.0, 3.0, 0.5), res, name="h")
    gx, gy = grid.mesh_xy()
    return grid.with_data(2.0 * gx - 3.0 * gy + 0.5)


def test_from_region_spans_the_region_with_cell_centres():
    grid = GridMap.from_region((0.0, 0.0, 10.0, 6.0), 0.02)
    assert grid.shape == (301, 501)
    assert grid.bounds == pytest.approx((0.0, 0.0, 10.0, 6.0))
    assert np.isnan(grid.data).all()
    assert grid.xs[1] == pytest.approx(0.02) and grid.ys[-1] == pytest.approx(6.0)


def test_world_to_cell_and_back():
    grid = linear_map()
    ix, iy = grid.world_to_cell(np.array([1.0, 1.26, 3.0]), np.array([-1.0, 0.04, 0.5]))
    assert ix.tolist() == [0, 3, 20] and iy.tolist() == [0, 10, 15]
    x, y = grid.cell_to_world(ix, iy)
    assert x == pytest.approx([1.0, 1.3, 3.0]) and y == pytest.approx([-1.0, 0.0, 0.5])


def test_value_at_is_exact_for_a_linear_field_and_takes_arrays():
    grid = linear_map()
    rng = np.random.default_rng(0)
    x = rng.uniform(1.0, 3.0, size=(4, 5))
    y = rng.uniform(-1.0, 0.5, size=(4, 5))
    v = grid.value_at(x, y)
    assert v.shape == (4, 5)
    assert np.allclose(v, 2.0 * x - 3.0 * y + 0.5)
    assert float(grid.value_at(2.0, 0.0)) == pytest.approx(4.5)


def test_value_at_outside_raises_a_clear_error_or_returns_the_fill():
    grid = linear_map()
    with pytest.raises(OutOfBounds, match=r"outside map 'h'"):
        grid.value_at([2.0, 3.5], [0.0, 0.0])
    assert isinstance(OutOfBounds("x"), InputError)
    v = grid.value_at(np.array([2.0, 3.5]), np.array([0.0, 0.0]), outside=np.nan)
    assert v[0] == pytest.approx(4.5) and np.isnan(v[1])
    # half a cell of slack at the border
    assert float(grid.value_at(3.04, 0.0)) == pytest.approx(2.0 * 3.0 + 0.5)


def test_a_nan_corner_makes_the_value_nan():
    grid = linear_map()
    data = grid.data.copy()
    data[10, 5] = np.nan  # cell at (1.5, 0.0)
    holey = grid.with_data(data)
    assert np.isnan(holey.value_at(1.52, 0.03))
    assert np.isfinite(holey.value_at(1.72, 0.03))


def test_layers_and_equality():
    grid = linear_map()
    two = grid.with_data(np.stack([grid.data, -grid.data], axis=-1), name="g", layers=("x", "y"))
    assert two.layer("y").data == pytest.approx(-grid.data)
    # a layer is a 2-D map of its own, named after the map and the layer, on the same cells
    y = two.layer("y")
    assert (y.name, y.layers, y.resolution) == ("g.y", (), grid.resolution)
    assert tuple(y.origin) == tuple(grid.origin)
    assert float(two.value_at(2.0, 0.0, layer="x")) == pytest.approx(4.5)
    with pytest.raises(ValueError, match="name one with layer"):
        two.value_at(2.0, 0.0)
    with pytest.raises(KeyError, match=r"map 'g' has no layer 'z'; it has \('x', 'y'\)"):
        two.layer("z")
    assert grid == linear_map()
    assert grid != grid.with_data(grid.data + 1e-9)
    nan = grid.with_data(np.where(grid.data > 3, np.nan, grid.data))
    assert nan == nan.with_data(nan.data.copy())  # NaN cells compare equal


def test_bad_grids_are_refused():
    with pytest.raises(ValueError):
        GridMap(np.zeros((3, 3)), (0, 0), 0.0)
    with pytest.raises(ValueError):
        GridMap(np.zeros((1, 3)), (0, 0), 0.1)
    with pytest.raises(ValueError):
        GridMap(np.zeros((3, 3, 2)), (0, 0), 0.1, layers=("x",))


def test_pickle_round_trip_gives_an_equal_map(tmp_path):
    grid = linear_map()
    grid = grid.with_data(np.where(grid.data > 4, np.nan, grid.data))
    path = pickles.dump(grid, tmp_path / "maps" / "height.pkl", kind="height")
    back = pickles.load(path, kind="height")
    assert isinstance(back, GridMap) and back == grid
    assert float(back.value_at(1.5, 0.0)) == pytest.approx(3.5)
    with pytest.raises(InputError, match="expected 'cost'"):
        pickles.load(path, kind="cost")


class _RunsCode:
    def __reduce__(self):
        import os

        return (os.system, ("echo pwned > /dev/null",))


def test_the_loader_refuses_a_pickle_naming_another_class(tmp_path):
    evil = tmp_path / "cost.pkl"
    evil.write_bytes(
        pickle.dumps(
            {"schema_version": pickles.SCHEMA_VERSION, "kind": "cost", "value": _RunsCode()}
        )
    )
    with pytest.raises(InputError, match=r"refusing to load (posix|os|nt)\.system"):
        pickles.load(evil)
    # a quadnav function is not a value object either
    from quadnav.maps.gradient import gradient_map

    sneaky = tmp_path / "g.pkl"
    sneaky.write_bytes(
        pickle.dumps({"schema_version": pickles.SCHEMA_VERSION, "kind": "x", "value": gradient_map})
    )
    with pytest.raises(InputError, match="refusing to load quadnav.maps.gradient.gradient_map"):
        pickles.load(sneaky)
