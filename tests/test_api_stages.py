"""The stages one by one (``quadnav.api.components``) give what ``quadnav.run`` gives.

Issue 18 asks that the Python API keep the stages usable on their own: here each stage is
called by hand, in the pipeline's order, and its value objects must equal those of the
whole chain on the same options (the step world: a known 0.1 m step, planned in seconds).
"""

from __future__ import annotations

import numpy as np
import pytest

import quadnav
from quadnav.api import components
from quadnav.errors import ConfigError
from quadnav.maps.terrain import terrain_maps

OPTIONS = {"heightmap.resolution": 0.05, "cache": "off", "stop_after": "steps"}


def test_stages_called_one_by_one_match_the_whole_chain(tmp_path):
    whole = quadnav.run(world="step", overrides=OPTIONS, out_dir=tmp_path / "run")
    assert whole.status == "stopped" and whole.footsteps is not None

    parts, settings = components(world="step", overrides=OPTIONS)
    world = parts.world.build()
    robot = parts.robot()
    try:
        # the same generator, seeded the same way, in the same order as quadnav.pipeline
        rng = np.random.default_rng(settings.seed)
        height = parts.heightmap.build(world, rng)
        spacing = settings.scatter_spacing(robot.spec)  # scatter.granularity, or the robot's
        maps = terrain_maps(height, parts.costmap, spacing, settings.scatter_max_cost)
        body = parts.body.plan(maps, world.region, robot.spec.base_state, world.start, world.goal)
        steps = parts.steps.plan(maps, body, robot.spec, robot.reach, world.start, world.goal)
    finally:
        robot.close()

    np.testing.assert_array_equal(maps.cost.data, whole.maps.cost.data)
    np.testing.assert_allclose(body.poses, whole.body_path.poses)
    assert steps.n_steps == whole.footsteps.n_steps == whole.row["n_steps"] > 0
    # a one-line repr (a notebook cell ending in `result` shows this, not every array)
    assert repr(whole) == (
        f"Result(world='step', robot='robosimian', status='stopped', success=False, "
        f"out_dir='{tmp_path / 'run'}')"
    )
    # and the Result's own pointers into the run directory
    assert whole.trace_path.is_file() and whole.trace_path.stat().st_size > 0
    assert [p.name for p in whole.figures] == ["cost_map.png"]  # no motion: no motion figures


def test_components_refuse_bad_input_before_any_work():
    with pytest.raises(ConfigError, match="planner/body.*no_such_planner.*astar"):
        components(world="step", overrides={"planner/body": "no_such_planner"})


def test_run_reports_an_unknown_key_as_config_error():
    with pytest.raises(ConfigError, match="planner.steps.no_such_weight"):
        quadnav.run(world="step", overrides={"planner.steps.no_such_weight": 2.0})
