"""Running ``python -m quadnav`` the way a user would, for the command-line tests."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def run_cli(
    *args: str,
    cwd: Path | None = None,
    timeout: float = 600,
    module: str = "quadnav",
    extra_path: tuple[Path, ...] = (),
) -> subprocess.CompletedProcess:
    """Run ``python -m quadnav ARGS`` (or another module) the way a user would
    (``extra_path``: folders of the user's own modules, put on PYTHONPATH)."""
    path = os.pathsep.join(str(p) for p in (*extra_path, REPO))
    env = {**os.environ, "PYTHONPATH": path, "OMP_NUM_THREADS": "1", "HYDRA_FULL_ERROR": "0"}
    return subprocess.run(
        [sys.executable, "-m", module, *args],
        cwd=cwd or REPO,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
