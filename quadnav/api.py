"""quadnav from Python: ``quadnav.run(world="blocks", overrides={...}) -> Result``.

The same pipeline as the ``quadnav`` command, with nothing of Hydra on the caller's side:
options and overrides are plain strings and values, and the result holds the value objects
each stage made (world, maps, body path, footsteps, motion) beside the result row::

    import quadnav
    result = quadnav.run(world="step", overrides={"planner.steps.w_y": 2.0})
    result.success, result.row["n_steps"], result.maps.cost.data.shape

The stages stay usable one by one: ``components(...)`` builds them from the same options
(``parts.world.build()``, ``parts.heightmap.build(world, rng)``, ``parts.body.plan(...)``,
exactly the calls ``quadnav.pipeline`` makes), and every stage is also a plain class that
can be built by hand. ``examples/quickstart.ipynb`` walks through both.
"""

from __future__ import annotations

import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from quadnav.errors import ConfigError
from quadnav.pipeline import Components, RunSettings, RunState

Overrides = Mapping[str, Any] | Sequence[str]


@dataclass(frozen=True, repr=False)
class Result:
    """One run: its row (``result.json``), its run directory and what each stage made.

    A stage that did not run (a planning failure, ``stop_after``) leaves its value None.
    """

    row: dict[str, Any]
    out_dir: Path
    state: RunState

    def __repr__(self) -> str:
        # one line: the default repr prints every map and motion array, pages of them in a
        # notebook cell that ends with `result`
        return (
            f"Result(world={self.row.get('world')!r}, robot={self.row.get('robot')!r}, "
            f"status={self.status!r}, success={self.success}, out_dir='{self.out_dir}')"
        )

    @property
    def success(self) -> bool:
        return self.row.get("success") is True

    @property
    def status(self) -> str:
        return str(self.row.get("status"))

    # Each stage's value object, spelled out (not forwarded by __getattr__) so that editors
    # and notebooks complete them and type checkers know their types.
    @property
    def world(self):  # quadnav.world.world.World
        return self.state.world

    @property
    def robot(self):  # quadnav.robot.model.RobotModel (its physics client already closed)
        return self.state.robot

    @property
    def maps(self):  # quadnav.maps.terrain.TerrainMaps: height, gradient, cost, scatter
        return self.state.maps

    @property
    def body_path(self):  # quadnav.planning.body.base.BodyPath
        return self.state.body_path

    @property
    def footsteps(self):  # quadnav.planning.steps.base.FootstepPlan
        return self.state.footsteps

    @property
    def motion(self):  # quadnav.gait.base.Motion
        return self.state.motion

    @property
    def sim(self) -> dict[str, Any]:  # the physics replay's metrics and samples ({} without)
        return self.state.sim

    @property
    def trace_path(self) -> Path:
        """``trace.mcap``: open it in Foxglove, or read it with ``mcap.reader.make_reader``."""
        return self.out_dir / "trace.mcap"

    @property
    def figures(self) -> list[Path]:
        """The run's PNG figures (cost map, stability margin, foot heights), those it drew."""
        return sorted((self.out_dir / "figures").glob("*.png"))


def run(
    world: str = "flat",
    robot: str = "robosimian",
    overrides: Overrides = (),
    out_dir: str | Path | None = None,
) -> Result:
    """Run the whole pipeline on ``world`` with ``robot``; ``overrides`` as on the command line
    (``{"heightmap.resolution": 0.05, "planner/body": "ompl"}`` or ``["stop_after=steps"]``).

    ``out_dir`` defaults to a new temporary folder. Bad input raises ``ConfigError``;
    a failed stage or a dirty walk is in ``result.status`` (``result.success`` is False).
    """
    from quadnav.app.runner import run as run_config

    out = Path(out_dir) if out_dir is not None else Path(tempfile.mkdtemp(prefix="quadnav-"))
    cfg = _compose(world, robot, overrides, out)
    state = RunState()
    # skip_complete=False: a caller who runs again into the same folder means to run again
    row = run_config(cfg, out, skip_complete=False, state=state)
    return Result(row, out, state)


def components(
    world: str = "flat", robot: str = "robosimian", overrides: Overrides = ()
) -> tuple[Components, RunSettings]:
    """Every stage built from the same options as ``run``, to be called one by one.

    ``parts.robot()`` makes a robot model (close it when done: it holds a physics client);
    ``quadnav.pipeline.run(parts, settings, out_dir)`` is the whole chain. Bad input raises
    ``ConfigError`` here, before any work.
    """
    from quadnav.app.runner import build_components, settings_of

    cfg = _compose(world, robot, overrides, None)
    return build_components(cfg), settings_of(cfg)


def _compose(world: str, robot: str, overrides: Overrides, out: Path | None):
    # Hydra only here, on first use: `import quadnav` loads none of it
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from quadnav.app.config import compose

    items = (
        [f"{k}={_value(v)}" for k, v in overrides.items()]
        if isinstance(overrides, Mapping)
        else list(overrides)
    )
    run_dir = [] if out is None else [f"hydra.run.dir={out}"]
    try:
        return compose([f"world={world}", f"robot={robot}", *items, *run_dir])
    except (HydraException, OmegaConfBaseException, ValueError) as exc:
        # an unknown option or key: the one ConfigError the caller catches for any bad input,
        # in one line (Hydra appends its whole search path; the options it lists say enough)
        text = str(exc).split("\nConfig search path:")[0]
        raise ConfigError(" ".join(text.split())) from exc


def _value(v: Any) -> str:
    """A Python value as Hydra's override grammar spells it."""
    if v is None:
        return "null"
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, list | tuple):
        return "[" + ",".join(_value(x) for x in v) + "]"
    return str(v)
