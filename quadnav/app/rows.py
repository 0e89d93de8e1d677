"""A result row's identity columns, read off a composed config: choices, overrides, labels.

Tables never parse directory names: every row carries the option chosen in each config
group (``hydra.runtime.choices``), the command-line overrides, the seed and the provenance.
"""

from __future__ import annotations

from typing import Any

from omegaconf import DictConfig, OmegaConf

from quadnav.io.provenance import provenance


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
    row: dict[str, Any] = {
        "world": choices.get("world", cfg.world.get("name")),
        "robot": choices.get("robot", cfg.robot.get("name")),
        "seed": int(cfg.seed),
    }
    row.update({col: backend_label(cfg, choices, g, k) for col, (g, k) in _BACKEND_COLUMNS.items()})
    row.update(provenance(choices=choices, overrides=overrides_of(cfg), seed=int(cfg.seed)))
    return row
