"""The runner: one world in, one run directory out.

Each stage is a plain call that takes the previous stage's value objects:

    world -> TerrainMaps (height, gradient, cost, scatter) -> BodyPath -> FootstepPlan
          -> Motion -> physics replay -> run directory

Everything pluggable is built from the config first (``build_components``), so a typo in
the config fails before any work starts. A stage that cannot do its job raises
``StageFailure``; the runner records it as the row's ``status`` and still writes what was
made before it (maps, plan, trace, figures). ``result.json`` is written last.
"""

from __future__ import annotations

import logging
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from quadnav.collision.base import CollisionChecker
from quadnav.config import build
from quadnav.errors import ConfigError, QuadnavError, StageFailure, missing_dependency
from quadnav.gait.base import Gait, Motion
from quadnav.io import pickles
from quadnav.io.provenance import provenance
from quadnav.io.results import empty_row, is_complete, read_result, write_result
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.maps.terrain import TerrainMaps, terrain_maps
from quadnav.planning.body.base import BodyPath, BodyPlanner
from quadnav.planning.steps.base import FootstepPlan, StepPlanner
from quadnav.robot.model import RobotModel
from quadnav.sim.base import Simulator
from quadnav.verdict import failure_reasons
from quadnav.world.world import World, WorldGenerator

log = logging.getLogger(__name__)

STAGES = ("world", "robot", "maps", "body", "steps", "motion", "sim")


@dataclass
class Components:
    """Every pluggable stage, built from the config before any work starts."""

    world: WorldGenerator
    heightmap: HeightMapper
    costmap: CostModel
    body: BodyPlanner
    steps: StepPlanner
    gait: Gait
    sim: Simulator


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


def build_components(cfg: DictConfig) -> Components:
    from quadnav.io.trace import TraceOptions  # (mcap and its kin load when a run ends)

    TraceOptions.from_cfg(cfg)  # checked with the stages, so a bad value fails before a run
    parts = Components(
        world=build(cfg.world, WorldGenerator, "world"),
        heightmap=build(cfg.heightmap, HeightMapper, "heightmap"),
        costmap=build(cfg.costmap, CostModel, "costmap"),
        body=build(cfg.planner.body, BodyPlanner, "planner/body"),
        steps=build(cfg.planner.steps, StepPlanner, "planner/steps"),
        gait=build(cfg.gait, Gait, "gait"),
        sim=build(cfg.sim, Simulator, "sim"),
    )
    region = getattr(parts.world, "region", None)
    if region is not None:  # a map too large to allocate is refused now, not after the world
        parts.heightmap.check_region(region)
    return parts


def choices_of(cfg: DictConfig) -> dict[str, str]:
    """The option chosen in each config group (``hydra.runtime.choices``), without Hydra's own."""
    choices: dict[str, Any] = {}
    if "hydra" in cfg:
        choices = OmegaConf.to_container(cfg.hydra.runtime.choices, resolve=False)  # type: ignore[assignment]
    else:
        from hydra.core.hydra_config import HydraConfig

        if HydraConfig.initialized():
            choices = OmegaConf.to_container(HydraConfig.get().runtime.choices, resolve=False)  # type: ignore[assignment]
    return {k: str(v) for k, v in choices.items() if not k.startswith("hydra/") and v is not None}


def overrides_of(cfg: DictConfig) -> list[str]:
    if "hydra" in cfg:
        return list(cfg.hydra.overrides.task)
    from hydra.core.hydra_config import HydraConfig

    return list(HydraConfig.get().overrides.task) if HydraConfig.initialized() else []


# result column -> (config group, key of its node in the config)
_BACKEND_COLUMNS = {
    "heightmap": ("heightmap", "heightmap"),
    "costmap": ("costmap", "costmap"),
    "planner_body": ("planner/body", "planner.body"),
    "planner_steps": ("planner/steps", "planner.steps"),
    "gait": ("gait", "gait"),
    "collision": ("collision", "collision"),
    "sim": ("sim", "sim"),
}


def backend_label(cfg: DictConfig, choices: dict[str, str], group: str, key: str) -> str | None:
    """The option name of a group, or its ``_target_`` when the command line replaced it.

    ``planner.body._target_=my_pkg.Planner`` keeps the option name ``astar`` in Hydra's
    choices; labelling such a row ``astar`` would make it look like the built-in's.
    """
    overridden = any(o.lstrip("+~").startswith(f"{key}._target_=") for o in overrides_of(cfg))
    if overridden or choices.get(group) is None:
        return OmegaConf.select(cfg, f"{key}._target_")
    return choices[group]


def base_row(cfg: DictConfig) -> dict[str, Any]:
    """The row's identity columns: world, robot, seed, backends, provenance."""
    choices = choices_of(cfg)
    row = empty_row()
    row.update(
        world=choices.get("world", cfg.world.get("name")),
        robot=choices.get("robot", cfg.robot.get("name")),
        seed=int(cfg.seed),
        status="running",
        success=False,  # until judge() finds a clean walk
        failure_reasons=[],
    )
    row.update({col: backend_label(cfg, choices, g, k) for col, (g, k) in _BACKEND_COLUMNS.items()})
    row.update(provenance(choices=choices, overrides=overrides_of(cfg), seed=int(cfg.seed)))
    return row


def run(cfg: DictConfig, out_dir: str | Path, skip_complete: bool = True) -> dict[str, Any]:
    """Run the whole pipeline for ``cfg`` into ``out_dir``; return the result row.

    A finished run directory (complete ``result.json``) is returned as is when
    ``skip_complete`` (so an interrupted sweep re-started with the same command only runs
    what is missing). Config and input errors are written to the row and re-raised;
    stage failures and unexpected errors end up in the row only.
    """
    out_dir = Path(out_dir)
    if skip_complete and is_complete(out_dir):
        done = read_result(out_dir / "result.json")
        if sorted(done.get("overrides") or []) != sorted(overrides_of(cfg)):
            raise ConfigError(
                f"the run directory {out_dir} already holds a finished run with other overrides "
                f"({' '.join(done.get('overrides') or []) or 'none'}); choose another directory"
            )
        log.info("%s: complete result.json found, skipping", out_dir)
        return done | {"skipped": True}
    out_dir.mkdir(parents=True, exist_ok=True)
    row = base_row(cfg)
    state = RunState()
    stage = "config"
    complete = True
    rng = np.random.default_rng(int(cfg.seed))
    stop_after = cfg.get("stop_after")
    if stop_after is not None and stop_after not in STAGES:
        raise ConfigError(f"stop_after={stop_after}: must be one of {', '.join(STAGES)} or null")
    try:
        parts = build_components(cfg)
        for stage in STAGES:
            _run_stage(stage, cfg, parts, state, row, rng, out_dir)
            if stage == stop_after:
                break
        judge(row, state, float(cfg.goal_tolerance_m))
    except StageFailure as failure:
        row.update(status=failure.status, failed_stage=stage, message=failure.message)
        row.update(success=False, failure_reasons=[failure.status])
        row.update({k: v for k, v in failure.metrics.items() if k in row})
    except QuadnavError as exc:
        # bad config or input: the row records it, the caller prints it and exits non-zero
        row.update(status="error", failed_stage=stage, message=str(exc))
        complete = False
        _finish(cfg, state, row, out_dir, complete)
        raise
    except KeyboardInterrupt:
        # interrupted: keep what was made (a readable trace), leave the run to be re-run
        row.update(status="error", failed_stage=stage, message="interrupted")
        _finish(cfg, state, row, out_dir, complete=False)
        raise
    except Exception as exc:
        missing = missing_dependency(exc, f"in the {stage} stage")
        if missing is not None:  # the environment, not the run: say so, like bad input
            row.update(status="error", failed_stage=stage, message=str(missing))
            _finish(cfg, state, row, out_dir, complete=False)
            raise missing from exc
        # a bug, not an outcome: recorded, but left incomplete so a re-run tries again
        row.update(status="error", failed_stage=stage, message=f"{type(exc).__name__}: {exc}")
        (out_dir / "error.log").write_text(traceback.format_exc())
        complete = False
    _finish(cfg, state, row, out_dir, complete)
    return row


def _run_stage(
    stage: str, cfg, parts: Components, state: RunState, row: dict, rng, out_dir: Path
) -> None:
    if stage == "world":
        state.world = parts.world.build()
        row.update(world_start=list(state.world.start), world_goal=list(state.world.goal))
    elif stage == "robot":
        state.robot = build(cfg.robot, RobotModel, "robot")
    elif stage == "maps":
        t0 = time.perf_counter()
        height = parts.heightmap.build(state.world, rng)
        state.maps = terrain_maps(height, parts.costmap, **cfg.scatter)
        row["map_build_s"] = time.perf_counter() - t0
        row.update(parts.heightmap.metrics())
        for name in ("height", "gradient", "cost", "scatter"):
            pickles.dump(getattr(state.maps, name), out_dir / "maps" / f"{name}.pkl", kind=name)
    elif stage == "body":
        world, robot = state.world, state.robot
        path = parts.body.plan(
            state.maps, world.region, robot.spec.base_state, world.start, world.goal
        )
        state.body_path = path
        row.update(
            hl_search_s=path.search_s, hl_expansions=path.expansions, path_length_m=path.length_m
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
        )
    elif stage == "motion":
        collision = build(
            cfg.collision, CollisionChecker, "collision", robot=state.robot, world=state.world
        )
        try:
            t0 = time.perf_counter()
            motion = parts.gait.run(state.footsteps, state.maps, state.robot, collision)
            row["control_loop_s"] = time.perf_counter() - t0
        finally:
            collision.close()
        state.motion = motion
        row.update(motion_metrics(motion, state.world.goal, float(cfg.goal_tolerance_m)))
    elif stage == "sim":
        result = parts.sim.replay(state.motion, state.world, state.robot)
        state.sim = result
        row.update({k: v for k, v in result.items() if k != "trace"})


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
        "off_goal": lambda: f"{row.get('goal_err_m') or float('nan'):.2f} m from the goal",
        "ik_failure": lambda: f"{row.get('ik_failures')} ticks",
        "self_collision": lambda: f"{row.get('self_collision_s') or 0:.2f} s",
        "env_collision": lambda: f"{row.get('env_collision_s') or 0:.2f} s",
        "unstable": lambda: f"margin {row.get('min_stability_margin_m') or float('nan'):.3f} m",
        "sim_fell": lambda: str(row.get("sim_fall_reason") or "fell"),
        "sim_off_goal": lambda: f"{row.get('sim_goal_err_m') or float('nan'):.2f} m from the goal",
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
    }


def _finish(cfg: DictConfig, state: RunState, row: dict, out_dir: Path, complete: bool) -> None:
    """Write the plan, the trace and the figures from whatever was made, then result.json last."""
    # Imported here: these pull in matplotlib and mcap, which the stages themselves never need.
    from quadnav.io.figures import write_figures
    from quadnav.io.trace import write_trace

    writers = (
        ("plan.pkl", lambda: _write_plan(state, out_dir, bool(cfg.get("save_motion")))),
        ("trace.mcap", lambda: write_trace(out_dir / "trace.mcap", cfg, state)),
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
