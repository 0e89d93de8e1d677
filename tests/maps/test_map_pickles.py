"""The four maps of a world survive the run directory's pickles unchanged."""

from __future__ import annotations

import numpy as np

from quadnav.io import pickles
from quadnav.maps.gradient import gradient_map
from quadnav.maps.report_cost import ReportCostModel
from quadnav.maps.scatter import build_scatter
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from tests.world.worlds_from_conf import make_world


def test_pickle_round_trip_of_every_map(tmp_path):
    height = TrimeshHeightMapper(0.05).build(make_world("obstacle"))
    height = height.with_data(
        np.where(height.data > 0.5, np.nan, height.data)
    )  # some unknown cells
    gradient = gradient_map(height)
    cost = ReportCostModel().build(height, gradient)
    scatter = build_scatter(height, cost)
    for kind, value in {
        "height": height,
        "gradient": gradient,
        "cost": cost,
        "scatter": scatter,
    }.items():
        back = pickles.load(
            pickles.dump(value, tmp_path / "maps" / f"{kind}.pkl", kind=kind), kind=kind
        )
        assert type(back) is type(value) and back == value
