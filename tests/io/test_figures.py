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
