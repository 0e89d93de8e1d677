"""world=obstacle with layout=random: seeded, reproducible, and the fixed layout's constraints."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.errors import ConfigError
from quadnav.world.obstacle import ObstacleWorld, segment_crosses
from quadnav.world.poses import trial_poses

REGION = [0.0, 0.0, 10.0, 6.0]
START, GOAL = [1.5, 3.0, 0.0], [8.5, 3.0, 0.0]


def rect_gap(r, s) -> float:
    dx = max(s[0] - r[2], 0.0, r[0] - s[2])
    dy = max(s[1] - r[3], 0.0, r[1] - s[3])
    return float(np.hypot(dx, dy))


def point_gap(p, r) -> float:
    return rect_gap((p[0], p[1], p[0], p[1]), r)


def obstacle(seed=0, start=START, goal=GOAL, layout="random", **kw) -> ObstacleWorld:
    return ObstacleWorld("obstacle", REGION, start, goal, seed=seed, layout=layout, **kw)


def check_constraints(gen: ObstacleWorld, start, goal) -> None:
    feet = gen.footprints()
    assert set(feet) == {"box_a", "box_b", "platform"}
    for key, r in feet.items():
        assert REGION[0] <= r[0] and REGION[1] <= r[1] and r[2] <= REGION[2] and r[3] <= REGION[3]
        # sizes are the configured ones
        assert r[2] - r[0] == pytest.approx(gen.boxes[key][1][0])
        # start and goal clear of every footprint by the robot's footprint
        assert min(point_gap(start, r), point_gap(goal, r)) >= gen.pose_clearance - 1e-9
    # the tall box_a stands across the straight start -> goal line, with a way around it
    assert segment_crosses(start, goal, feet["box_a"], inside=0.2)
    a = feet["box_a"]
    room = (a[0] - REGION[0], a[1] - REGION[1], REGION[2] - a[2], REGION[3] - a[3])
    assert max(room) >= 2.5
    # tall boxes >= 2.5 m apart; the platform overlaps neither
    assert rect_gap(feet["box_a"], feet["box_b"]) >= 2.5 - 1e-9
    assert rect_gap(feet["platform"], feet["box_a"]) > 0
    assert rect_gap(feet["platform"], feet["box_b"]) > 0


def test_default_layout_is_the_built_in_world():
    feet = ObstacleWorld("obstacle", REGION, START, GOAL).footprints()
    assert feet["box_a"][:2] == pytest.approx((3.2537, 1.8537))
    assert feet["box_b"][:2] == pytest.approx((7.2537, 0.1537))
    assert feet["platform"][:2] == pytest.approx((5.0037, 3.6037))
    # the fixed layout ignores the seed
    assert ObstacleWorld("o", REGION, START, GOAL, seed=5).footprints() == feet


def test_random_layout_is_seeded_and_reproducible():
    a, again, other = obstacle(3).footprints(), obstacle(3).footprints(), obstacle(4).footprints()
    assert a == again
    assert a != other
    assert a != ObstacleWorld("obstacle", REGION, START, GOAL).footprints()


def test_random_layouts_meet_the_constraints_over_20_seeds():
    for seed in range(20):
        check_constraints(obstacle(seed), START, GOAL)


def test_random_layouts_around_random_poses_meet_the_constraints():
    """What experiment=random_trials does: poses from the seed, the boxes placed around them."""
    built = 0
    for seed in range(20):
        gen = obstacle(seed)
        start, goal = trial_poses(
            seed, REGION, 1.0, 3.0, accept=lambda s, g, gen=gen: gen.random_layout(s, g) is not None
        )
        world = obstacle(seed, start, goal)
        check_constraints(world, start, goal)
        built += len(world.build().obstacles)
    assert built == 60


def test_the_built_meshes_are_the_footprints():
    gen = obstacle(7)
    world = gen.build()
    for key, r in gen.footprints().items():
        lo, hi = world.obstacles[key].bounds
        np.testing.assert_allclose([lo[0], lo[1], hi[0], hi[1]], r, atol=1e-9)
        assert hi[2] == pytest.approx(gen.boxes[key][1][2])


def test_impossible_random_layout_is_a_config_error():
    # start and goal 1.5 m apart: no 1.5 m box fits across the line 1 m clear of both
    gen = obstacle(0, [4.0, 3.0, 0.0], [5.5, 3.0, 0.0])
    with pytest.raises(ConfigError, match="world.layout=random"):
        gen.build()


def test_bad_layout_parameters():
    with pytest.raises(ConfigError, match="world.layout='grid'"):
        obstacle(layout="grid")
    with pytest.raises(ConfigError, match="world.gap"):
        obstacle(gap=-1.0)
