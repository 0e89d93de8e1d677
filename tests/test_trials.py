"""experiment=random_trials: poses clear of obstacles, the obstacle layout from the seed, and
the drawn poses in result.json."""

from __future__ import annotations

import json

import pytest

from quadnav.app.config import build, compose
from quadnav.app.trials import clearance_to, obstacle_footprints, trial_poses, world_generator
from quadnav.errors import ConfigError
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
    with pytest.raises(ConfigError, match="trial.clearance"):
        trial_poses(0, REGION, footprints=[(0.0, 0.0, 10.0, 6.0)], clearance=1.0, tries=50)


def test_fixed_obstacle_world_poses_clear_of_its_boxes():
    for seed in range(5):
        cfg = compose(
            [
                "experiment=random_trials",
                "world=obstacle",
                "trial.obstacle_layout=fixed",
                f"seed={seed}",
            ]
        )
        assert cfg.world.layout == "fixed"
        gen = build(cfg.world, WorldGenerator, "world")
        feet = list(gen.footprints().values())
        assert len(feet) == 3
        for pose in (cfg.world.start, cfg.world.goal):
            assert clearance_to(list(pose)[:2], feet) >= float(cfg.trial.clearance)


def test_random_trials_obstacle_world_is_laid_out_from_the_seed():
    layouts = []
    for seed in range(5):
        cfg = compose(["experiment=random_trials", "world=obstacle", f"seed={seed}"])
        assert cfg.world.layout == "random"
        gen = build(cfg.world, WorldGenerator, "world")
        world = gen.build()  # the layout exists for the drawn poses
        feet = list(gen.footprints().values())
        for pose in (world.start, world.goal):
            assert clearance_to(pose[:2], feet) >= gen.pose_clearance
        layouts.append(feet)
    assert len({json.dumps(f) for f in layouts}) == 5
    # the plain obstacle world is unchanged by all this
    assert compose(["world=obstacle"]).world.layout == "fixed"


def test_footprints_of_a_world_without_obstacles():
    cfg = compose(["experiment=random_trials", "world=flat", "seed=1"])
    gen = world_generator({k: cfg.world[k] for k in cfg.world if k not in ("start", "goal")})
    assert obstacle_footprints(gen) == []


def test_result_row_carries_the_drawn_poses(tmp_path):
    from quadnav.app.runner import run

    cfg = compose(["experiment=random_trials", "world=obstacle", "seed=2", "stop_after=world"])
    row = run(cfg, tmp_path / "run")
    assert row["status"] == "stopped"
    saved = json.loads((tmp_path / "run" / "result.json").read_text())
    assert saved["world_start"] == pytest.approx(list(cfg.world.start))
    assert saved["world_goal"] == pytest.approx(list(cfg.world.goal))
