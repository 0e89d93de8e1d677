"""quadnav from Python: ``quadnav.run(world="blocks", overrides={...}) -> Result``.

The same pipeline as the ``quadnav`` command, with nothing of Hydra on the caller's side:
options and overrides are plain strings and values, and the result holds the value objects
each stage made (world, maps, body path, footsteps, motion) beside the result row::

    import quadnav
    result = quadnav.run(world="step", overrides={"planner.steps.w_y": 2.0})
    result.success, result.row["n_steps"], result.maps.cost.data.shape

The stages stay importable and usable one by one (``quadnav.pipeline``, ``quadnav.maps``,
``quadnav.planning`` ...); this is the whole chain in one call.
"""

from __future__ import annotations

import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from quadnav.pipeline import RunState


@dataclass(frozen=True)
class Result:
    """One run: its row (``result.json``), its run directory and what each stage made."""

    row: dict[str, Any]
    out_dir: Path
    state: RunState

    @property
    def success(self) -> bool:
        return self.row.get("success") is True

    @property
    def status(self) -> str:
        return str(self.row.get("status"))

    def __getattr__(
        self, name: str
    ) -> Any:  # world, robot, maps, body_path, footsteps, motion, sim
        if name in RunState.__dataclass_fields__:
            return getattr(self.state, name)
        raise AttributeError(name)


def run(
    world: str = "flat",
    robot: str = "robosimian",
    overrides: Mapping[str, Any] | Sequence[str] = (),
    out_dir: str | Path | None = None,
) -> Result:
    """Run the whole pipeline on ``world`` with ``robot``; ``overrides`` as on the command line
    (``{"heightmap.resolution": 0.05, "planner/body": "ompl"}`` or ``["stop_after=steps"]``).

    ``out_dir`` defaults to a new temporary folder. Bad input raises ``ConfigError``;
    a failed stage or a dirty walk is in ``result.status`` (``result.success`` is False).
    """
    from quadnav.app.config import compose
    from quadnav.app.runner import run as run_config

    items = (
        [f"{k}={_value(v)}" for k, v in overrides.items()]
        if isinstance(overrides, Mapping)
        else list(overrides)
    )
    out = Path(out_dir) if out_dir is not None else Path(tempfile.mkdtemp(prefix="quadnav-"))
    cfg = compose([f"world={world}", f"robot={robot}", *items, f"hydra.run.dir={out}"])
    state = RunState()
    row = run_config(cfg, out, skip_complete=False, state=state)
    return Result(row, out, state)


def _value(v: Any) -> str:
    if v is None:
        return "null"
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, list | tuple):
        return "[" + ",".join(_value(x) for x in v) + "]"
    return str(v)
