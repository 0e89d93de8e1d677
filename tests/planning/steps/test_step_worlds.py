"""The step planner on the report's three built-in worlds, through the config and the stages."""

from __future__ import annotations

import time

import numpy as np
import pytest
from hydra.core.global_hydra import GlobalHydra

from quadnav.app.config import build, compose
from quadnav.errors import StageFailure
from quadnav.gait.support_region import fit_torso_xy_yaw, torso_target
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.maps.scatter import foothold_spacing
from quadnav.maps.terrain import terrain_maps
from quadnav.planning.body.base import BodyPlanner
from quadnav.planning.steps.astar import AStarStepPlanner
from quadnav.planning.steps.base import StepPlanner
from quadnav.planning.steps.torso_estimate import estimate_torso
from quadnav.planning.steps.validity import kinematically_valid
from quadnav.robot.model import RobotModel
from quadnav.world.world import WorldGenerator
from tests.world.worlds_from_conf import GENTLE_FRACTAL_OVERRIDES

# these tests are about the step planner, not terrain difficulty: the gentle fractal terrain
PINS: dict[str, tuple[str, ...]] = {"fractal": GENTLE_FRACTAL_OVERRIDES}


def _compose(*overrides: str):
    try:
        return compose(list(overrides))
    finally:
        GlobalHydra.instance().clear()


class Inputs:
    """Everything the steps stage receives, made by the stages before it (as pipeline.run does)."""

    def __init__(self, world_name: str, *overrides: str) -> None:
        cfg = _compose(f"world={world_name}", *overrides)
        self.cfg = cfg
        self.world = build(cfg.world, WorldGenerator, "world").build()
        self.robot = build(cfg.robot, RobotModel, "robot")
        height = build(cfg.heightmap, HeightMapper, "heightmap").build(
            self.world, np.random.default_rng(0)
        )
        self.spacing = foothold_spacing(cfg.scatter.granularity, self.robot.spec)
        cost = build(cfg.costmap, CostModel, "costmap")
        self.maps = terrain_maps(height, cost, self.spacing, cfg.scatter.max_cost)
        body = build(cfg.planner.body, BodyPlanner, "planner/body")
        self.path = body.plan(
            self.maps,
            self.world.region,
            self.robot.spec.base_state,
            self.world.start,
            self.world.goal,
        )
        self.planner = build(cfg.planner.steps, StepPlanner, "planner/steps")

    def plan(self, planner: StepPlanner | None = None, goal=None):
        w = self.world
        return (planner or self.planner).plan(
            self.maps, self.path, self.robot.spec, self.robot.reach, w.start, goal or w.goal
        )


_CACHE: dict[str, tuple[Inputs, object]] = {}


def world_plan(name: str):
    """(inputs, plan) of a built-in world, made once per test session."""
    if name not in _CACHE:
        inputs = Inputs(name, *PINS.get(name, ()))
        _CACHE[name] = (inputs, inputs.plan())
    return _CACHE[name]


def stances_of(plan) -> np.ndarray:
    return np.vstack([plan.initial[None], plan.stances])


@pytest.mark.parametrize("name", ["flat", "obstacle", "fractal"])
def test_every_world_reaches_its_goal_with_valid_states(name):
    inputs, plan = world_plan(name)
    gx, gy, gyaw = inputs.world.goal
    final = estimate_torso(plan.stances[-1])
    assert np.hypot(final[0] - gx, final[1] - gy) < 0.1, name
    np.testing.assert_array_equal(plan.legs, np.resize(inputs.robot.spec.step_order, plan.n_steps))
    assert np.all(kinematically_valid(stances_of(plan), inputs.robot.reach.pair_distance))
    # no foothold on a cell above the scatter list's cost threshold
    xy = stances_of(plan)[..., :2].reshape(-1, 2)
    ix, iy = inputs.maps.cost.world_to_cell(xy[:, 0], xy[:, 1])
    assert np.all(inputs.maps.cost.data[iy, ix] <= inputs.cfg.scatter.max_cost)
    assert plan.min_stability_margin_m > 0.1


def test_flat_world_steps_are_about_dl():
    inputs, plan = world_plan("flat")
    before = stances_of(plan)[:-1]
    lengths = np.linalg.norm(
        plan.targets[:, :2] - before[np.arange(plan.n_steps), plan.legs - 1, :2], axis=1
    )
    dl = inputs.cfg.planner.steps.dl or inputs.robot.spec.step_length  # null: the robot's dL
    assert np.all(np.abs(lengths - dl) <= inputs.spacing), lengths


def test_obstacle_world_puts_no_foot_on_an_obstacle():
    inputs, plan = world_plan("obstacle")
    xy = stances_of(plan)[..., :2].reshape(-1, 2)
    tall = {
        k: m for k, m in inputs.world.obstacles.items() if m.bounds[1, 2] > 0.3
    }  # the low platform is walkable
    assert tall
    for box_name, mesh in tall.items():
        (x0, y0, _), (x1, y1, _) = mesh.bounds
        inside = (xy[:, 0] >= x0) & (xy[:, 0] <= x1) & (xy[:, 1] >= y0) & (xy[:, 1] <= y1)
        assert not inside.any(), box_name


def test_a_goal_off_the_path_ends_with_no_step_plan_inside_the_budget():
    inputs, _ = world_plan("obstacle")
    # the goal on top of box_a: the path ends beside it, the torso can never get there
    planner = build(
        {**inputs.cfg.planner.steps, "max_expansions": 1000}, StepPlanner, "planner/steps"
    )
    with pytest.raises(StageFailure) as info:
        inputs.plan(planner, goal=(4.0, 2.6, 0.0))
    assert info.value.status == "no_step_plan"
    assert info.value.metrics["step_expansions"] <= 1000


def test_pipeline_writes_the_step_metrics(tmp_path):
    cfg = _compose("world=flat", "stop_after=steps")
    from quadnav.app import runner

    began = time.perf_counter()
    row = runner.run(cfg, tmp_path / "run")
    elapsed = time.perf_counter() - began
    assert row["status"] == "stopped", row["message"]  # (stop_after: planned, not walked)
    assert row["n_steps"] > 0 and row["step_expansions"] >= row["n_steps"]
    # seconds, a part of the run's: the maps and the body path took some of it too
    assert 0 < row["step_search_s"] < elapsed - row["map_build_s"] - row["hl_search_s"]
    assert (tmp_path / "run" / "plan.pkl").exists()


@pytest.mark.parametrize("name", ["obstacle", "fractal"])
def test_the_stability_term_widens_the_support(name):
    inputs, plan = world_plan(name)
    report = build({**inputs.cfg.planner.steps, "w_stability": 0.0}, StepPlanner, "planner/steps")
    assert plan.min_stability_margin_m >= inputs.plan(report).min_stability_margin_m


def empty_support_regions(inputs: Inputs, plan) -> int:
    """How many of the plan's steps leave the crawl no torso position (the gait's own test)."""
    spec, radii = inputs.robot.spec, inputs.robot.reach.range_radius
    empty = 0
    for k in range(plan.n_steps):
        leg, before, after = int(plan.legs[k]), plan.before(k), plan.stances[k]
        _, heading = fit_torso_xy_yaw(after[:, :2], spec.base_state)
        target = torso_target(
            before, after, leg, heading, spec.base_state, radii, spec.support_margin
        )
        empty += int(target.empty)
    return empty


def test_every_step_leaves_the_crawl_a_torso_position():
    """On this rough world the report's planner (w_shift=0) picks landings no torso position
    serves, and the crawl's IK then fails for a step or two (373 IK failures); with the
    shift check (the default) every step's support region is non-empty. (The body path of
    a body planner without the turning cost, whose heading wiggles: the smoother default
    route leaves the report's planner no such landing on this world.)"""
    # (and the report's desired heading, turn_limit=false: the turn limit alone leaves the
    # report's planner no such landing here either)
    inputs = Inputs(
        "fractal",
        "seed=1",
        *GENTLE_FRACTAL_OVERRIDES,
        "planner.body.w_turn=0",
        "planner.steps.turn_limit=false",
    )
    plan = inputs.plan()
    assert empty_support_regions(inputs, plan) == 0
    cfg = inputs.cfg.planner.steps.copy()
    cfg.w_shift = 0.0
    report = inputs.plan(build(cfg, StepPlanner, "planner/steps"))
    assert empty_support_regions(inputs, report) > 0
    cfg.w_shift = 10.0  # a price instead of a ban: paid nowhere here, as alternatives exist
    priced = inputs.plan(build(cfg, StepPlanner, "planner/steps"))
    assert empty_support_regions(inputs, priced) == 0


@pytest.mark.parametrize("height", [0.1, 0.35])
def test_the_plain_reference_plans_the_same_steps(height):
    """benchmarks/reference_steps.py scores every candidate one at a time in plain Python;
    the vectorised model must make the same plan, step for step, on a world where the
    height, the 3-D reach, the limb clearance and the torso pose all have their say (a step
    up; at 0.35 m the pose check turns hundreds of candidates down, and serves hundreds
    the 3-D circles refused from the flat circles' centre)."""
    from benchmarks.reference_steps import PlainAStar

    inputs = Inputs("step", f"world.step_height={height}")
    params = {k: v for k, v in inputs.cfg.planner.steps.items() if k != "_target_"}
    # the expansion budget only: the plain planner is slow, and the clock must not decide
    params["max_time_s"] = 1e6
    # (the reference judges every successor it scores: so does lazy_checks=false)
    one = inputs.plan(AStarStepPlanner(**{**params, "expand_batch": 1, "lazy_checks": False}))
    plain = inputs.plan(PlainAStar(**params))
    np.testing.assert_array_equal(plain.indices, one.indices)
    assert plain.cost == pytest.approx(one.cost, rel=1e-12)
    assert plain.rejections == one.rejections
    assert one.rejections["torso_shift"] > 0 and one.rejections["torso_pose"] > 0
    if height > 0.3:
        assert one.rejections["limb_clearance"] > 0 and one.rejections["torso_pose"] > 100


def test_the_limb_clearance_margin_is_the_robots_unless_set_and_false_turns_it_off():
    """On a 0.35 m step (where the limb clearance turns footholds down): null plans what the
    robot's own margin (robosimian's 0.02 m) plans, a wider margin turns more down, and
    false turns none down."""
    inputs = Inputs("step", "world.step_height=0.35")
    params = {k: v for k, v in inputs.cfg.planner.steps.items() if k != "_target_"}
    params["max_time_s"] = 1e6
    assert params["limb_clearance_m"] is None and inputs.robot.spec.limb_clearance == 0.02

    def plan(margin):
        return inputs.plan(AStarStepPlanner(**{**params, "limb_clearance_m": margin}))

    default, explicit, wide, off = plan(None), plan(0.02), plan(0.06), plan(False)
    np.testing.assert_array_equal(default.indices, explicit.indices)
    assert default.rejections == explicit.rejections
    assert default.rejections["limb_clearance"] > 0
    assert wide.rejections["limb_clearance"] > default.rejections["limb_clearance"]
    assert off.rejections["limb_clearance"] == 0


@pytest.mark.parametrize("world", ["step", "terraces"])
def test_lazy_checks_plan_the_same_steps_as_judging_every_successor(world):
    """With lazy_checks (the default) the costly rules judge a successor only when the
    search pops it: the plan is the same, step for step, as judging every successor scored,
    on the step (where the rules judged ~22 % fewer: the search stalls at the step, and
    judges the stalled expansions, with their wider successor sets, at once) and on
    terraces (where the rules turn most popped successors down, and the search judges
    whole expansions at once for a while: the two ways mix in one search)."""
    inputs = Inputs(world, *(("world.step_height=0.35",) if world == "step" else ()))
    params = {k: v for k, v in inputs.cfg.planner.steps.items() if k != "_target_"}
    params["max_time_s"] = 1e6  # the clock must not decide
    eager = inputs.plan(AStarStepPlanner(**{**params, "lazy_checks": False}))
    lazy = inputs.plan(AStarStepPlanner(**{**params, "lazy_checks": True}))
    np.testing.assert_array_equal(lazy.indices, eager.indices)
    assert lazy.cost == pytest.approx(eager.cost, rel=1e-12)
    assert lazy.expansions == eager.expansions
    costly = ("limb_clearance", "torso_shift", "torso_pose")
    for rule in costly:
        assert eager.rejections[rule] > 0, rule
    # the cheap rules judge every candidate either way; the costly ones only those popped
    for rule in ("height", "kinematics"):
        assert lazy.rejections[rule] == eager.rejections[rule], rule
    judged_lazy = sum(lazy.rejections[r] for r in costly)
    assert judged_lazy <= sum(eager.rejections[r] for r in costly)
    if world == "step":
        assert judged_lazy < 0.85 * sum(eager.rejections[r] for r in costly)


def test_past_a_terrace_the_weight_returns_to_one_and_the_plan_is_cheaper():
    """Terraces (seed 0): the search stalls at the risers and grows its heuristic's weight;
    with the commit (the default) it searches on at weight 1 once 0.5 m past each stall, the
    states behind set aside, and its plan costs 12 % less than with the weight kept grown
    for the rest of the plan (commit_m = 0: 15.4 against 17.4 here)."""
    inputs = Inputs("terraces")
    params = {k: v for k, v in inputs.cfg.planner.steps.items() if k != "_target_"}
    params["max_time_s"] = 1e6  # the clock must not decide
    commit = inputs.plan(AStarStepPlanner(**params))
    kept = inputs.plan(AStarStepPlanner(**{**params, "commit_m": 0.0}))
    assert commit.inflation > 1.0 and kept.inflation > 1.0  # both stalled
    assert commit.cost < 0.95 * kept.cost


def test_a_stalled_search_widens_its_successors_and_climbs_the_top_tread():
    """Terraces seed 33 (outside the suite): below the top tread's near riser the rear feet's
    desired footholds fall in the riser's keep-out band, and the tread's first footholds
    within the normal successor radius are refused by the limb clearance. With the radius
    1.5x wider while the search is stalled (the default) it plans in ~2,900 expansions;
    without (stall_radius_scale = 1) it fills the tread's plateau past 6,000 (and 20,000)."""
    inputs = Inputs("terraces", "seed=33")
    params = {k: v for k, v in inputs.cfg.planner.steps.items() if k != "_target_"}
    params |= {"max_time_s": 1e6, "max_expansions": 6000}  # the clock must not decide
    wide = inputs.plan(AStarStepPlanner(**params))
    assert wide.expansions < 4000
    with pytest.raises(StageFailure, match="max_expansions=6000"):
        inputs.plan(AStarStepPlanner(**{**params, "stall_radius_scale": 1.0}))


def test_a_turned_start_turns_over_several_steps():
    """A start facing away from the goal (the body path turns 22.5 deg per 0.1 m, or on the
    spot): desired footholds at the path's heading ask the first steps for the whole turn
    and the search dead-ends or spreads wide; with the turn limit each step turns at most
    dL over the farthest foot's distance (11 deg) and the plan is found straight away."""
    inputs = Inputs("flat", "world.start=[2.0,3.0,2.6]", "world.goal=[7.0,3.0,0.0]")
    plan = inputs.plan()
    assert plan.expansions < 3 * plan.n_steps
    turns = np.abs(np.diff(np.unwrap(estimate_torso(all_stances(plan))[:, 2])))
    assert turns.max() <= 0.175 / np.hypot(0.67, 0.61) + 1e-6  # one step, one foot
    cfg = inputs.cfg.planner.steps.copy()
    cfg.turn_limit = False
    cfg.max_expansions = 10 * plan.expansions
    with pytest.raises(StageFailure):
        inputs.plan(build(cfg, StepPlanner, "planner/steps"))


def all_stances(plan) -> np.ndarray:
    return np.concatenate([plan.initial[None], plan.stances])
