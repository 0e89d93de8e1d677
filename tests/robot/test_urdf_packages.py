"""The URDF reader finds ``package://`` meshes the way ROS tools do, and refuses joints
its kinematics cannot move (issue 18).

Small hand-written URDFs and meshes in a temporary folder: each mesh is a box of its own
size, so a test can tell which file was loaded.
"""

from __future__ import annotations

from importlib import metadata
from pathlib import Path

import numpy as np
import pytest
import trimesh

from quadnav.errors import InputError, MissingDependency
from quadnav.robot.package_paths import example_robot_data_root, resolve_spec_urdf
from quadnav.robot.urdf import read_urdf

MESH_URDF = """<robot name="r">
  <link name="torso"><collision><geometry><mesh filename="{uri}"/></geometry></collision></link>
</robot>"""

JOINT_URDF = """<robot name="r">
  <link name="torso"/>
  <link name="leg"><collision><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="{name}" type="{type}">
    <parent link="torso"/><child link="leg"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/>
  </joint>
</robot>"""


def _package(root: Path, name: str | None, extents: tuple[float, float, float]) -> None:
    """A ROS package folder: package.xml naming it (unless None) and meshes/body.stl."""
    (root / "meshes").mkdir(parents=True)
    if name is not None:
        (root / "package.xml").write_text(f"<package><name>{name}</name></package>")
    trimesh.creation.box(extents=extents).export(root / "meshes" / "body.stl")


def _urdf(folder: Path, text: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "robot.urdf").write_text(text)
    return folder / "robot.urdf"


def _extents(path: Path) -> np.ndarray:
    (shape,) = read_urdf(path).shapes["torso"]
    return np.ptp(shape.mesh.vertices, axis=0)


def test_package_found_by_its_package_xml_above_the_urdf(tmp_path):
    # the folder is not called like the package: only its package.xml says which it is, so
    # the old reader (which stripped "package://" and looked beside the URDF) missed it
    _package(tmp_path / "src" / "checkout", "dog_description", (0.4, 0.2, 0.1))
    urdf = _urdf(
        tmp_path / "src" / "checkout" / "urdf",
        MESH_URDF.format(uri="package://dog_description/meshes/body.stl"),
    )
    np.testing.assert_allclose(_extents(urdf), [0.4, 0.2, 0.1], atol=1e-9)


def test_package_found_through_ros_package_path(tmp_path, monkeypatch):
    _package(tmp_path / "ws" / "dog_description", "dog_description", (0.3, 0.3, 0.1))
    urdf = _urdf(
        tmp_path / "elsewhere", MESH_URDF.format(uri="package://dog_description/meshes/body.stl")
    )
    with pytest.raises(InputError, match="dog_description"):
        read_urdf(urdf)
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))
    np.testing.assert_allclose(_extents(urdf), [0.3, 0.3, 0.1], atol=1e-9)


def test_package_found_through_ament_prefix_path(tmp_path, monkeypatch):
    _package(tmp_path / "install" / "share" / "dog_description", None, (0.2, 0.1, 0.1))
    urdf = _urdf(
        tmp_path / "elsewhere", MESH_URDF.format(uri="package://dog_description/meshes/body.stl")
    )
    monkeypatch.setenv("AMENT_PREFIX_PATH", f"/nonexistent:{tmp_path / 'install'}")
    np.testing.assert_allclose(_extents(urdf), [0.2, 0.1, 0.1], atol=1e-9)


def test_the_package_above_the_urdf_wins_over_the_environment(tmp_path, monkeypatch):
    _package(tmp_path / "mine", "dog_description", (0.5, 0.1, 0.1))
    _package(tmp_path / "ws" / "dog_description", "dog_description", (0.1, 0.1, 0.1))
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))
    urdf = _urdf(
        tmp_path / "mine" / "urdf",
        MESH_URDF.format(uri="package://dog_description/meshes/body.stl"),
    )
    np.testing.assert_allclose(_extents(urdf), [0.5, 0.1, 0.1], atol=1e-9)


def test_a_missing_package_mesh_names_the_uri(tmp_path):
    urdf = _urdf(tmp_path / "u", MESH_URDF.format(uri="package://nowhere_pkg/meshes/body.stl"))
    with pytest.raises(InputError, match=r"link torso.*package://nowhere_pkg/meshes/body\.stl"):
        read_urdf(urdf)


@pytest.mark.parametrize("jtype", ["prismatic", "floating", "planar", "revolut"])
def test_joints_that_do_not_turn_about_an_axis_are_refused(tmp_path, jtype):
    urdf = _urdf(tmp_path, JOINT_URDF.format(name="slider_joint", type=jtype))
    with pytest.raises(InputError, match=rf"joint slider_joint: type '{jtype}' is not supported"):
        read_urdf(urdf)


@pytest.mark.parametrize("jtype", ["revolute", "continuous", "fixed"])
def test_joints_the_kinematics_handle_are_read(tmp_path, jtype):
    joint = read_urdf(_urdf(tmp_path, JOINT_URDF.format(name="hip", type=jtype))).joints["hip"]
    assert joint.type == jtype
    assert (joint.lower, joint.upper) == ((-0.1, 0.1) if jtype == "revolute" else (-np.inf, np.inf))


def test_example_robot_data_missing_names_the_package_and_the_extra(tmp_path):
    # an empty search path: the distribution lookup itself finds nothing, as when it is
    # not installed
    with pytest.raises(MissingDependency, match=r"example-robot-data.*quadnav\[robots\]"):
        example_robot_data_root("robot spec go1", search_path=(str(tmp_path),))


@pytest.mark.skipif(
    not list(metadata.distributions(name="example-robot-data")),
    reason="example-robot-data is not installed (pip install '.[robots]'; [test] has it)",
)
def test_example_robot_data_uri_is_a_file_of_the_installed_package():
    path = resolve_spec_urdf("example_robot_data://go2_description/urdf/go2.urdf", Path("x.yaml"))
    assert path.is_file()
    # go2's meshes are all package://example-robot-data/...: found above the URDF
    urdf = read_urdf(path)
    assert sum(s.kind == "mesh" for shapes in urdf.shapes.values() for s in shapes) >= 16
