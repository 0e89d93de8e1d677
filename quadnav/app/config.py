"""Hydra at the edge: composing configs and building the pluggable stages from them.

Every pluggable choice is a config group whose option files name a class with
``_target_``. ``build(cfg, Base, group)`` instantiates it and checks that it is a ``Base``:
the option files are the whole registry, and a user's plugin is a subclass plus a YAML
file (or ``group._target_=pkg.Class`` on the command line).
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TypeVar

from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import InstantiationException
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from quadnav.errors import ConfigError, missing_dependency
from quadnav.paths import CONF_DIR

T = TypeVar("T")


def build(cfg: DictConfig | dict[str, Any], base: type[T], group: str, **kwargs: Any) -> T:
    """Instantiate ``cfg`` (an option of config group ``group``) and check it is a ``base``.

    Extra ``kwargs`` are passed to the constructor (objects the runner made, such as the
    robot model). Any failure becomes a ``ConfigError`` whose one line names the group, the
    target and the problem. A target class that is not a ``base`` subclass is refused
    before it is called (its constructor would otherwise fail on the group's keys first).
    """
    target = check_target(cfg, base, group)
    try:
        if kwargs:
            # objects the runner made (a World of trimesh meshes, the robot model) go to the
            # constructor as they are: merged into the config, OmegaConf would try (and fail)
            # to convert them, e.g. the World dataclass's Trimesh fields
            obj = instantiate(cfg, _convert_="all", _partial_=True)(**kwargs)
        else:
            obj = instantiate(cfg, _convert_="all")
    except Exception as exc:  # a constructor's own validation error, or a missing package
        missing = missing_dependency(exc, f"needed to build {group}: {target}")
        if missing is not None:
            raise missing from exc
        if isinstance(exc, InstantiationException):
            raise ConfigError(f"{group}: _target_={target}: {_cause(exc, group)}") from exc
        raise ConfigError(f"{group}: _target_={target}: {exc}") from exc
    if not isinstance(obj, base):  # a factory function's result
        raise ConfigError(
            f"{group}: _target_={target} built {type(obj).__name__}, which is not a {base.__name__}"
        )
    return obj


def check_target(cfg: DictConfig | dict[str, Any], base: type, group: str) -> str:
    """Check that ``cfg._target_`` imports and, if it is a class, subclasses ``base``.

    Cheap (nothing is constructed), so the command line can check groups whose objects
    need others to be built (``robot``, ``collision``). Returns the target; raises
    ``ConfigError`` naming the group, the target and the problem.
    """
    target = _target_of(cfg)
    if target is None:
        raise ConfigError(f"{group}: the option has no _target_; name the class to build")
    obj = _locate(str(target), group)
    if isinstance(obj, type) and not issubclass(obj, base):
        raise ConfigError(
            f"{group}: _target_={target} is the class {obj.__name__}, which is not a "
            f"{base.__name__} (subclass {base.__module__}.{base.__name__})"
        )
    return str(target)


def _locate(target: str, group: str) -> Any:
    """Import ``pkg.module.Name``: the longest importable module prefix, then attributes.

    Tells apart a module that is not there (a typo, or the plugin not on the path) from a
    module that is there but fails to import, and from a missing name in a module.
    """
    parts = target.split(".")
    if not all(parts):
        raise ConfigError(f"{group}: _target_={target}: not a dotted path such as my_pkg.MyClass")
    module, n = None, 0
    for i in range(len(parts), 0, -1):
        name = ".".join(parts[:i])
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name is not None and name.startswith(exc.name):
                continue  # this prefix does not exist: try a shorter one
            missing = missing_dependency(exc, f"imported by {name}, the {group} option's module")
            if missing is not None and not parts[0].startswith(missing.package):
                raise missing from exc
            raise ConfigError(
                f"{group}: _target_={target}: cannot import it: importing {name} failed ({exc})"
            ) from exc
        except Exception as exc:
            raise ConfigError(
                f"{group}: _target_={target}: cannot import it: importing {name} failed "
                f"({type(exc).__name__}: {exc})"
            ) from exc
        n = i
        break
    if module is None:
        raise ConfigError(
            f"{group}: _target_={target}: cannot import it (no module named {parts[0]!r}; "
            "is the plugin's package installed or on PYTHONPATH?)"
        )
    obj: Any = module
    for i in range(n, len(parts)):
        if not hasattr(obj, parts[i]):
            raise ConfigError(
                f"{group}: _target_={target}: cannot import it "
                f"(module {'.'.join(parts[:i])!r} has no attribute {parts[i]!r})"
            )
        obj = getattr(obj, parts[i])
    return obj


def _target_of(cfg: DictConfig | dict[str, Any]) -> str | None:
    if isinstance(cfg, DictConfig):
        return cfg.get("_target_")
    return cfg.get("_target_") if isinstance(cfg, dict) else None


def _cause(exc: BaseException, group: str = "") -> str:
    """The innermost message of an instantiate failure, on one line."""
    inner: BaseException = exc
    while inner.__cause__ is not None:
        inner = inner.__cause__
    text = str(inner) if inner is not exc else str(exc)
    if isinstance(inner, ImportError | ModuleNotFoundError | AttributeError):
        text = f"cannot import it ({inner})"
    if isinstance(inner, TypeError) and "unexpected keyword" in text:
        arg = re.search(r"unexpected keyword argument '(\w+)'", text)
        key = f"{group.replace('/', '.')}.{arg.group(1)}" if arg and group else None
        hint = f"; remove {key} or check its spelling" if key else ""
        text = f"the class does not take that argument ({text}{hint})"
    return " ".join(text.split())


def compose(
    overrides: Sequence[str] = (),
    config_name: str = "config",
    extra_search_path: Sequence[str | Path] = (),
) -> DictConfig:
    """Compose quadnav's config outside a Hydra app (tests, notebooks, scripts).

    ``extra_search_path`` adds a user's config folders, as ``hydra.searchpath`` does on the
    command line.
    """
    overrides = list(overrides)
    if extra_search_path:
        paths = ",".join(
            f"file://{Path(p).resolve()}" if "://" not in str(p) else str(p)
            for p in extra_search_path
        )
        overrides.append(f"hydra.searchpath=[{paths}]")
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = hydra_compose(config_name=config_name, overrides=overrides, return_hydra_config=True)
    return cfg


def to_container(cfg: DictConfig) -> dict[str, Any]:
    """The resolved config as plain dicts and lists (for result rows and traces)."""
    return OmegaConf.to_container(cfg, resolve=True)  # type: ignore[return-value]
