"""The result row of one run (``result.json``): its columns, and writing it atomically.

``result.json`` is the last file a run writes, via a temp file and a rename, so its
presence with ``"complete": true`` means the run directory is finished; a re-started sweep
skips such runs.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from quadnav.verdict import WALK_FAILURES

RESULT_FILE = "result.json"

# The DESIGN.md columns, in order; every row has all of them (null until a stage fills it).
RESULT_COLUMNS: tuple[str, ...] = (
    "world",
    "robot",
    "seed",
    "heightmap",
    "costmap",
    "planner_body",
    "planner_steps",
    "gait",
    "collision",
    "sim",
    "success",
    "status",
    "failure_reasons",
    "failed_stage",
    "message",
    "map_build_s",
    "hl_search_s",
    "step_search_s",
    "control_loop_s",
    "hl_expansions",
    "body_rejections",
    "step_expansions",
    "step_rejections",
    "step_progress_m",
    "n_steps",
    "step_replans",
    "path_length_m",
    "goal_reached",
    "ik_failures",
    "self_collision_s",
    "env_collision_s",
    "min_stability_margin_m",
    "tick_failures",
    "motion_duration_s",
    "cache_hits",
)

# ok: a clean walk to the goal (success); stopped: stop_after ended the run before the walk
# (not judged); then the planning failures; then the walk failures (quadnav.verdict).
STATUSES = (
    "ok",
    "stopped",
    "invalid_start",
    "invalid_goal",
    "no_body_path",
    "no_step_plan",
    "timeout",
    "error",
    *WALK_FAILURES,
)
# statuses that are not failures: a sweep counts every other one as failed
NOT_FAILED = ("ok", "stopped")


def empty_row() -> dict[str, Any]:
    return dict.fromkeys(RESULT_COLUMNS)


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, float) and not math.isfinite(value):
        return None  # JSON has no NaN/inf; null reads back as missing in pandas
    if isinstance(value, Path):
        return str(value)
    return value


def write_result(out_dir: str | Path, row: dict[str, Any], complete: bool = True) -> Path:
    """Write ``row`` as ``out_dir/result.json`` atomically."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / RESULT_FILE
    tmp = out_dir / (RESULT_FILE + ".tmp")
    tmp.write_text(
        json.dumps(_jsonable({**row, "complete": complete}), indent=2, sort_keys=False) + "\n"
    )
    os.replace(tmp, path)
    return path


def read_result(path: str | Path) -> dict[str, Any]:
    """Read one ``result.json``; raises ValueError naming the file if it is not a result row."""
    path = Path(path)
    try:
        row = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise ValueError(f"{path}: not a readable result.json ({exc})") from exc
    if not isinstance(row, dict):
        raise ValueError(f"{path}: not a result row (a JSON {type(row).__name__}, not an object)")
    for key in ("status", "world"):
        if not isinstance(row.get(key), str):
            raise ValueError(
                f"{path}: not a result row ({key!r} is {row.get(key)!r}, not a string)"
            )
    return row


def is_complete(out_dir: str | Path) -> bool:
    """True when ``out_dir`` holds a finished run (its result.json says complete)."""
    path = Path(out_dir) / RESULT_FILE
    if not path.is_file():
        return False
    try:
        return bool(read_result(path).get("complete"))
    except ValueError:
        return False
