"""Sweep progress: counting the jobs of a sweep, and the finished ones from the run directories."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.app.progress import count_jobs, sweep_status
from quadnav.errors import ConfigError
from quadnav.io.results import empty_row, write_result
from quadnav.world.poses import trial_poses


def test_count_jobs_of_the_readme_sweep():
    assert (
        count_jobs(["world=flat,obstacle,fractal", "planner/body=astar,ompl", "seed=range(5)"])
        == 30
    )
    assert count_jobs(["seed=3", "heightmap.resolution=0.1"]) == 1
    assert count_jobs([]) == 1


def test_count_jobs_with_sweeper_params():
    params = {"world": "flat,obstacle,fractal", "seed": "range(20)"}
    assert count_jobs(["experiment=paper"], params) == 60
    assert count_jobs(["seed=range(3)"], params) == 9  # the command line wins for the same key


def test_sweep_status_counts_results(tmp_path):
    for i, status in enumerate(("ok", "no_body_path", "ok")):
        write_result(tmp_path / str(i), {**empty_row(), "status": status})
    (tmp_path / "3").mkdir()  # a job still running: no result yet
    write_result(tmp_path / "4", {**empty_row(), "status": "error"}, complete=False)  # interrupted
    assert sweep_status(tmp_path) == (3, 1)


def test_trial_poses_are_seeded_inside_and_apart():
    region = (0.0, 0.0, 10.0, 6.0)
    poses = [trial_poses(seed, region, margin=1.0, min_distance=3.0) for seed in range(50)]
    assert poses[7] == trial_poses(7, region, 1.0, 3.0)
    assert len({tuple(s) for s, _ in poses}) == 50
    for start, goal in poses:
        for x, y, yaw in (start, goal):
            assert 1.0 <= x <= 9.0 and 1.0 <= y <= 5.0 and -np.pi <= yaw <= np.pi
        assert np.hypot(goal[0] - start[0], goal[1] - start[1]) >= 3.0


def test_trial_poses_reject_impossible_margins():
    with pytest.raises(ConfigError, match="world.random_poses.margin"):
        trial_poses(0, (0, 0, 2, 2), margin=1.5)
    with pytest.raises(ConfigError, match="world.random_poses.min_distance"):
        trial_poses(0, (0, 0, 4, 4), margin=1.0, min_distance=5.0)


def test_sweep_failures_names_every_job_that_did_not_succeed(tmp_path):
    from quadnav.app.progress import sweep_failures

    statuses = ("ok", "ik_failure", "stopped", "no_step_plan")
    for i, status in enumerate(statuses):
        write_result(tmp_path / f"job{i}", {**empty_row(), "world": "flat", "status": status})
    write_result(tmp_path / "job4", {**empty_row(), "status": "error"}, complete=False)
    assert sweep_failures(tmp_path) == {
        "job1": "ik_failure",
        "job3": "no_step_plan",
        "job4": "error",  # left incomplete: the sweep has ended, so it failed
    }
    assert sweep_status(tmp_path) == (4, 2)
