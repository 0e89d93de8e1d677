"""Time a 6-job sweep serially and with the joblib launcher on 2 workers, then print its table.

    PYTHONPATH=. python benchmarks/sweep_parallel.py [extra overrides...]
    PYTHONPATH=. python benchmarks/sweep_parallel.py stop_after=body     # while stages are missing

The sweep is the README's, cut to 6 jobs: world=flat,obstacle,fractal seed=0,1. Each
launcher gets its own fresh sweep directory (under a temp dir), so nothing is skipped.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from quadnav.paths import REPO_ROOT

SWEEP = ["-m", "world=flat,obstacle,fractal", "seed=0,1"]
LAUNCHERS = {
    "serial (basic launcher)": [],
    "joblib, n_jobs=2": ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"],
}


def run(args: list[str]) -> float:
    env = {**os.environ, "PYTHONPATH": str(REPO_ROOT), "OMP_NUM_THREADS": "1"}
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "quadnav", *args],
        cwd=REPO_ROOT,
        env=env,
        capture_output=True,
        text=True,
    )
    elapsed = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(f"quadnav {' '.join(args)} failed:\n{proc.stderr[-3000:]}")
    return elapsed


def main(extra: list[str]) -> None:
    from quadnav.io.tables import main as report

    with tempfile.TemporaryDirectory(prefix="quadnav-bench-") as tmp:
        times = {}
        for name, launcher in LAUNCHERS.items():
            sweep = Path(tmp) / name.split()[0].strip(",")
            times[name] = run([*SWEEP, *launcher, *extra, f"hydra.sweep.dir={sweep}"])
            print(f"{name}: {times[name]:.1f} s for 6 jobs", flush=True)
        serial, parallel = times.values()
        print(f"speed-up: {serial / parallel:.2f}x on {os.cpu_count()} cores")
        report([str(Path(tmp) / "joblib")])


if __name__ == "__main__":
    main(sys.argv[1:])
