"""experiment=random_trials and the terrain suite's flat world: start and goal drawn from the
seed as a plain step of the world stage (``world.random_poses``, quadnav.world.poses), clear
of obstacles, the obstacle layout from the seed, and the drawn poses in result.json."""

from __future__ import annotations

import json

import numpy as np
import pytest

from quadnav.app.config import build, compose
from quadnav.errors import ConfigError
from quadnav.world.poses import RandomPoses, clearance_to, trial_poses
from quadnav.world.world import WorldGenerator

REGION = (0.0, 0.0, 10.0, 6.0)


def test_clearance_to_known_answers():
    feet = [(2.0, 2.0, 4.0, 3.0)]
    assert clearance_to([1.0, 2.5], feet) == pytest.approx(1.0)
    assert clearance_to([5.0, 4.0], feet) == pytest.approx(2**0.5)
    assert clearance_to([3.0, 2.5], feet) == 0.0
    assert clearance_to([3.0, 2.5], []) == float("inf")


def test_poses_stand_clear_of_footprints():
    # a wall of boxes over the middle of the region: poses must avoid all of it
    feet = [(3.0, 0.0, 7.0, 4.5)]
    for seed in range(30):
        start, goal = trial_poses(seed, REGION, 1.0, 3.0, footprints=feet, clearance=1.0)
        assert clearance_to(start[:2], feet) >= 1.0 and clearance_to(goal[:2], feet) >= 1.0
        assert ((start[0] - goal[0]) ** 2 + (start[1] - goal[1]) ** 2) ** 0.5 >= 3.0
    assert trial_poses(4, REGION, footprints=feet, clearance=1.0) == trial_poses(
        4, REGION, footprints=feet, clearance=1.0
    )


def test_no_room_is_a_config_error():
    with pytest.raises(ConfigError, match="world.random_poses.min_distance or .clearance"):
        trial_poses(0, REGION, footprints=[(0.0, 0.0, 10.0, 6.0)], clearance=1.0, tries=50)
    with pytest.raises(ConfigError, match=r"world.random_poses.margin='x': must be a number"):
        RandomPoses.from_mapping({"margin": "x"})
    with pytest.raises(ConfigError, match="unknown keys"):
        RandomPoses.from_mapping({"spread": 1.0})


def _world(*overrides):
    cfg = compose(list(overrides))
    gen = build(cfg.world, WorldGenerator, "world")
    return cfg, gen, gen.build()


def test_fixed_obstacle_world_poses_clear_of_its_boxes():
    starts = set()
    for seed in range(5):
        cfg, gen, world = _world(
            "experiment=random_trials",
            "world=obstacle",
            "trial.obstacle_layout=fixed",
            f"seed={seed}",
        )
        assert cfg.world.layout == "fixed"
        feet = list(gen.footprints().values())
        assert len(feet) == 3
        for pose in (world.start, world.goal):
            assert clearance_to(pose[:2], feet) >= cfg.trial.poses.clearance
        starts.add(world.start)
    assert len(starts) == 5  # every seed draws its own


def test_random_trials_obstacle_world_is_laid_out_from_the_seed():
    layouts = []
    for seed in range(5):
        cfg, gen, world = _world("experiment=random_trials", "world=obstacle", f"seed={seed}")
        assert cfg.world.layout == "random"
        feet = list(gen.footprints().values())
        for pose in (world.start, world.goal):
            assert clearance_to(pose[:2], feet) >= gen.pose_clearance
        layouts.append(feet)
    assert len({json.dumps(f) for f in layouts}) == 5
    # the plain obstacle world is unchanged by all this
    _, _, plain = _world("world=obstacle")
    assert plain.start == (1.5, 3.0, 0.0) and plain.goal == (8.5, 3.0, 0.0)


def test_terrain_suite_flat_world_draws_poses_7_m_apart():
    drawn = []
    for seed in range(10):
        _, _, world = _world("experiment=terrain_suite", "world=flat", f"seed={seed}")
        d = np.hypot(world.goal[0] - world.start[0], world.goal[1] - world.start[1])
        assert d >= 7.0
        drawn.append(world.start)
    assert len(set(drawn)) == 10
    _, _, again = _world("experiment=terrain_suite", "world=flat", "seed=3")
    assert again.start == drawn[3]  # seeded


def test_result_row_carries_the_drawn_poses(tmp_path):
    from quadnav.app.runner import run

    cfg, _, world = _world("experiment=random_trials", "world=obstacle", "seed=2")
    row = run(
        compose(["experiment=random_trials", "world=obstacle", "seed=2", "stop_after=world"]),
        tmp_path / "run",
    )
    assert row["status"] == "stopped"
    saved = json.loads((tmp_path / "run" / "result.json").read_text())
    assert saved["world_start"] == pytest.approx(list(world.start))
    assert saved["world_goal"] == pytest.approx(list(world.goal))
