"""Sweeps through the real command line (``python -m quadnav -m ...``) in a subprocess.

Small, fast jobs: the ramp and step worlds, a 0.1 m height map, and ``stop_after=maps``.
Checked: a re-started sweep with the same ``hydra.sweep.dir`` skips the jobs whose
result.json is complete and runs the rest; progress is printed; ``submitit_local`` runs a
2-job sweep; the experiment files compose to the sweeps they promise.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from quadnav.paths import CONF_DIR, REPO_ROOT

FAST = ["stop_after=maps", "heightmap.resolution=0.1"]


def quadnav(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    env = {
        **os.environ,
        "PYTHONPATH": str(REPO_ROOT),
        "OMP_NUM_THREADS": "1",
        "HYDRA_FULL_ERROR": "1",
    }
    return subprocess.run(
        [sys.executable, "-m", "quadnav", *args],
        cwd=REPO_ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def results(sweep: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in sorted(sweep.glob("*/result.json"))}


@pytest.mark.slow
def test_restarted_sweep_skips_completed_jobs(tmp_path):
    sweep = tmp_path / "sweep"
    cmd = [
        "-m",
        "world=ramp,step",
        "seed=0,1",
        *FAST,
        f"hydra.sweep.dir={sweep}",
    ]
    first = quadnav(*cmd)
    assert first.returncode == 0, first.stderr[-3000:]
    rows = results(sweep)
    assert len(rows) == 4 and all(r["complete"] and r["status"] == "stopped" for r in rows.values())
    assert "4/4 jobs done, 0 failed" in first.stderr

    # interrupt two jobs after the fact: one never wrote its result, one wrote an incomplete one
    (sweep / "1" / "result.json").unlink()
    incomplete = sweep / "2" / "result.json"
    incomplete.write_text(json.dumps({**rows["2"], "complete": False}))
    before = {name: (sweep / name / "result.json").stat().st_mtime_ns for name in ("0", "3")}

    second = quadnav(*cmd)
    assert second.returncode == 0, second.stderr[-3000:]
    after = results(sweep)
    assert len(after) == 4 and all(r["complete"] for r in after.values())
    # jobs actually run = result files rewritten: exactly the two interrupted ones
    rewritten = {
        name
        for name in after
        if name not in before or (sweep / name / "result.json").stat().st_mtime_ns != before[name]
    }
    assert rewritten == {"1", "2"}
    assert (second.stdout + second.stderr).count("complete result.json found, skipping") == 2
    assert "2 already complete" in second.stderr


@pytest.mark.slow
def test_submitit_local_runs_a_two_job_sweep(tmp_path):
    sweep = tmp_path / "sweep"
    proc = quadnav(
        "-m",
        "world=ramp,step",
        *FAST,
        "hydra/launcher=submitit_local",
        "hydra.launcher.timeout_min=10",
        "hydra.launcher.cpus_per_task=1",
        f"hydra.sweep.dir={sweep}",
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    rows = results(sweep)
    assert sorted(r["world"] for r in rows.values()) == ["ramp", "step"]
    assert all(r["status"] == "stopped" and r["complete"] for r in rows.values())
    assert any(sweep.glob(".submitit/*"))  # the jobs went through submitit


# ---- the experiment files ---------------------------------------------------------------------


def _compose(*overrides: str):
    from quadnav.app.config import compose

    return compose(list(overrides))


def _leaves(tree: dict, prefix=""):
    for key, value in tree.items():
        path = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from _leaves(value, path + ".")
        else:
            yield path


@pytest.mark.parametrize(
    "name, worlds",
    [
        ("paper", "flat,obstacle,fractal,blocks,terraces"),
        ("paper_code", "flat,obstacle,fractal"),
        ("random_trials", "fractal,obstacle"),
        ("terrain_suite", "flat,obstacle,blocks,terraces,fractal,cinder_blocks"),
        ("terrain_suite_sim", "flat,obstacle,blocks,terraces,fractal,cinder_blocks"),
        ("robustness_noise", "obstacle,blocks,terraces,fractal"),
        ("robustness_resolution", "obstacle,blocks,terraces,fractal"),
        ("robustness_blocks", "blocks"),
        ("robustness_terraces", "terraces"),
        ("robustness_fractal", "fractal"),
    ],
)
def test_experiments_are_sweeps(name, worlds):
    cfg = _compose(f"experiment={name}")
    assert str(cfg.hydra.mode) in ("MULTIRUN", "RunMode.MULTIRUN")
    assert cfg.hydra.sweeper.params.world == worlds
    assert cfg.hydra.sweep.dir == f"results/sweeps/{name}"


def test_paper_code_sets_only_existing_keys():
    """Every parameter the experiment sets exists without it (none silently ignored)."""
    base = _compose()
    spec = OmegaConf.to_container(OmegaConf.load(CONF_DIR / "experiment" / "paper_code.yaml"))
    keys = [k for k in _leaves(spec) if not k.startswith("hydra.")]
    assert len(keys) >= 10
    for key in keys:
        assert OmegaConf.select(base, key, default="__missing__") != "__missing__", key
    code = _compose("experiment=paper_code")
    assert (
        code.heightmap.resolution == 0.01
        and code.planner.body.w_h == 5.0
        and code.scatter.granularity == 0.06
    )


def test_random_trials_give_each_world_the_trial_poses():
    """The poses are drawn in the world stage (tests/test_trials.py); the config hands every
    world of the sweep the same random_poses."""
    for world in ("fractal", "obstacle"):
        cfg = _compose("experiment=random_trials", f"world={world}", "seed=3")
        assert OmegaConf.to_container(cfg.world.random_poses, resolve=True) == {
            "margin": 1.0,
            "min_distance": 3.0,
            "clearance": 1.0,
        }
    assert _compose("world=fractal").world.random_poses is None
