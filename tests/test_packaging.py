"""The package ships its data folders and finds them from any directory."""

from __future__ import annotations

import tomllib
from pathlib import Path

from quadnav import paths

REPO = Path(__file__).resolve().parents[1]


def test_every_package_is_listed_in_pyproject():
    listed = set(
        tomllib.loads((REPO / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    )
    found = {
        ".".join(p.parent.relative_to(REPO).parts) for p in (REPO / "quadnav").rglob("__init__.py")
    }
    assert found <= listed, f"add to [tool.setuptools] packages: {sorted(found - listed)}"


def test_data_folders_resolve_to_real_folders():
    assert (paths.CONF_DIR / "config.yaml").is_file()
    assert paths.WORLDS_DIR.is_dir() and paths.ROBOTS_DIR.is_dir()


def test_resolve_data_path_prefers_existing_then_folder(tmp_path):
    f = tmp_path / "x.obj"
    f.write_text("")
    assert paths.resolve_data_path(f, paths.WORLDS_DIR) == f
    assert paths.resolve_data_path("no/such/file.obj", paths.WORLDS_DIR) == Path("no/such/file.obj")


def test_wheel_ships_conf_and_finds_it_from_another_directory(tmp_path):
    """A non-editable install resolves conf/, worlds/ and robots/ inside the installed package."""
    import subprocess
    import sys

    target = tmp_path / "site"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "-q",
            "--no-deps",
            "--target",
            str(target),
            str(REPO),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    out = subprocess.run(
        [
            sys.executable,
            "-c",
            "from quadnav import paths; print(paths.CONF_DIR); print(paths.ROBOTS_DIR)",
        ],
        cwd=tmp_path,
        env={"PYTHONPATH": str(target), "PATH": "/usr/bin:/bin"},
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    assert all(Path(p).is_relative_to(target) for p in out)
    assert (Path(out[0]) / "config.yaml").is_file()
    assert list((target / "quadnav" / "conf").rglob("*.yaml"))
