"""Shared fixtures: composing quadnav's config with outputs under tmp_path."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hydra.core.global_hydra import GlobalHydra

from quadnav.config import compose

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture
def cfg_factory(tmp_path):
    """``cfg_factory(*overrides)`` composes the config (Hydra state cleared after the test)."""

    def make(*overrides: str):
        return compose([*overrides, f"hydra.run.dir={tmp_path / 'run'}"])

    yield make
    GlobalHydra.instance().clear()


def run_cli(
    *args: str, cwd: Path | None = None, timeout: float = 600, module: str = "quadnav"
) -> subprocess.CompletedProcess:
    """Run ``python -m quadnav ARGS`` (or another module) the way a user would."""
    env = {**os.environ, "PYTHONPATH": str(REPO), "OMP_NUM_THREADS": "1", "HYDRA_FULL_ERROR": "0"}
    return subprocess.run(
        [sys.executable, "-m", module, *args],
        cwd=cwd or REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
