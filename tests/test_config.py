"""Every option file of every config group composes and builds (a broken YAML fails here)."""

from __future__ import annotations

from pathlib import Path

import pytest

from quadnav.app.config import build
from quadnav.errors import ConfigError
from quadnav.gait.base import Gait
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.paths import CONF_DIR
from quadnav.planning.body.base import BodyPlanner
from quadnav.planning.steps.base import StepPlanner
from quadnav.sim.base import Simulator
from quadnav.world.world import WorldGenerator

# group -> (config key path, base class); robot and collision are built in their own tests
# (they need a physics client and a world)
GROUPS = {
    "world": ("world", WorldGenerator),
    "heightmap": ("heightmap", HeightMapper),
    "costmap": ("costmap", CostModel),
    "planner/body": ("planner.body", BodyPlanner),
    "planner/steps": ("planner.steps", StepPlanner),
    "gait": ("gait", Gait),
    "sim": ("sim", Simulator),
}
OPTIONS = sorted(
    (group, p.stem)
    for group in [*GROUPS, "robot", "collision", "experiment", "preset"]
    for p in (CONF_DIR / group).glob("*.yaml")
)


def test_every_group_has_options():
    groups = {g for g, _ in OPTIONS}
    assert set(GROUPS) | {"robot", "collision"} <= groups


@pytest.mark.parametrize(("group", "option"), OPTIONS, ids=[f"{g}={o}" for g, o in OPTIONS])
def test_option_composes_and_builds(cfg_factory, group, option):
    cfg = cfg_factory(f"{group}={option}")
    if group in GROUPS:
        key, base = GROUPS[group]
        node = cfg
        for part in key.split("."):
            node = node[part]
        assert isinstance(build(node, base, group), base)
    else:  # built with a robot and a world in tests/robot and tests/collision
        assert cfg.hydra.runtime.choices[group] == option


def test_every_yaml_file_is_an_option():
    """No stray YAML outside the groups (it would never be composed, so never tested)."""
    known = {CONF_DIR / "config.yaml"} | {CONF_DIR / g / f"{o}.yaml" for g, o in OPTIONS}
    stray = [p for p in Path(CONF_DIR).rglob("*.yaml") if p not in known and "hydra" not in p.parts]
    assert not stray


def test_build_rejects_a_class_of_the_wrong_base(cfg_factory):
    cfg = cfg_factory()
    with pytest.raises(ConfigError, match=r"planner/body: _target_=quadnav.maps.grid_map.GridMap"):
        build(
            {
                "_target_": "quadnav.maps.grid_map.GridMap",
                "data": [[0, 0], [0, 0]],
                "origin": [0, 0],
                "resolution": 1,
            },
            BodyPlanner,
            "planner/body",
        )
    assert cfg.seed == 0


def test_build_names_a_missing_module():
    with pytest.raises(
        ConfigError, match=r"planner/body: _target_=no_such_pkg.Planner: cannot import"
    ):
        build({"_target_": "no_such_pkg.Planner"}, BodyPlanner, "planner/body")
