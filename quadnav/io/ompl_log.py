"""OMPL benchmark log files of the body planners, for Planner Arena (``quadnav-report --ompl-log``).

OMPL's ``ompl_benchmark_statistics.py`` (shipped with the ``ompl`` package as the
``ompl_benchmark_statistics`` command, ``ompl.tools.readBenchmarkLog``) reads these files
into the SQLite database that Planner Arena (plannerarena.org) loads. The format is the one
``ompl::tools::Benchmark::saveResultsToStream`` writes (OMPL's ``doc/markdown/benchmark.md``,
"The benchmark logfile format").

One file per problem, one planner section per body-planner configuration. A problem is
everything a row was given except its body planner: the world, the seed, the start and goal,
the other config choices and the overrides that do not touch ``planner.body``. A planner is
the row's ``planner_body`` option (OMPL's planners as ``geometric_<planner>``, quadnav's own as
``quadnav_<option>``), named with its ``planner.body.*`` overrides when a sweep varied them.
Its settings (the "common properties") are the run's ``planner.body`` config from
``.hydra/config.yaml``.

Every row whose body stage ran becomes one run with these properties:

| property | from the row |
| --- | --- |
| ``time REAL`` | ``hl_search_s`` |
| ``solved BOOLEAN`` | the body stage returned a path (never approximate) |
| ``status ENUM`` | OMPL's PlannerStatus: exact solution, invalid start/goal, timeout, infeasible |
| ``approximate solution BOOLEAN`` | always 0 (quadnav hands on exact paths only) |
| ``solution length REAL`` | ``path_length_m`` (the horizontal length of the torso route) |
| ``solution cost REAL`` | the body path's cost: the ``body_path_cost`` column, else ``plan.pkl`` |
| ``expansions INTEGER`` | ``hl_expansions`` (A*: expansions; OMPL: validity checks) |
| ``success BOOLEAN`` | the row's ``success`` (a clean walk; empty when the run stopped before it) |
| ``seed INTEGER`` | ``seed`` |
| ``cached BOOLEAN`` | the body path came from the stage cache (``cache_hits``): its time is the
  search that made it, measured then; benchmark with ``cache=off`` to time every run |
"""

from __future__ import annotations

import contextlib
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import yaml

from quadnav.io.results import read_result

# OMPL's ompl::base::PlannerStatus, in its order (the enum's values are the indices)
PLANNER_STATUS = (
    "Unknown status",
    "Invalid start",
    "Invalid goal",
    "Unrecognized goal type",
    "Timeout",
    "Approximate solution",
    "Exact solution",
    "Crash",
    "Abort",
    "Infeasible",
)
EXACT, INVALID_START, INVALID_GOAL, TIMEOUT, CRASH, INFEASIBLE = 6, 1, 2, 4, 7, 9

# (name, type) of each run property, in the order of the run rows
RUN_PROPERTIES = (
    ("time", "REAL"),
    ("solved", "BOOLEAN"),
    ("status", "ENUM"),
    ("approximate solution", "BOOLEAN"),
    ("solution length", "REAL"),
    ("solution cost", "REAL"),
    ("expansions", "INTEGER"),
    ("success", "BOOLEAN"),
    ("seed", "INTEGER"),
    ("cached", "BOOLEAN"),
)
# overrides that choose or tune the body planner (the planner's name), or that change no problem
_PLANNER_KEYS = ("planner/body", "planner.body", "+planner.body", "~planner/body")
_NOT_PROBLEM = ("stop_after", "hydra.", "trace.", "save_motion", "cache", "experiment")


@dataclass
class PlannerRuns:
    """One planner section: its name, its settings (common properties) and its runs."""

    name: str
    settings: dict[str, str]
    runs: list[dict[str, Any]] = field(default_factory=list)  # RUN_PROPERTIES name -> value


@dataclass
class Experiment:
    """One log file: one problem, its planners."""

    name: str
    planners: list[PlannerRuns]
    host: str = "unknown"
    date: str = "1970-01-01T00:00:00"
    setup: str = ""
    cpuinfo: str = ""
    seed: int = 0
    time_limit_s: float = 0.0
    total_time_s: float = 0.0
    version: str = "0.0.0"
    properties: dict[str, tuple[str, Any]] = field(default_factory=dict)  # name -> (type, value)


def format_log(exp: Experiment) -> str:
    """The text of one OMPL benchmark log file."""
    lines = [f"quadnav version {_token(exp.version)}", f"Experiment {_token(exp.name)}"]
    if exp.properties:
        lines.append(f"{len(exp.properties)} experiment properties")
        lines += [f"{k} {t} = {_value(v)}" for k, (t, v) in exp.properties.items()]
    lines += [f"Running on {_token(exp.host)}", f"Starting at {exp.date}"]
    lines += ["<<<|", *_text_lines(exp.setup), "|>>>"]
    if exp.cpuinfo:
        lines += ["<<<|", *_text_lines(exp.cpuinfo), "|>>>"]
    lines.append(f"{int(exp.seed)} is the random seed")
    lines.append(f"{_value(float(exp.time_limit_s))} seconds per run")
    lines.append("0 MB per run")  # quadnav sets no memory limit
    counts = {len(p.runs) for p in exp.planners}
    if len(counts) == 1:
        lines.append(f"{counts.pop()} runs per planner")
    lines.append(f"{_value(float(exp.total_time_s))} seconds spent to collect the data")
    lines += ["1 enum type", "|".join(("status", *PLANNER_STATUS))]
    lines.append(f"{len(exp.planners)} planners")
    for planner in exp.planners:
        lines.append(planner.name)
        lines.append(f"{len(planner.settings)} common properties")
        lines += [f"{k} = {v}" for k, v in sorted(planner.settings.items())]
        lines.append(f"{len(RUN_PROPERTIES)} properties for each run")
        lines += [f"{n} {t}" for n, t in RUN_PROPERTIES]
        lines.append(f"{len(planner.runs)} runs")
        for run in planner.runs:
            lines.append("".join(f"{_value(run.get(n))}; " for n, _ in RUN_PROPERTIES))
        lines.append(".")
    return "\n".join(lines) + "\n"


def _value(v: Any) -> str:
    """A run value as OMPL writes it: booleans 1/0, missing empty, no separators inside."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("nan" if math.isnan(v) else "inf")
    return str(v).replace(";", ",").replace("\n", " ")


def _setting(v: Any) -> str:
    """A setting as its YAML spelling (null, true, 0.1), on one line."""
    if v is None or isinstance(v, bool):
        return {None: "null", True: "true", False: "false"}[v]
    return str(v).replace("\n", " ")


def _token(text: str) -> str:
    """One whitespace-free token (the parser reads the experiment name and host as one)."""
    return re.sub(r"\s+", "_", str(text).strip()) or "unknown"


def _text_lines(text: str) -> list[str]:
    # a line starting with |>>> would end the block early
    return [line if not line.startswith("|>>>") else " " + line for line in text.splitlines()]


# ---- result rows -> experiments ---------------------------------------------------------------


def body_ran(row: Mapping[str, Any]) -> bool:
    """True when the row's body stage ran (it returned a path or failed itself)."""
    return row.get("failed_stage") == "body" or row.get("hl_search_s") is not None


def planner_status(row: Mapping[str, Any]) -> int:
    """The row's body stage as an OMPL PlannerStatus value."""
    if row.get("failed_stage") != "body":
        return EXACT
    status, message = row.get("status"), str(row.get("message") or "")
    if status == "invalid_start":
        return INVALID_START
    if status == "invalid_goal":
        return INVALID_GOAL
    if status == "timeout" or re.search(r"ran out|budget|time_limit_s", message):
        return TIMEOUT
    if status == "no_body_path":
        return INFEASIBLE
    return CRASH


def run_properties(row: Mapping[str, Any], cost: float | None) -> dict[str, Any]:
    """The RUN_PROPERTIES of one row (``cost``: the body path's cost, if known)."""
    solved = planner_status(row) == EXACT
    success = row.get("success")
    return {
        "time": _float(row.get("hl_search_s")),
        "solved": solved,
        "status": planner_status(row),
        "approximate solution": False,
        "solution length": _float(row.get("path_length_m")) if solved else None,
        "solution cost": _float(cost) if solved else None,
        "expansions": row.get("hl_expansions"),
        "success": success if isinstance(success, bool) else None,
        "seed": row.get("seed"),
        "cached": "body" in hits if isinstance(hits := row.get("cache_hits"), list) else None,
    }


def _float(v: Any) -> float | None:
    return None if v is None else float(v)


def body_cost(row: Mapping[str, Any], run_dir: Path) -> float | None:
    """The body path's cost: the row's ``body_path_cost``, else the path in ``plan.pkl``."""
    if row.get("body_path_cost") is not None:
        return float(row["body_path_cost"])
    plan_file = run_dir / "plan.pkl"
    if not plan_file.is_file():
        return None
    from quadnav.errors import InputError
    from quadnav.io import pickles

    try:
        plan = pickles.load(plan_file, kind="plan")
    except InputError:
        return None
    path = plan.get("body_path") if isinstance(plan, dict) else None
    return None if path is None else float(path.cost)


def planner_settings(run_dir: Path, row: Mapping[str, Any]) -> dict[str, str]:
    """The run's ``planner.body`` config (flattened, interpolations resolved), without its seed.

    From ``.hydra/config.yaml``; without it, the row's ``planner.body.*`` overrides.
    """
    config: dict = {}
    with contextlib.suppress(OSError, yaml.YAMLError):
        config = yaml.safe_load((run_dir / ".hydra" / "config.yaml").read_text()) or {}
    body = (config.get("planner") or {}).get("body") if isinstance(config, dict) else None
    if not isinstance(body, dict):
        return {k: v for k, v in _planner_overrides(row)}
    flat = {}
    for key, value in _flatten(body):
        if key == "seed":  # a run property (the row's seed), not a setting of the planner
            continue
        flat[key] = _setting(_resolve(value, config))
    return flat


def _flatten(tree: Mapping, prefix: str = "") -> Iterable[tuple[str, Any]]:
    for key, value in tree.items():
        if isinstance(value, Mapping):
            yield from _flatten(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}", value


def _resolve(value: Any, config: Mapping) -> Any:
    """``${a.b}`` (a whole-value interpolation) looked up in ``config``; anything else as is."""
    m = re.fullmatch(r"\$\{([\w.]+)\}", value) if isinstance(value, str) else None
    if not m:
        return value
    node: Any = config
    for part in m.group(1).split("."):
        if not isinstance(node, Mapping) or part not in node:
            return value
        node = node[part]
    return node


def _planner_overrides(row: Mapping[str, Any]) -> list[tuple[str, str]]:
    """(key, value) of the row's planner.body.* overrides, seed and planner left out."""
    out = []
    for ov in row.get("overrides") or []:
        key, _, value = str(ov).partition("=")
        key = key.lstrip("+~")
        if key.startswith("planner.body.") and key[len("planner.body.") :] not in ("seed",):
            out.append((key[len("planner.body.") :], value))
    return out


def planner_name(row: Mapping[str, Any], settings: Mapping[str, str]) -> str:
    """``geometric_<OMPL planner>`` or ``quadnav_<option>``, plus ``[key=value,...]`` of the
    row's planner.body overrides (other than the OMPL planner's name)."""
    target = str(settings.get("_target_", ""))
    if target.endswith("OmplBodyPlanner") and settings.get("planner"):
        name = f"geometric_{settings['planner']}"
    else:
        name = f"quadnav_{row.get('planner_body') or 'unknown'}"
    extra = [f"{k}={v}" for k, v in _planner_overrides(row) if k != "planner"]
    return _token(name + (f"[{','.join(extra)}]" if extra else ""))


def problem_overrides(row: Mapping[str, Any]) -> list[str]:
    """The row's overrides that make its problem (not the body planner's, not outputs')."""
    out = []
    for ov in row.get("overrides") or []:
        key = str(ov).partition("=")[0]
        if key.startswith(_PLANNER_KEYS) or key.startswith(_NOT_PROBLEM):
            continue
        if key in ("world", "seed"):
            continue  # named first in the experiment's name
        out.append(str(ov))
    return sorted(out)


def problem_key(row: Mapping[str, Any]) -> tuple:
    choices = row.get("choices") or {}
    others = tuple(sorted((k, str(v)) for k, v in choices.items() if k != "planner/body"))
    return (
        row.get("world"),
        row.get("seed"),
        tuple(row.get("world_start") or ()),
        tuple(row.get("world_goal") or ()),
        others,
        tuple(problem_overrides(row)),
    )


def experiments(runs: Sequence[tuple[dict[str, Any], Path]]) -> list[Experiment]:
    """Group ``(row, run_dir)`` pairs (rows whose body stage ran) into one Experiment each."""
    by_problem: dict[tuple, list[tuple[dict, Path]]] = {}
    for row, run_dir in runs:
        if body_ran(row):
            by_problem.setdefault(problem_key(row), []).append((row, run_dir))
    out, names = [], set()
    for members in by_problem.values():
        row0 = members[0][0]
        name = _token(",".join([f"{row0.get('world')}", f"seed={row0.get('seed')}"]))
        extra = problem_overrides(row0)
        if extra:
            name = _token(f"{name},{','.join(extra)}")
        base, k = name, 2
        while name in names:  # two problems that differ only in their start/goal or choices
            name, k = f"{base}#{k}", k + 1
        names.add(name)
        planners: dict[tuple, PlannerRuns] = {}
        limits = []
        for row, run_dir in sorted(members, key=lambda m: str(m[1])):
            settings = planner_settings(run_dir, row)
            pname = planner_name(row, settings)
            section = planners.setdefault(
                (pname, tuple(sorted(settings.items()))), PlannerRuns(pname, settings)
            )
            section.runs.append(run_properties(row, body_cost(row, run_dir)))
            for key in ("time_limit_s", "time_budget_s"):
                with contextlib.suppress(KeyError, TypeError, ValueError):
                    limits.append(float(settings[key]))
        out.append(_experiment(name, members, list(planners.values()), limits))
    return out


def _experiment(name, members, planners, limits) -> Experiment:
    row0, dir0 = members[0]
    times = [float(r["hl_search_s"]) for r, _ in members if r.get("hl_search_s") is not None]
    stamps = []
    for _, run_dir in members:
        with contextlib.suppress(OSError):
            stamps.append((run_dir / "result.json").stat().st_mtime)
    date = datetime.fromtimestamp(min(stamps), UTC) if stamps else datetime.now(UTC)
    start, goal = row0.get("world_start") or [], row0.get("world_goal") or []
    props: dict[str, tuple[str, Any]] = {"world": ("VARCHAR(128)", row0.get("world"))}
    for label, pose in (("start", start), ("goal", goal)):
        for axis, v in zip(("x", "y", "yaw"), pose, strict=False):
            props[f"{label}_{axis}"] = ("REAL", float(v))
    choices = row0.get("choices") or {}
    setup = [
        f"quadnav body-planner benchmark: world {row0.get('world')}, seed {row0.get('seed')}",
        f"start (x, y, yaw): {list(start)}",
        f"goal (x, y, yaw): {list(goal)}",
        "choices: "
        + ", ".join(f"{k}={v}" for k, v in sorted(choices.items()) if k != "planner/body"),
        "problem overrides: " + (", ".join(problem_overrides(row0)) or "none"),
        f"git commit: {row0.get('git_commit')}",
        "runs: " + ", ".join(str(d) for _, d in members),
    ]
    cpuinfo = f"machine: {row0.get('machine')}\npython: {row0.get('python')}"
    return Experiment(
        name=name,
        planners=planners,
        host=str(row0.get("machine") or "unknown"),
        date=date.strftime("%Y-%m-%dT%H:%M:%S"),
        setup="\n".join(setup),
        cpuinfo=cpuinfo,
        seed=int(row0.get("seed") or 0),
        time_limit_s=max(limits, default=0.0),
        total_time_s=sum(times),
        version=str(row0.get("quadnav_version") or "0.0.0"),
        properties=props,
    )


def load_runs(dirs: Iterable[str | Path], warn=None) -> list[tuple[dict[str, Any], Path]]:
    """``(row, run_dir)`` of every readable result.json below ``dirs``."""
    from quadnav.io.tables import find_results

    out = []
    for path in find_results(dirs):
        try:
            out.append((read_result(path), path.parent))
        except ValueError as exc:
            if warn:
                warn(f"skipping {path}: {exc}")
    return out


def file_name(exp: Experiment) -> str:
    return re.sub(r"[^A-Za-z0-9._=,#+-]", "_", exp.name) + ".log"


def write_logs(dirs: Iterable[str | Path], out_dir: str | Path, warn=None) -> list[Path]:
    """Write one ``<problem>.log`` per problem into ``out_dir``; returns the files."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for exp in experiments(load_runs(dirs, warn)):
        path = out_dir / file_name(exp)
        path.write_text(format_log(exp))
        written.append(path)
    return written
