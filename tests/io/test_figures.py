"""Per-run figures: drawn from whatever the run made."""

from __future__ import annotations

from matplotlib.image import imread

from quadnav.io.figures import write_figures
from tests.io.synthetic import make_state


def test_full_run_figures(tmp_path, full_state):
    written = write_figures(tmp_path / "figures", full_state)
    assert sorted(p.name for p in written) == [
        "cost_map.png",
        "foot_heights.png",
        "stability_margin.png",
    ]
    image = imread(tmp_path / "figures" / "cost_map.png")
    assert image.shape[1] > image.shape[0] > 300  # two panels side by side


def test_partial_runs(tmp_path):
    assert write_figures(tmp_path / "a", make_state("world")) == []
    maps_only = write_figures(tmp_path / "b", make_state("maps"))
    assert [p.name for p in maps_only] == ["cost_map.png"]
    planned = write_figures(tmp_path / "c", make_state("world", "maps", "body", "steps"))
    assert [p.name for p in planned] == ["cost_map.png"]


def test_a_long_narrow_world_stacks_its_maps_at_their_own_aspect(tmp_path):
    """The cinder-block course (10.4 m x 2.4 m): the two maps one above the other, full width."""
    from quadnav.io.figures import cost_map_figure, map_layout
    from quadnav.maps.report_cost import ReportCostModel
    from quadnav.maps.terrain import terrain_maps
    from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
    from tests.world.worlds_from_conf import make_world

    world = make_world("cinder_blocks")
    maps = terrain_maps(TrimeshHeightMapper(0.05).build(world), ReportCostModel())
    w, h, ncols, nrows = map_layout(maps.height)
    assert (ncols, nrows) == (1, 2) and h < w
    state = make_state()
    state.world, state.maps = world, maps
    image = imread(cost_map_figure(tmp_path / "cost_map.png", state))
    assert image.shape[1] == 12 * 110 and 600 < image.shape[0] < 900
    # a square-ish world keeps the panels side by side
    assert map_layout(make_state("maps").maps.height)[2:] == (2, 1)
