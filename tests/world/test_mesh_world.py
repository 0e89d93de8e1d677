"""world=mesh: any mesh file trimesh reads, path resolution and bad files."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from quadnav.errors import ConfigError, InputError
from quadnav.paths import WORLDS_DIR
from quadnav.world.mesh_file import BOUNDS_INSET, MeshFileWorld
from quadnav.world.primitives import height_field
from tests.world.worlds_from_conf import make_world


def small_terrain() -> trimesh.Trimesh:
    xs, ys = np.linspace(-1.0, 2.0, 7), np.linspace(0.0, 1.5, 4)
    gx, gy = np.meshgrid(xs, ys)
    return height_field(xs, ys, 0.1 * gx + 0.05 * gy)


def test_example_mesh_world_defaults_region_start_and_goal_from_the_mesh():
    world = make_world("mesh")
    mesh = trimesh.load(WORLDS_DIR / "example_terrain.obj", force="mesh")
    (x0, y0, _), (x1, y1, _) = mesh.bounds
    d = BOUNDS_INSET
    assert world.region == pytest.approx((x0 + d, y0 + d, x1 - d, y1 - d))
    xmin, ymin, xmax, ymax = world.region
    assert world.start == pytest.approx((xmin + 0.15 * (xmax - xmin), (ymin + ymax) / 2, 0.0))
    assert world.goal == pytest.approx((xmax - 0.15 * (xmax - xmin), (ymin + ymax) / 2, 0.0))


@pytest.mark.parametrize("ext", ["obj", "stl", "ply", "off", "glb"])
def test_reads_every_common_format(tmp_path, ext):
    path = tmp_path / f"terrain.{ext}"
    small_terrain().export(path)
    world = MeshFileWorld("mesh", str(path)).build()
    assert len(world.terrain[0].faces) == len(small_terrain().faces)
    assert world.region == pytest.approx((-1.0 + 1e-3, 1e-3, 2.0 - 1e-3, 1.5 - 1e-3))


def test_path_is_resolved_against_the_current_directory_then_worlds_dir(tmp_path, monkeypatch):
    small_terrain().export(tmp_path / "example_terrain.obj")
    monkeypatch.chdir(tmp_path)
    here = MeshFileWorld("mesh", "example_terrain.obj")
    assert here.path.resolve() == (tmp_path / "example_terrain.obj").resolve()
    (tmp_path / "example_terrain.obj").unlink()
    shipped = MeshFileWorld("mesh", "example_terrain.obj")
    assert shipped.path == WORLDS_DIR / "example_terrain.obj"


def test_region_start_and_goal_from_the_config(tmp_path):
    path = tmp_path / "t.stl"
    small_terrain().export(path)
    world = make_world(
        "mesh", path=str(path), region=[0, 0, 1.5, 1.2], start=[0.3, 0.6, 0], goal=[1.2, 0.6, 1.57]
    )
    assert world.region == (0.0, 0.0, 1.5, 1.2)
    assert world.goal == (1.2, 0.6, 1.57)


def test_missing_mesh_names_world_path():
    with pytest.raises((ConfigError, InputError), match=r"world\.path=no_such_mesh\.obj"):
        make_world("mesh", path="no_such_mesh.obj")


def test_unreadable_mesh_names_world_path(tmp_path):
    bad = tmp_path / "garbage.stl"
    bad.write_bytes(b"\x00\x01 this is not a mesh \xff" * 3)
    with pytest.raises(InputError, match=r"world\.path="):
        make_world("mesh", path=str(bad))
    empty = tmp_path / "empty.obj"
    empty.write_text("# nothing\n")
    with pytest.raises(InputError, match=r"world\.path="):
        make_world("mesh", path=str(empty))


def test_start_outside_the_mesh_region_names_world_start(tmp_path):
    path = tmp_path / "t.ply"
    small_terrain().export(path)
    with pytest.raises(ConfigError, match=r"world\.start"):
        make_world("mesh", path=str(path), start=[5.0, 0.5, 0.0])
