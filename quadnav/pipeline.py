"""The runner: one world in, one run directory out, from plain values.

Each stage is a plain call that takes the previous stage's value objects:

    world -> TerrainMaps (height, gradient, cost, scatter) -> BodyPath -> FootstepPlan
          -> Motion -> physics replay -> run directory

``run(parts, settings, out_dir)`` takes the stages already built (``Components``) and the
run's plain settings (``RunSettings``); ``quadnav.app.runner`` builds both from a Hydra
config, and a notebook or script can build them by hand. A stage that cannot do its job
raises ``StageFailure``; the runner records it as the row's ``status`` and still writes what
was made before it (maps, plan, trace, figures). ``result.json`` is written last.
"""

from __future__ import annotations

import logging
import time
import traceback
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from quadnav.collision.base import CollisionChecker
from quadnav.errors import QuadnavError, StageFailure, missing_dependency
from quadnav.gait.base import Gait, Motion
from quadnav.io import pickles
from quadnav.io.results import empty_row, write_result
from quadnav.io.stage_cache import StageCache, content_key
from quadnav.io.trace_options import TraceOptions
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.maps.scatter import foothold_spacing
from quadnav.maps.terrain import TerrainMaps, terrain_maps
from quadnav.planning.body.base import BodyPath, BodyPlanner
from quadnav.planning.steps.base import FootstepPlan, StepPlanner
from quadnav.robot.model import RobotModel
from quadnav.sim.base import Simulator
from quadnav.validate import number, one_of, positive
from quadnav.verdict import failure_reasons
from quadnav.world.world import World, WorldGenerator

log = logging.getLogger(__name__)

STAGES = ("world", "robot", "maps", "body", "steps", "motion", "sim")


@dataclass
class Components:
    """Every pluggable stage, built before any work starts.

    ``robot`` and ``collision`` are factories: a robot model holds a physics client, so it
    is made when the robot stage runs, and a collision checker needs the robot and the world.
    """

    world: WorldGenerator
    heightmap: HeightMapper
    costmap: CostModel
    body: BodyPlanner
    steps: StepPlanner
    gait: Gait
    sim: Simulator
    robot: Callable[[], RobotModel]
    collision: Callable[[RobotModel, World], CollisionChecker]


@dataclass(frozen=True)
class RunSettings:
    """The run's own settings (conf/config.yaml's top-level keys), checked when made."""

    seed: int = 0
    goal_tolerance_m: float = 0.2
    stop_after: str | None = None  # a stage of STAGES, or None for all of them
    scatter_granularity: float | None = None  # None: the robot's foothold_spacing
    scatter_max_cost: float = 0.9
    trace: TraceOptions = field(default_factory=TraceOptions)
    save_motion: bool = False  # plan.pkl also holds the whole motion
    config_text: str | None = None  # the composed config (YAML), attached to the trace
    # stage outputs reused across runs: the cache, and each cached stage's content key
    # (quadnav.io.stage_cache; "maps" and "body", the body's completed with the robot's digest)
    cache: StageCache | None = None
    cache_keys: Mapping[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        positive(self.goal_tolerance_m, "goal_tolerance_m", "metres")
        if self.scatter_granularity is not None:
            positive(self.scatter_granularity, "scatter.granularity", "metres")
        number(self.scatter_max_cost, "scatter.max_cost", ge=0.0, le=1.0)
        if self.stop_after is not None:
            one_of(self.stop_after, "stop_after", STAGES)

    def scatter_spacing(self, spec) -> float:
        """The scatter list's granularity (m): ``scatter.granularity``, or with null the
        robot's ``foothold_spacing`` (robosimian's 0.1 m scaled by its nominal height)."""
        return foothold_spacing(self.scatter_granularity, spec)


@dataclass
class RunState:
    """What a run has made so far: the trace and figures are written from it, however far it got."""

    world: World | None = None
    robot: RobotModel | None = None
    maps: TerrainMaps | None = None
    body_path: BodyPath | None = None
    footsteps: FootstepPlan | None = None
    motion: Motion | None = None
    sim: dict[str, Any] = field(default_factory=dict)


def run(
    parts: Components,
    settings: RunSettings,
    out_dir: str | Path,
    row: dict | None = None,
    state: RunState | None = None,
) -> dict[str, Any]:
    """Run the whole pipeline into ``out_dir``; return the result row.

    ``row`` brings the identity columns (world, robot, backends, provenance) the caller
    knows; it is filled with every stage's metrics and the verdict. ``state``, when given,
    is filled with the value objects each stage made (the caller keeps them). Config and
    input errors are written to the row and re-raised; stage failures and unexpected errors
    end up in the row only.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    row = {**empty_row(), "seed": settings.seed, **(row or {})}
    row.update(status="running", success=False, failure_reasons=[], cache_hits=[])  # until judged
    state = RunState() if state is None else state
    stage = "world"
    complete = True
    rng = np.random.default_rng(settings.seed)
    try:
        for stage in STAGES:
            _run_stage(stage, settings, parts, state, row, rng, out_dir)
            if stage == settings.stop_after:
                break
        judge(row, state, settings.goal_tolerance_m)
    except StageFailure as failure:
        row.update(status=failure.status, failed_stage=stage, message=failure.message)
        row.update(success=False, failure_reasons=[failure.status])
        row.update({k: v for k, v in failure.metrics.items() if k in row})
    except QuadnavError as exc:
        # bad config or input: the row records it, the caller prints it and exits non-zero
        row.update(status="error", failed_stage=stage, message=str(exc))
        _finish(settings, state, row, out_dir, complete=False)
        raise
    except KeyboardInterrupt:
        # interrupted: keep what was made (a readable trace), leave the run to be re-run
        row.update(status="error", failed_stage=stage, message="interrupted")
        _finish(settings, state, row, out_dir, complete=False)
        raise
    except Exception as exc:
        missing = missing_dependency(exc, f"in the {stage} stage")
        if missing is not None:  # the environment, not the run: say so, like bad input
            row.update(status="error", failed_stage=stage, message=str(missing))
            _finish(settings, state, row, out_dir, complete=False)
            raise missing from exc
        # a bug, not an outcome: recorded, but left incomplete so a re-run tries again
        row.update(status="error", failed_stage=stage, message=f"{type(exc).__name__}: {exc}")
        (out_dir / "error.log").write_text(traceback.format_exc())
        complete = False
    _finish(settings, state, row, out_dir, complete)
    return row


def _run_stage(
    stage: str,
    settings: RunSettings,
    parts: Components,
    state: RunState,
    row: dict,
    rng: np.random.Generator,
    out_dir: Path,
) -> None:
    if stage == "world":
        state.world = parts.world.build()
        row.update(world_start=list(state.world.start), world_goal=list(state.world.goal))
    elif stage == "robot":
        state.robot = parts.robot()
    elif stage == "maps":
        t0 = time.perf_counter()
        granularity = settings.scatter_spacing(state.robot.spec)
        maps_key = settings.cache_keys.get("maps")
        if maps_key is not None:  # (the config's key cannot know the robot's spacing)
            maps_key = content_key("maps", [maps_key, granularity])
        cached = _cached(settings, "maps", maps_key)
        if cached is not None:  # {"maps": TerrainMaps, "metrics": the mapper's columns}
            state.maps, metrics = cached["maps"], cached["metrics"]
            row["cache_hits"].append("maps")
        else:
            height = parts.heightmap.build(state.world, rng)
            state.maps = terrain_maps(height, parts.costmap, granularity, settings.scatter_max_cost)
            metrics = parts.heightmap.metrics()
            _store(
                settings,
                "maps",
                maps_key,
                {"maps": state.maps, "metrics": metrics},
            )
        row["map_build_s"] = time.perf_counter() - t0  # (the load time, on a cache hit)
        row.update(metrics)
        for name in ("height", "gradient", "cost", "scatter"):
            pickles.dump(getattr(state.maps, name), out_dir / "maps" / f"{name}.pkl", kind=name)
    elif stage == "body":
        world, robot = state.world, state.robot
        body_key = settings.cache_keys.get("body")
        key = None if body_key is None else content_key("body", [body_key, robot.file.digest])
        path = _cached(settings, "body", key)
        if path is not None:  # its search_s and expansions are those of the search that made it
            row["cache_hits"].append("body")
        else:
            path = parts.body.plan(
                state.maps, world.region, robot.spec.base_state, world.start, world.goal
            )
            _store(settings, "body", key, path)
        state.body_path = path
        row.update(
            hl_search_s=path.search_s,
            hl_expansions=path.expansions,
            path_length_m=path.length_m,
            body_path_cost=path.cost,
            body_rejections=dict(getattr(path, "rejections", {})),
        )
    elif stage == "steps":
        world, robot = state.world, state.robot
        steps = parts.steps.plan(
            state.maps, state.body_path, robot.spec, robot.reach, world.start, world.goal
        )
        state.footsteps = steps
        row.update(
            step_search_s=steps.search_s,
            step_expansions=steps.expansions,
            n_steps=steps.n_steps,
            step_min_stability_margin_m=steps.min_stability_margin_m,
            step_rejections=dict(steps.rejections),
        )
    elif stage == "motion":
        collision = parts.collision(state.robot, state.world)
        replan = _Replanner(parts.steps, state) if parts.gait.closed_loop else None
        try:
            t0 = time.perf_counter()
            extra = {} if replan is None else {"replan": replan}
            motion = parts.gait.run(state.footsteps, state.maps, state.robot, collision, **extra)
            row["control_loop_s"] = time.perf_counter() - t0
        finally:
            collision.close()
        state.motion = motion
        row.update(motion_metrics(motion, state.world.goal, settings.goal_tolerance_m))
        row["step_replans"] = int(motion.extras.get("step_replans", 0))
        if replan is not None:
            row["replan_search_s"] = replan.search_s
        if "plan" in motion.extras:  # re-planned on the way: plan.pkl holds the plan walked
            state.footsteps = motion.extras["plan"]
            row["n_steps"] = state.footsteps.n_steps
    elif stage == "sim":
        result = parts.sim.replay(state.motion, state.world, state.robot)
        state.sim = result
        row.update({k: v for k, v in result.items() if k != "trace"})


class _Replanner:
    """The gait's closed-loop re-plan: the run's step planner, from a stance mid-walk, on the
    run's maps and body path. None when there is no plan (or the planner cannot re-plan);
    its search time is summed in ``search_s``."""

    def __init__(self, planner, state: RunState) -> None:
        self.planner, self.state, self.search_s = planner, state, 0.0

    def __call__(self, stance: np.ndarray, next_leg: int, banned: frozenset):
        s = self.state
        t0 = time.perf_counter()
        try:
            return self.planner.replan(
                s.maps,
                s.body_path,
                s.robot.spec,
                s.robot.reach,
                s.world.goal,
                stance,
                next_leg,
                banned,
            )
        except (StageFailure, NotImplementedError):
            return None
        finally:
            self.search_s += time.perf_counter() - t0


def _cached(settings: RunSettings, stage: str, key: str | None) -> Any | None:
    if settings.cache is None or key is None:
        return None
    return settings.cache.get(stage, key)


def _store(settings: RunSettings, stage: str, key: str | None, value: Any) -> None:
    if settings.cache is not None and key is not None:
        settings.cache.put(stage, key, value)


def judge(row: dict[str, Any], state: RunState, tolerance: float) -> None:
    """``success``, ``failure_reasons`` and ``status`` of a run whose stages all ran.

    Only a walk can succeed: a run stopped before the motion stage is ``stopped``, with
    ``success`` null (nothing was walked, so nothing was judged).
    """
    if state.motion is None:
        row.update(status="stopped", success=None, failure_reasons=[])
        return
    reasons = failure_reasons(row, tolerance, replayed=bool(state.sim))
    row.update(success=not reasons, failure_reasons=reasons, status=(reasons or ["ok"])[0])
    if reasons:
        row["failed_stage"] = "sim" if reasons[0].startswith("sim_") else "motion"
        row["message"] = "not a clean walk: " + ", ".join(_describe(r, row) for r in reasons)


def _describe(reason: str, row: dict[str, Any]) -> str:
    detail = {
        "off_goal": lambda: f"{row.get('goal_err_m') or float('nan'):.3g} m from the goal",
        "ik_failure": lambda: f"{row.get('ik_failures')} ticks",
        "self_collision": lambda: f"{row.get('self_collision_s') or 0:.2f} s",
        "env_collision": lambda: f"{row.get('env_collision_s') or 0:.2f} s",
        "unstable": lambda: f"margin {row.get('min_stability_margin_m') or float('nan'):.3f} m",
        "sim_fell": lambda: str(row.get("sim_fall_reason") or "fell"),
        "sim_off_goal": lambda: f"{row.get('sim_goal_err_m') or float('nan'):.3g} m from the goal",
    }[reason]()
    return f"{reason} ({detail})"


def motion_metrics(motion: Motion, goal, tolerance: float) -> dict[str, Any]:
    """The report's metrics of a motion (ticks counted, durations in motion seconds)."""
    final = motion.torso[-1]
    goal_err = float(np.hypot(final[0] - goal[0], final[1] - goal[1]))
    return {
        "ik_failures": int(np.count_nonzero(~motion.ik_ok)),
        "self_collision_s": float(np.count_nonzero(motion.self_collision) * motion.dt),
        "env_collision_s": float(np.count_nonzero(motion.env_collision) * motion.dt),
        "min_stability_margin_m": float(np.min(motion.stability_margin)),
        "motion_duration_s": motion.duration_s,
        "goal_err_m": goal_err,
        "goal_reached": bool(goal_err <= tolerance),
        "n_ticks": motion.n_ticks,
        # why ticks failed, in ticks (a tick can fail for more than one reason)
        "tick_failures": {
            "ik": int(np.count_nonzero(~motion.ik_ok)),
            "self_collision": int(np.count_nonzero(motion.self_collision)),
            "env_collision": int(np.count_nonzero(motion.env_collision)),
            "unstable": int(np.count_nonzero(motion.stability_margin <= 0)),
        },
    }


def _finish(
    settings: RunSettings, state: RunState, row: dict, out_dir: Path, complete: bool
) -> None:
    """Write the plan, the trace and the figures from whatever was made, then result.json last."""
    # Imported here: these pull in matplotlib and mcap, which the stages themselves never need.
    from quadnav.io.figures import write_figures
    from quadnav.io.trace import write_trace

    trace_inputs = (settings.trace, settings.config_text)
    writers = (
        ("plan.pkl", lambda: _write_plan(state, out_dir, settings.save_motion)),
        ("trace.mcap", lambda: write_trace(out_dir / "trace.mcap", state, *trace_inputs)),
        ("figures", lambda: write_figures(out_dir / "figures", state)),
    )
    for name, write in writers:
        try:
            write()
        except Exception as exc:  # an output that fails must not lose the row
            log.warning("could not write %s: %s", name, exc)
            row.setdefault("output_errors", []).append(f"{name}: {type(exc).__name__}: {exc}")
    if state.robot is not None:
        state.robot.close()
    write_result(out_dir, row, complete=complete)


def _write_plan(state: RunState, out_dir: Path, with_motion: bool) -> None:
    """The body path and the footsteps (a few kB), and the motion only when ``save_motion``.

    The motion is what the deterministic crawl makes of the footsteps: the trace holds it at
    ``trace.rate_hz``, and ``CrawlGait.run`` rebuilds it tick for tick. Pickled whole, it is
    about 13 MB per 5 minutes of walking, most of a run directory.
    """
    if state.body_path is None:
        return
    plan = {"body_path": state.body_path, "footsteps": state.footsteps}
    if with_motion:
        plan["motion"] = state.motion
    pickles.dump(plan, out_dir / "plan.pkl", kind="plan")
