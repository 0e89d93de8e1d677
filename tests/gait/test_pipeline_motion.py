"""The motion stage end to end: quadnav.app.runner.run on a short flat crawl."""

from __future__ import annotations

import json
import time

import pytest

from quadnav.app import runner
from quadnav.io import pickles


@pytest.mark.slow
def test_pipeline_runs_the_crawl_and_writes_its_metrics(cfg_factory, tmp_path):
    cfg = cfg_factory(
        "world=flat", "world.goal=[2.2,3.0,0.0]", "gait.cspace_planner=none", "save_motion=true"
    )
    began = time.perf_counter()
    row = runner.run(cfg, tmp_path / "run", skip_complete=False)
    elapsed = time.perf_counter() - began
    assert row["status"] == "ok", row.get("message")
    assert row["ik_failures"] == 0
    assert row["self_collision_s"] == 0.0
    assert row["env_collision_s"] == 0.0
    assert row["min_stability_margin_m"] > 0
    assert row["goal_reached"] is True
    assert 0 < row["control_loop_s"] < elapsed  # wall seconds, part of the run's
    saved = json.loads((tmp_path / "run" / "result.json").read_text())
    assert saved["ik_failures"] == 0
    plan = pickles.load(tmp_path / "run" / "plan.pkl")
    motion = plan["motion"]
    assert motion.n_ticks == row["n_ticks"]
    # motion time, not wall time: the last tick's, n_ticks - 1 control periods in
    assert row["motion_duration_s"] == pytest.approx((motion.n_ticks - 1) * motion.dt)
    assert row["motion_duration_s"] == pytest.approx(motion.times[-1] - motion.times[0])
    assert motion.joint_names
    # without save_motion (the default) plan.pkl is the plan alone: a few kB
    cfg = cfg_factory("world=flat", "world.goal=[2.2,3.0,0.0]", "gait.cspace_planner=none")
    runner.run(cfg, tmp_path / "lean", skip_complete=False)
    lean = pickles.load(tmp_path / "lean" / "plan.pkl")
    assert set(lean) == {"body_path", "footsteps"}
    assert (tmp_path / "lean" / "plan.pkl").stat().st_size < 200_000
