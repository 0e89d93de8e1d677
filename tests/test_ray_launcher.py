"""``hydra/launcher=ray``: a real two-job sweep on a local Ray cluster (issue 18, part 4).

``ray.init`` with no address starts a one-machine cluster (GCS, raylet, two workers) inside
the test's ``quadnav -m`` process and stops it when that process ends, so the test needs no
service started beforehand. The test extra installs ``hydra-ray-launcher`` (and ray), so CI
runs this test, and does not skip it: without the plugin the sweep fails ("Could not find
'hydra/launcher/ray'"). It costs about 20 s, most of it Ray's start-up.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest
from omegaconf import OmegaConf

from quadnav.paths import REPO_ROOT

RAY = [
    "hydra/launcher=ray",
    # the init keys are a free dict in the plugin's schema, hence '+'; two CPUs is this
    # machine, and the dashboard is a web server that a test has no use for
    "+hydra.launcher.ray.init.num_cpus=2",
    "+hydra.launcher.ray.init.include_dashboard=false",
]


@pytest.mark.slow
def test_ray_launcher_runs_a_two_job_sweep(tmp_path):
    sweep = tmp_path / "sweep"
    env = {**os.environ, "PYTHONPATH": str(REPO_ROOT), "OMP_NUM_THREADS": "1"}
    proc = subprocess.run(
        [sys.executable, "-m", "quadnav", "-m", "world=ramp,step", "stop_after=maps"]
        + ["heightmap.resolution=0.1", "cache=off", *RAY, f"hydra.sweep.dir={sweep}"],
        cwd=REPO_ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    assert "Started a local Ray instance" in out

    rows = {p.parent.name: json.loads(p.read_text()) for p in sweep.glob("*/result.json")}
    assert sorted(r["world"] for r in rows.values()) == ["ramp", "step"]
    assert all(r["status"] == "stopped" and r["complete"] for r in rows.values())
    for num in rows:
        # each job ran as a Ray task: the Ray launcher gives it this id (the basic launcher
        # gives none, and joblib and submitit their own)
        hydra = OmegaConf.load(sweep / num / ".hydra" / "hydra.yaml").hydra
        assert hydra.job.id == f"job_id_for_{num}"
        assert hydra.launcher._target_.endswith("ray_launcher.RayLauncher")
    assert "[sweep] finished: 2/2 jobs done, 0 failed" in out
