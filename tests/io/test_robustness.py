"""Robustness curves: the Wilson interval against published values, the swept value read from
the overrides, the CSV and the PNGs of ``quadnav-report --robustness``."""

from __future__ import annotations

import matplotlib.image
import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf

from quadnav.app.progress import SweepReport
from quadnav.io.results import empty_row, write_result
from quadnav.io.robustness import as_x, override_value, wilson_interval
from quadnav.io.tables import main


@pytest.mark.parametrize(
    ("k", "n", "low", "high"),
    [
        (0, 5, 0.0, 0.4345),  # upper bound z^2 / (n + z^2)
        (5, 5, 0.5655, 1.0),
        (3, 10, 0.1078, 0.6032),
        # Newcombe (1998), Statistics in Medicine 17:857, Table I, method 3 (Wilson score)
        (81, 263, 0.2553, 0.3662),
        (15, 148, 0.0624, 0.1605),
        (0, 20, 0.0, 0.1611),
        (1, 29, 0.0061, 0.1718),
    ],
)
def test_wilson_interval_known_values(k, n, low, high):
    lo, hi = wilson_interval(k, n)
    assert (round(float(lo), 4), round(float(hi), 4)) == (low, high)


def test_wilson_interval_is_vectorised_and_checks_its_input():
    lo, hi = wilson_interval([0, 3, 5], [5, 10, 5])
    np.testing.assert_allclose(lo, [0.0, 0.10779, 0.56552], atol=5e-5)
    np.testing.assert_allclose(hi, [0.43448, 0.60322, 1.0], atol=5e-5)
    lo, hi = wilson_interval(0, 0)
    assert np.isnan(lo) and np.isnan(hi)
    with pytest.raises(ValueError, match="successes must lie in"):
        wilson_interval(6, 5)
    # a wider confidence gives a wider interval (z = 2.576 at 99 %)
    assert wilson_interval(3, 10, 0.99)[1] > wilson_interval(3, 10)[1]


def test_swept_value_from_the_overrides():
    ovs = ["world=terraces", "world.step_heights=[0.1,0.3,0.2]", "seed=2"]
    assert override_value(ovs, "world.step_heights") == "[0.1,0.3,0.2]"
    assert override_value(ovs, "world.density") is None
    assert override_value(["+heightmap.noise_sigma=0.02"], "heightmap.noise_sigma") == "0.02"
    assert as_x("[0.1,0.3,0.2]") == 0.3  # a list: its largest (the highest step)
    assert as_x("0.02") == 0.02 and as_x("1e-3") == 0.001
    assert as_x("pointcloud") == "pointcloud"  # a category


def _row(world, density, seed, status):
    r = empty_row()
    r.update(world=world, seed=seed, status=status, success=status == "ok")
    if status == "stopped":
        r["success"] = None  # not judged: not a success either
    r["overrides"] = [f"world={world}", f"world.density={density}", f"seed={seed}"]
    return r


@pytest.fixture
def sweep(tmp_path):
    s = tmp_path / "sweep"
    runs = [
        ("blocks", 1.0, "ok"),
        ("blocks", 1.0, "ok"),
        ("blocks", 1.0, "ik_failure"),
        ("blocks", 8.0, "no_step_plan"),
        ("blocks", 8.0, "no_step_plan"),
        ("blocks", 8.0, "stopped"),
        ("blocks", 4.0, "ok"),
        ("obstacle", 1.0, "ok"),
    ]
    for i, (world, density, status) in enumerate(runs):
        write_result(s / str(i), _row(world, density, i, status))
    other = empty_row()  # a run of another sweep: no world.density override, left out
    other.update(world="blocks", status="ok", success=True, overrides=["world=blocks"])
    write_result(s / "other", other)
    return s


def test_report_writes_the_curve_csv_and_a_png_per_world(sweep, tmp_path, capsys):
    out = tmp_path / "out"
    assert main([str(sweep), "--robustness", "world.density", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "Wilson" in printed and "| blocks | 1.000 | 3 | 2 |" in printed
    table = pd.read_csv(out / "robustness_world.density.csv")
    assert list(table.columns) == [
        "world",
        "world.density",
        "runs",
        "successes",
        "success_rate",
        "ci_low",
        "ci_high",
        "failures",
    ]
    got = table[["world", "world.density", "runs", "successes"]].to_records(index=False).tolist()
    assert got == [  # worlds in the report's order, values ascending
        ("obstacle", 1.0, 1, 1),
        ("blocks", 1.0, 3, 2),
        ("blocks", 4.0, 1, 1),
        ("blocks", 8.0, 3, 0),
    ]
    np.testing.assert_allclose(table["success_rate"], [1.0, 2 / 3, 1.0, 0.0])
    # 1/1: (0.2065, 1); 2/3: (0.2077, 0.9385); 0/3: (0, 0.5615)
    np.testing.assert_allclose(table["ci_low"], [0.2065, 0.2077, 0.2065, 0.0], atol=5e-5)
    np.testing.assert_allclose(table["ci_high"], [1.0, 0.9385, 1.0, 0.5615], atol=5e-5)
    assert table["failures"].tolist() == ["-", "ik_failure x1", "-", "no_step_plan x2, stopped x1"]
    for world in ("blocks", "obstacle"):
        image = matplotlib.image.imread(out / f"robustness_world.density_{world}.png")
        assert image.ndim == 3 and image.shape[0] > 300 and image.shape[1] > 500


def test_report_names_the_swept_keys_when_the_key_was_not_swept(sweep, capsys):
    assert main([str(sweep), "--robustness", "heightmap.noise_sigma"]) == 2
    err = capsys.readouterr().err
    assert "no row sets heightmap.noise_sigma" in err and "world.density" in err


def test_sweep_report_callback_passes_the_key(sweep):
    config = OmegaConf.create({"hydra": {"sweep": {"dir": str(sweep)}}})
    SweepReport(robustness="world.density").on_multirun_end(config)
    assert (sweep / "robustness_world.density.csv").is_file()
    assert (sweep / "robustness_world.density_blocks.png").is_file()
