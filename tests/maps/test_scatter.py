"""ScatterList and build_scatter: candidate footholds and their KD-tree queries."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.errors import ConfigError
from quadnav.io import pickles
from quadnav.maps.grid_map import GridMap
from quadnav.maps.scatter import ScatterList, build_scatter


def maps(res: float = 0.02):
    height = GridMap.from_region((0.0, 0.0, 2.0, 1.0), res, fill=0.0, name="height")
    gx, gy = height.mesh_xy()
    h = 0.1 * gx
    h[(gx > 0.45) & (gx < 0.75)] = np.nan  # an unknown strip
    cost = np.where(gx > 1.55, 1.0, 0.2)  # too costly beyond x = 1.55
    return height.with_data(h), height.with_data(np.where(np.isnan(h), np.nan, cost), name="cost")


def test_scatter_leaves_out_unknown_and_costly_cells():
    height, cost = maps()
    scatter = build_scatter(height, cost, granularity=0.1, max_cost=0.9)
    x = scatter.xy[:, 0]
    assert len(scatter) == 13 * 11  # x: 0.0..1.5 without 0.5, 0.6, 0.7; y: 0.0..1.0
    assert not np.any((x > 0.45) & (x < 0.75))
    assert x.max() == pytest.approx(1.5)
    assert np.allclose(scatter.xyz[:, 2], 0.1 * x)
    assert np.allclose(scatter.cost, 0.2)
    gaps = np.diff(np.unique(np.round(scatter.xy[:, 1], 9)))
    assert np.allclose(gaps, 0.1)


def test_scatter_granularity_must_be_positive():
    height, cost = maps()
    with pytest.raises(ConfigError, match=r"scatter\.granularity=0\.0: must be > 0"):
        build_scatter(height, cost, granularity=0.0)
    # the config's null, not resolved to the robot's spacing first: one clear message
    with pytest.raises(ConfigError, match=r"scatter\.granularity=None: .*scatter_spacing"):
        build_scatter(height, cost, granularity=None)


def test_radius_and_nearest_queries():
    pts = np.array(
        [[0.0, 0.0, 0.0, 0.1], [1.0, 0.0, 0.0, 0.2], [0.0, 1.0, 0.5, 0.3], [0.3, 0.4, 0.0, 0.0]]
    )
    s = ScatterList(pts, 0.1)
    assert s.within([0.0, 0.0], 0.55).tolist() == [0, 3]
    d, i = s.nearest(np.array([[0.9, 0.1], [0.1, 0.9]]))
    assert i.tolist() == [1, 2] and d == pytest.approx([np.hypot(0.1, 0.1)] * 2)
    assert len(ScatterList(np.zeros((0, 4)), 0.1).within([0, 0], 1.0)) == 0
    # no foothold in reach: still an index array (an empty float array indexes nothing)
    none = s.within([5.0, 5.0], 0.1)
    assert none.dtype == np.int64 and none.shape == (0,)
    assert s.xyz[none].shape == (0, 3)


def test_scatter_pickle_round_trip_rebuilds_the_tree(tmp_path):
    height, cost = maps()
    scatter = build_scatter(height, cost)
    back = pickles.load(
        pickles.dump(scatter, tmp_path / "scatter.pkl", kind="scatter"), kind="scatter"
    )
    assert back == scatter
    assert back.within([1.0, 0.5], 0.15).tolist() == scatter.within([1.0, 0.5], 0.15).tolist()
