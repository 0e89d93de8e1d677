"""Every module imports, and every option of every config group builds for real.

``tests/test_config.py`` builds the stage objects; this goes one level further where a
stage's object needs others: every world is built into its ``World`` (meshes and all),
every robot into a ``RobotModel`` (URDF, meshes, reach), and every collision backend with
every robot on a world. A package that pyproject.toml forgets to declare fails here, in
CI's fresh virtual environment, instead of in a user's first run.
"""

from __future__ import annotations

import importlib
import pkgutil
import sys
import textwrap

import pytest

import quadnav
from quadnav.app.config import build
from quadnav.collision.base import CollisionChecker
from quadnav.errors import ConfigError, MissingDependency, missing_dependency
from quadnav.paths import CONF_DIR
from quadnav.robot.model import RobotModel
from quadnav.world.world import World, WorldGenerator

MODULES = sorted(m.name for m in pkgutil.walk_packages(quadnav.__path__, prefix="quadnav."))
WORLDS = sorted(p.stem for p in (CONF_DIR / "world").glob("*.yaml"))
ROBOTS = sorted(p.stem for p in (CONF_DIR / "robot").glob("*.yaml"))
COLLISIONS = sorted(p.stem for p in (CONF_DIR / "collision").glob("*.yaml"))


@pytest.mark.parametrize("name", MODULES)
def test_every_module_imports(name):
    assert importlib.import_module(name).__name__ == name


@pytest.mark.parametrize("world", WORLDS)
def test_every_world_builds_its_terrain(cfg_factory, world):
    cfg = cfg_factory(f"world={world}")
    built = build(cfg.world, WorldGenerator, "world").build()
    assert isinstance(built, World)
    assert built.terrain and all(len(m.faces) > 0 for m in built.terrain)


@pytest.fixture(scope="module")
def flat_world():
    from quadnav.app.config import compose

    return build(compose(["world=flat"]).world, WorldGenerator, "world").build()


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("collision", COLLISIONS)
def test_every_robot_builds_with_every_collision_backend(
    cfg_factory, tmp_path, flat_world, robot, collision
):
    cfg = cfg_factory(
        f"robot={robot}", f"collision={collision}", f"robot.reach_cache_dir={tmp_path}"
    )
    model = build(cfg.robot, RobotModel, "robot")
    try:
        assert model.spec.name == robot
        checker = build(cfg.collision, CollisionChecker, "collision", robot=model, world=flat_world)
        try:
            # the nominal pose over the start: checked, not only constructed
            torso = model.nominal_torso(*flat_world.start[:2], flat_world.start[2])
            report = checker.check(torso, model.nominal_q(), [True] * 4)
            assert not report.self_collision
        finally:
            checker.close()
    finally:
        model.close()


# ---- a missing package is reported as what it is ---------------------------------------------


@pytest.fixture
def plugin_needing_a_missing_package(tmp_path, monkeypatch):
    """A real plugin module whose import fails on a package that is not installed."""
    (tmp_path / "needs_absent.py").write_text(
        textwrap.dedent(
            """
            import quadnav_absent_dependency  # not installed anywhere

            class Planner:
                pass
            """
        )
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    yield "needs_absent.Planner"
    sys.modules.pop("needs_absent", None)


def test_a_missing_package_inside_a_plugin_is_not_a_config_error(
    plugin_needing_a_missing_package,
):
    from quadnav.planning.body.base import BodyPlanner

    with pytest.raises(MissingDependency, match="'quadnav_absent_dependency' is not installed"):
        build({"_target_": plugin_needing_a_missing_package}, BodyPlanner, "planner/body")


def test_the_install_advice_names_the_distribution_not_the_import():
    # `pip install foxglove` is another project; the traces need foxglove-sdk
    assert "pip install foxglove-sdk)" in str(MissingDependency("foxglove"))
    assert "pip install python-fcl)" in str(MissingDependency("fcl"))
    assert "pip install networkx)" in str(MissingDependency("networkx"))


def test_a_typo_in_the_target_stays_a_config_error():
    from quadnav.planning.body.base import BodyPlanner

    with pytest.raises(ConfigError, match="cannot import"):
        build({"_target_": "quadnav.planning.body.nosuch.Planner"}, BodyPlanner, "planner/body")


def test_trimesh_deferred_import_errors_name_the_package():
    """trimesh re-raises a missing optional import from its message alone (no ``name``)."""
    from trimesh.exceptions import ExceptionWrapper

    wrapped = ExceptionWrapper(ModuleNotFoundError("No module named 'networkx'"))
    with pytest.raises(ModuleNotFoundError) as info:
        wrapped.some_function()
    assert info.value.name is None
    found = missing_dependency(info.value, "loading meshes")
    assert isinstance(found, MissingDependency) and found.package == "networkx"
    assert "not a mistake in the config" in str(found)
    assert missing_dependency(ValueError("no")) is None
    assert missing_dependency(ModuleNotFoundError("No module named 'quadnav.x'")) is None


def test_cli_exits_3_naming_the_missing_package(tmp_path, plugin_needing_a_missing_package):
    from quadnav_cli import run_cli

    proc = run_cli(
        f"planner.body._target_={plugin_needing_a_missing_package}",
        f"hydra.run.dir={tmp_path / 'run'}",
        timeout=120,
        extra_path=(tmp_path,),
    )
    lines = [line for line in proc.stderr.splitlines() if line.strip()]
    assert proc.returncode == 3, proc.stderr
    assert len(lines) == 1 and lines[0].startswith("quadnav: missing dependency:"), lines
    assert "quadnav_absent_dependency" in lines[0]
