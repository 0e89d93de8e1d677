"""AStarStepPlanner on hand-made terrain: known answers for the report's step-sequence A*."""

from __future__ import annotations

import time

import numpy as np
import pytest
from step_fixtures import BASE, flat_maps, make_reach, make_robot, straight_path

from quadnav.errors import ConfigError, StageFailure
from quadnav.maps.scatter import build_scatter
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.steps.astar import AStarStepPlanner
from quadnav.planning.steps.heuristic import step_cost_rate
from quadnav.planning.steps.path_track import PathTrack
from quadnav.planning.steps.stability import stance_margin
from quadnav.planning.steps.torso_estimate import base_state_feet, estimate_torso
from quadnav.planning.steps.validity import kinematically_valid

DL = 0.175
GRANULARITY = 0.1


def all_stances(plan) -> np.ndarray:
    return np.vstack([plan.initial[None], plan.stances])


def step_lengths(plan) -> np.ndarray:
    before = all_stances(plan)[:-1]
    return np.linalg.norm(
        plan.targets[:, :2] - before[np.arange(plan.n_steps), plan.legs - 1, :2], axis=1
    )


@pytest.fixture(scope="module")
def flat():
    return flat_maps()


@pytest.fixture(scope="module")
def flat_plan(flat):
    from step_fixtures import make_reach, make_robot

    return AStarStepPlanner().plan(
        flat, straight_path(), make_robot(), make_reach(), (0.0, 0.0, 0.0), (4.0, 0.0, 0.0)
    )


def test_flat_reaches_the_goal_standing_square(flat_plan):
    final = estimate_torso(flat_plan.stances[-1])
    assert np.hypot(final[0] - 4.0, final[1]) < 0.1 and abs(final[2]) < 0.1
    # a whole number of cycles, ending on the goal's base-state feet (to the foothold grid)
    assert flat_plan.n_steps % 4 == 0
    np.testing.assert_allclose(
        flat_plan.stances[-1, :, :2],
        base_state_feet(np.array(BASE), np.array([4.0, 0.0, 0.0])),
        atol=0.5 * GRANULARITY + 1e-9,
    )


def test_flat_moves_legs_in_the_step_order(flat_plan):
    assert flat_plan.n_steps >= 4 * 4.0 / (DL + GRANULARITY)  # no leaps
    expected = np.resize([3, 2, 4, 1], flat_plan.n_steps)
    np.testing.assert_array_equal(flat_plan.legs, expected)
    # exactly one foot moves per step, the one named
    stances = all_stances(flat_plan)
    moved = np.any(stances[1:] != stances[:-1], axis=2)
    assert np.all(moved.sum(axis=1) <= 1)
    assert np.all(moved[np.arange(flat_plan.n_steps), flat_plan.legs - 1] | ~moved.any(axis=1))


def test_flat_steps_are_about_dl(flat_plan):
    lengths = step_lengths(flat_plan)
    # footholds sit on a 0.1 m grid, so a step of dL = 0.175 m lands within one grid cell of it
    assert np.all(np.abs(lengths[:-4] - DL) <= GRANULARITY), lengths
    assert np.median(lengths) == pytest.approx(DL, abs=GRANULARITY / 2)


def test_flat_every_state_is_valid(flat_plan):
    from step_fixtures import make_reach

    assert np.all(kinematically_valid(all_stances(flat_plan), make_reach().pair_distance))


def test_flat_reports_search_metrics_and_margin(flat_plan):
    assert flat_plan.expansions >= flat_plan.n_steps and flat_plan.search_s > 0
    # the crawl's support triangle from a square robosimian stance: a third of the shortest altitude
    square_margin = 1.34 * 1.22 / np.hypot(1.34, 1.22) / 3
    assert flat_plan.min_stability_margin_m == pytest.approx(square_margin, abs=0.03)
    stances = all_stances(flat_plan)[:-1, :, :2]
    assert flat_plan.min_stability_margin_m == pytest.approx(
        stance_margin(stances, flat_plan.legs, "support_centroid").min()
    )
    assert flat_plan.indices.shape == (flat_plan.n_steps + 1, 4)


def test_report_shift_settles_at_eight_fifths_dl(flat, robot, reach):
    # without the phase correction each foot aims dL ahead of the *mean* of the feet
    plan = AStarStepPlanner(phase_correction=False).plan(
        flat, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0)
    )
    assert np.median(step_lengths(plan)) == pytest.approx(8 / 5 * DL, abs=GRANULARITY / 2)


def test_no_foothold_above_the_cost_threshold(robot, reach):
    maps = flat_maps(obstacle=(1.6, 0.5, 1.8, 0.7))  # a 0.2 m box on the left feet's line
    # (~4800 expansions: the wall-clock budget must not decide this test on a loaded machine)
    planner = AStarStepPlanner(max_time_s=60.0)
    plan = planner.plan(maps, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0))
    xy = all_stances(plan)[..., :2].reshape(-1, 2)
    cost = maps.cost.value_at(xy[:, 0], xy[:, 1])
    ix, iy = maps.cost.world_to_cell(xy[:, 0], xy[:, 1])
    assert np.all(maps.cost.data[iy, ix] <= 0.9)
    inside = (xy[:, 0] >= 1.5) & (xy[:, 0] <= 1.9) & (xy[:, 1] >= 0.4) & (xy[:, 1] <= 0.8)
    assert not inside.any()
    assert np.all(np.isfinite(cost))
    assert np.all(kinematically_valid(all_stances(plan), reach.pair_distance))


def box_beside_costly_ground() -> TerrainMaps:
    """A 0.5 m box with a cheap top just left of the left feet's line; costly ground on the line."""
    maps = flat_maps()
    gx, gy = maps.height.mesh_xy()
    along = (gx >= 1.5) & (gx <= 2.3)
    maps.height.data[along & (gy >= 0.75) & (gy <= 1.1)] = 0.5
    maps.cost.data[along & (gy >= 0.45) & (gy < 0.75)] = 0.9
    return TerrainMaps(
        maps.height, maps.gradient, maps.cost, build_scatter(maps.height, maps.cost, 0.1, 0.9)
    )


def test_a_foothold_out_of_a_legs_vertical_reach_is_rejected(robot, reach):
    # the cost map alone would put the left feet on the cheap box top, not the costly ground
    maps = box_beside_costly_ground()
    anywhere = AStarStepPlanner(max_height_diff_m=10.0, shift_3d=False).plan(
        maps, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0)
    )
    assert np.any(all_stances(anywhere)[..., 2] > 0.4)
    plan = AStarStepPlanner().plan(maps, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0))
    assert np.all(all_stances(plan)[..., 2] < 0.3)
    # the 3-D reach of the torso-shift check alone keeps them off too (0.5 m up)
    reach3d = AStarStepPlanner(max_height_diff_m=10.0).plan(
        maps, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0)
    )
    assert np.all(all_stances(reach3d)[..., 2] < 0.3)


def test_unreachable_goal_ends_with_no_step_plan_inside_the_budget(robot, reach):
    maps = flat_maps(obstacle=(1.5, -1.5, 3.0, 1.5))  # an untraversable band across the whole map
    planner = AStarStepPlanner(max_expansions=1500)
    began = time.perf_counter()
    with pytest.raises(StageFailure) as info:
        planner.plan(maps, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0))
    elapsed = time.perf_counter() - began
    failure = info.value
    assert failure.status == "no_step_plan"
    assert 0 < failure.metrics["step_expansions"] <= 1500
    assert 0 < failure.metrics["step_search_s"] <= elapsed  # seconds, the search's own
    assert "goal" in failure.message
    # where it stalled: short of the band, every foot of the stance it got furthest with
    # before it (and whose turn it was there)
    progress = failure.metrics["step_progress_m"]
    assert 0.2 < progress < 1.5
    assert f"it got {progress:.2f} m along the body path's" in failure.message
    feet, leg = failure.metrics["step_stall"]
    assert feet.shape == (4, 3) and np.all(feet[:, 0] < 1.5) and leg in (1, 2, 3, 4)
    assert sum(failure.metrics["step_rejections"].values()) > 0


def test_the_wall_clock_budget_ends_the_search(robot, reach):
    maps = flat_maps(obstacle=(1.5, -1.5, 3.0, 1.5))
    with pytest.raises(StageFailure, match="max_time_s=0.05") as info:
        AStarStepPlanner(max_time_s=0.05).plan(
            maps, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0)
        )
    assert info.value.metrics["step_rejections"]["budget"] == 1


def test_budget_counts_one_only_when_a_budget_ended_the_search(flat, robot, reach):
    """``step_rejections['budget']``, as the body planner's: 1 when the expansion (or CPU)
    budget ended the search, 0 when it planned, or when it ran out of moves."""
    with pytest.raises(StageFailure, match="max_expansions=5") as info:
        AStarStepPlanner(max_expansions=5).plan(
            flat, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0)
        )
    assert info.value.metrics["step_rejections"]["budget"] == 1
    plan = AStarStepPlanner().plan(flat, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0))
    assert plan.rejections["budget"] == 0
    # every successor out of reach (a 1 cm successor radius): the open list empties first
    with pytest.raises(StageFailure, match="ran out of states") as info:
        AStarStepPlanner(successor_radius=0.01).plan(
            flat, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0)
        )
    assert info.value.metrics["step_rejections"]["budget"] == 0


def test_a_start_off_the_footholds_fails_clearly(robot, reach):
    maps = flat_maps(obstacle=(0.4, 0.3, 1.0, 0.9))  # the front-left foot's start is on the box
    with pytest.raises(StageFailure, match="limb 1"):
        AStarStepPlanner().plan(maps, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0))


def test_turning_path_is_followed(flat, robot, reach):
    # a quarter arc of radius 2 m: the estimated torso ends at the goal heading
    theta = np.linspace(0.0, np.pi / 2, 60)
    poses = np.column_stack([2.0 * np.sin(theta), 2.0 - 2.0 * np.cos(theta), theta]) + (
        1.0,
        -1.0,
        0.0,
    )
    from quadnav.planning.body.base import BodyPath

    maps = flat_maps(region=(-1.5, -2.5, 5.5, 3.5))
    goal = tuple(poses[-1])
    plan = AStarStepPlanner().plan(
        maps, BodyPath(poses, 0.0, 0, 0.0), robot, reach, tuple(poses[0]), goal
    )
    final = estimate_torso(plan.stances[-1])
    assert np.hypot(final[0] - goal[0], final[1] - goal[1]) < 0.1
    assert abs(final[2] - goal[2]) < 0.1
    assert np.all(kinematically_valid(all_stances(plan), reach.pair_distance))


def test_the_plan_is_deterministic(flat, robot, reach):
    a = AStarStepPlanner().plan(flat, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0))
    b = AStarStepPlanner().plan(flat, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0))
    np.testing.assert_array_equal(a.indices, b.indices)


@pytest.mark.parametrize(
    ("params", "key"),
    [
        ({"dl": -1.0}, "planner.steps.dl=-1.0"),
        ({"w_x": -2.0}, "planner.steps.w_x=-2.0"),
        ({"max_expansions": 0}, "planner.steps.max_expansions=0"),
        ({"heuristic": "magic"}, "planner.steps.heuristic=magic"),
        ({"stability_point": "knee"}, "planner.steps.stability_point=knee"),
        ({"successor_radius": 0.0}, "planner.steps.successor_radius=0.0"),
        ({"w_shift": -1.0}, "planner.steps.w_shift=-1.0"),
        ({"inflate_factor": 1.0}, "planner.steps.inflate_factor=1.0"),
        ({"max_inflation": 0.5}, "planner.steps.max_inflation=0.5"),
        ({"inflate_after": -1}, "planner.steps.inflate_after=-1"),
        ({"commit_m": -0.5}, "planner.steps.commit_m=-0.5"),
        ({"commit_m": float("inf")}, "planner.steps.commit_m=inf"),
        ({"stall_radius_scale": 0.5}, "planner.steps.stall_radius_scale=0.5"),
        ({"lazy_checks": "yes"}, "planner.steps.lazy_checks=yes"),
        ({"check_ahead": 0}, "planner.steps.check_ahead=0"),
        ({"limb_clearance_m": -0.01}, "planner.steps.limb_clearance_m=-0.01"),
        ({"limb_clearance_m": True}, "planner.steps.limb_clearance_m=True"),
        ({"w_typo": 1.0}, "unknown parameter"),
        # the keys that must be finite and > 0: each bound, not only the type
        ({"goal_threshold": 0.0}, "planner.steps.goal_threshold=0.0: must be > 0"),
        ({"max_height_diff_m": -0.1}, "planner.steps.max_height_diff_m=-0.1: must be > 0"),
        ({"max_time_s": float("inf")}, "planner.steps.max_time_s=inf: must be > 0"),
        ({"w_h": float("nan")}, "planner.steps.w_h=nan: must be > 0"),
    ],
)
def test_bad_parameters_name_the_key(params, key):
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        AStarStepPlanner(**params)


def costly_end_maps(cost_from_x: float = 3.0, cost: float = 0.6) -> TerrainMaps:
    """Flat ground whose footholds cost ``cost`` from ``cost_from_x`` on (the last metres)."""
    maps = flat_maps()
    gx, _ = maps.cost.mesh_xy()
    c = maps.cost.with_data(np.where(gx >= cost_from_x, cost, 0.0))
    return TerrainMaps(maps.height, maps.gradient, c, build_scatter(maps.height, c, 0.1, 0.9))


def test_the_local_cost_to_go_knows_the_costly_end(robot, reach):
    """The step-cost rate per metre at a path vertex is the four feet's typical step costs
    / dL: on free ground the parabola's mean over the 0.1 m grid's rounding
    (w_x + w_y) g^2 / 12 (more than the cheapest successor there: the base-state feet sit
    0.03 m along and 0.01 m across from footholds), plus w_c * the foothold cost where
    every foothold in reach is costly; with
    footholds costing 0.6 over the last metre of a 4 m path, the start's mean rate ahead is
    a quarter of the costly rate more than the free one (to the half-metre ramp where the
    feet straddle x = 3), and the search that knows it goes straight, where the one using
    the whole path's median (0: most footholds near the path are free) spreads wide."""
    maps = costly_end_maps()
    path = straight_path()
    planner = AStarStepPlanner()
    track = PathTrack(path.poses)
    radius = [float(r) for r in reach.foot_radius]
    rate = step_cost_rate(planner.cfg, maps.scatter, track, np.array(BASE), radius, DL)
    free = 4 * (20.0 + 5.0) * GRANULARITY**2 / 12.0 / DL
    costly = free + 4 * 0.6 / DL
    x = track.xy[:, 0]
    np.testing.assert_allclose(rate[x <= 3.0 - 0.67 - 0.3], free)  # every foot before x = 3
    np.testing.assert_allclose(rate[x >= 3.0 + 0.67 + 0.3], costly)  # every foot past it
    mean0 = float(track.mean_rate_to_go(rate)[0])
    assert free + 0.2 * (costly - free) < mean0 < free + 0.5 * (costly - free)
    goal = (4.0, 0.0, 0.0)
    # one state at a time: how wide the search goes is the heuristic's doing
    local = AStarStepPlanner(expand_batch=1).plan(maps, path, robot, reach, (0.0, 0.0, 0.0), goal)
    assert local.expansions <= 3 * local.n_steps  # (145 expansions for 72 steps)
    median = AStarStepPlanner(h_cost_to_go=False, max_expansions=1000, expand_batch=1)
    with pytest.raises(StageFailure):  # (> 4000 expansions: it spreads wide before x = 3)
        median.plan(maps, path, robot, reach, (0.0, 0.0, 0.0), goal)


def test_a_stalled_search_grows_its_heuristic_weight_and_gets_through(robot, reach):
    """The costly-end world with the whole path's median step cost in the heuristic (which
    does not know that the last metre is dear): plain A* fills the plateau of f in front of
    it and spends 3000 expansions there; with the stall inflation the heuristic's weight grows
    1.5x every 256 stalled expansions, to 4x, and the search gets through, with a plan within
    5 % of the cost of the informed search's (which never stalls, so never inflates). The
    weight is kept grown here (commit_m = 0): the whole last metre is one plateau to this
    heuristic, and each return to weight 1 would stall again (test_search_loop.py tests
    the commit)."""
    maps, path, goal = costly_end_maps(), straight_path(), (4.0, 0.0, 0.0)
    start = (0.0, 0.0, 0.0)
    informed = AStarStepPlanner(expand_batch=1).plan(maps, path, robot, reach, start, goal)
    assert informed.inflation == 1.0
    params = {"h_cost_to_go": False, "max_expansions": 3000, "expand_batch": 1}
    params |= {"inflate_after": 256, "max_inflation": 4.0, "commit_m": 0.0}
    with pytest.raises(StageFailure, match="max_expansions"):
        AStarStepPlanner(**{**params, "inflate_after": 0}).plan(
            maps, path, robot, reach, start, goal
        )
    grown = AStarStepPlanner(**params).plan(maps, path, robot, reach, start, goal)
    assert grown.inflation == 4.0
    assert grown.expansions < 3000
    assert informed.cost <= grown.cost < 1.05 * informed.cost


def test_a_foothold_straddling_a_block_edge_is_never_chosen():
    """A 0.15 m block under the left feet's line, its faces 1.5 cm past the foothold grid's
    x = 1.5 and 2.5 (a foot's sphere on those footholds would cut into the face): with the
    cost model's keep-out no chosen foothold lies closer than edge_clearance_m = 0.06 m to a
    face, while flat footholds 0.1 m away are in reach; without it (the report's cost map)
    the plan stands on one of them."""
    from quadnav.maps.grid_map import GridMap
    from quadnav.maps.report_cost import ReportCostModel
    from quadnav.maps.terrain import terrain_maps

    height = GridMap.from_region((-1.5, -1.5, 5.5, 1.5), 0.02, name="height")
    gx, gy = height.mesh_xy()
    block = (gx > 1.515) & (gx < 2.515) & (gy > 0.3) & (gy < 0.9)
    height = height.with_data(np.where(block, 0.15, 0.0))

    def face_distance(plan) -> np.ndarray:
        xy = all_stances(plan)[..., :2].reshape(-1, 2)
        near_line = np.abs(xy[:, 1] - 0.6) < 0.35
        return np.minimum(np.abs(xy[near_line, 0] - 1.515), np.abs(xy[near_line, 0] - 2.515))

    def plan_on(cost_model):
        maps = terrain_maps(height, cost_model)
        robot, reach = make_robot(), make_reach()
        return AStarStepPlanner().plan(maps, straight_path(), robot, reach, (0, 0, 0), (4, 0, 0))

    kept = plan_on(ReportCostModel())
    assert face_distance(kept).min() >= 0.06
    report = plan_on(ReportCostModel(edge_clearance_m=0.0))
    assert face_distance(report).min() < 0.05
