"""Hydra at the edge: composing configs and building the pluggable stages from them.

Every pluggable choice is a config group whose option files name a class with
``_target_``. ``build(cfg, Base, group)`` instantiates it and checks that it is a ``Base``:
the option files are the whole registry, and a user's plugin is a subclass plus a YAML
file (or ``group._target_=pkg.Class`` on the command line).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, TypeVar

from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.errors import InstantiationException
from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

from quadnav.errors import ConfigError
from quadnav.paths import CONF_DIR

T = TypeVar("T")


def build(cfg: DictConfig | dict[str, Any], base: type[T], group: str, **kwargs: Any) -> T:
    """Instantiate ``cfg`` (an option of config group ``group``) and check it is a ``base``.

    Extra ``kwargs`` are passed to the constructor (objects the runner made, such as the
    robot model). Any failure becomes a ``ConfigError`` whose one line names the group, the
    target and the problem.
    """
    target = _target_of(cfg)
    if target is None:
        raise ConfigError(f"{group}: the option has no _target_; name the class to build")
    try:
        obj = instantiate(cfg, _convert_="all", **kwargs)
    except InstantiationException as exc:
        raise ConfigError(f"{group}: _target_={target}: {_cause(exc)}") from exc
    except Exception as exc:  # a constructor's own validation error
        raise ConfigError(f"{group}: _target_={target}: {exc}") from exc
    if not isinstance(obj, base):
        raise ConfigError(
            f"{group}: _target_={target} built {type(obj).__name__}, "
            f"which is not a {base.__name__}"
        )
    return obj


def _target_of(cfg: DictConfig | dict[str, Any]) -> str | None:
    if isinstance(cfg, DictConfig):
        return cfg.get("_target_")
    return cfg.get("_target_") if isinstance(cfg, dict) else None


def _cause(exc: BaseException) -> str:
    """The innermost message of an instantiate failure, on one line."""
    inner: BaseException = exc
    while inner.__cause__ is not None:
        inner = inner.__cause__
    text = str(inner) if inner is not exc else str(exc)
    if isinstance(inner, ImportError | ModuleNotFoundError | AttributeError):
        text = f"cannot import it ({inner})"
    if isinstance(inner, TypeError) and "unexpected keyword" in text:
        text = f"the class does not take that argument ({text})"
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
