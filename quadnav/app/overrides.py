"""Checking command-line overrides before Hydra runs, so a typo ends in one clear line.

Hydra itself reports a bad override over several lines (and a traceback for some); here
each override is composed once (every value of a sweep, with the other overrides at their
first value) and the first failure is turned into one line that names the key.
"""

from __future__ import annotations

from collections.abc import Sequence

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException, OverrideParseException
from omegaconf.errors import OmegaConfBaseException

from quadnav.app.config import compose
from quadnav.errors import MissingDependency, QuadnavError

# Flags the Hydra app takes that are not overrides (and the ones after which it only prints)
_FLAGS = {"-m", "--multirun"}
_INFO_FLAGS = {
    "--help",
    "-h",
    "--hydra-help",
    "--info",
    "-i",
    "--cfg",
    "-c",
    "--resolve",
    "--shell-completion",
    "-sc",
    "--version",
    "--config-dir",
    "-cd",
    "--config-name",
    "-cn",
    "--config-path",
    "-cp",
    "--experimental-rerun",
    "-p",
    "--package",
}


def check_overrides(argv: Sequence[str]) -> str | None:
    """None when the overrides compose, else a one-line description of the first problem."""
    if any(a.split("=")[0] in _INFO_FLAGS for a in argv):
        return None  # let Hydra handle its own informational flags
    overrides = [a for a in argv if a not in _FLAGS]
    try:
        parsed = OverridesParser.create().parse_overrides(overrides)
    except OverrideParseException as exc:
        return f"cannot parse overrides: {_one_line(exc)}"
    base: list[str] = []
    sweeps: list[tuple[str, list[str]]] = []
    for o in parsed:
        key = o.get_key_element()
        if o.is_sweep_override():
            try:
                values = [str(v) for v in o.sweep_string_iterator()]
            except Exception:  # range() and interval sweeps: check one value
                values = []
            sweeps.append((key, values))
            base.append(f"{key}={values[0]}" if values else o.input_line)
        else:
            base.append(o.input_line)
    trials = [base]
    for key, values in sweeps:
        for v in values[1:]:
            trials.append([f"{key}={v}" if b.split("=")[0] == key else b for b in base])
    for trial in trials:
        problem = _compose_problem([t for t in trial if not _is_range_sweep(t)])
        if problem:
            return problem
    return None


def _is_range_sweep(override: str) -> bool:
    value = override.split("=", 1)[-1]
    return value.startswith(("range(", "interval(", "glob("))


# Hydra plugins quadnav's extras install: a launcher or sweeper option Hydra cannot find is
# a package missing (when its module is not importable), not a typo in the config
PLUGINS = {
    "hydra/launcher/joblib": ("hydra_plugins.hydra_joblib_launcher", "hydra-joblib-launcher"),
    "hydra/launcher/ray": ("hydra_plugins.hydra_ray_launcher", "hydra-ray-launcher"),
    "hydra/launcher/submitit_local": (
        "hydra_plugins.hydra_submitit_launcher",
        "hydra-submitit-launcher",
    ),
    "hydra/launcher/submitit_slurm": (
        "hydra_plugins.hydra_submitit_launcher",
        "hydra-submitit-launcher",
    ),
    "hydra/sweeper/optuna": ("hydra_plugins.hydra_optuna_sweeper", "hydra-optuna-sweeper"),
}


def _compose_problem(overrides: list[str]) -> str | None:
    try:
        cfg = compose(overrides)
    except (HydraException, OmegaConfBaseException, ValueError) as exc:
        _raise_missing_plugin(str(exc))
        return _one_line(exc)
    return _build_problem(cfg)


def _raise_missing_plugin(message: str, find_spec=None) -> None:
    """Raise MissingDependency when ``message`` is Hydra not finding a plugin's option and
    the plugin is not installed (``find_spec``: importlib's, or a stand-in for a test)."""
    import importlib.util

    find_spec = find_spec or importlib.util.find_spec
    for option, (module, dist) in PLUGINS.items():
        if f"Could not find '{option}'" in message and find_spec(module) is None:
            raise MissingDependency(dist, f"{option} is its Hydra plugin")


def _build_problem(cfg) -> str | None:
    """Build every pluggable stage once, so a bad _target_ or parameter fails here."""
    from quadnav.app.config import check_target
    from quadnav.app.runner import build_components, settings_of
    from quadnav.collision.base import CollisionChecker
    from quadnav.robot.model import RobotModel

    try:
        build_components(cfg)
        settings_of(cfg)
        # these two need a physics client and a world to build: check their class only
        check_target(cfg.robot, RobotModel, "robot")
        check_target(cfg.collision, CollisionChecker, "collision")
    except MissingDependency:
        raise  # not a problem of the overrides: the caller reports it as what it is
    except QuadnavError as exc:
        return _one_line(exc)
    return None


def _one_line(exc: BaseException) -> str:
    # Hydra appends its whole search path to a missing option; the options list says enough
    text = str(exc).split("\nConfig search path:")[0].replace("\n\n", "; ")
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    return " ".join(lines)
