"""quadnav.run: the whole pipeline from Python, without Hydra on the caller's side."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

import quadnav
from quadnav.errors import ConfigError
from quadnav.paths import REPO_ROOT


def test_run_returns_the_row_and_every_stage_s_value_objects(tmp_path):
    result = quadnav.run(
        world="step",
        overrides={"stop_after": "steps", "heightmap.resolution": 0.05, "cache": "off"},
        out_dir=tmp_path / "run",
    )
    assert result.status == "stopped" and result.success is False  # planned, not walked
    saved = json.loads((tmp_path / "run" / "result.json").read_text())
    assert saved["n_steps"] == result.row["n_steps"] == result.footsteps.n_steps > 0
    assert result.maps.height.resolution == 0.05
    # the step world's known answer: the height map holds the 0.1 m step
    assert np.nanmax(result.maps.height.data) == pytest.approx(0.1)
    assert result.body_path.poses[-1] == pytest.approx(result.world.goal, abs=0.15)
    assert result.motion is None


def test_run_takes_command_line_overrides_and_reports_bad_input():
    with pytest.raises(ConfigError, match="heightmap.resolution='fine'"):
        quadnav.run(world="step", overrides=["heightmap.resolution=fine", "stop_after=maps"])


def test_import_quadnav_loads_no_hydra():
    code = (
        "import quadnav, quadnav.pipeline, sys; "
        "print('hydra' in sys.modules, 'omegaconf' in sys.modules)"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO_ROOT, check=True
    ).stdout.split()
    assert out == ["False", "False"]
