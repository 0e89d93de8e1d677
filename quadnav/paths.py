"""Where quadnav's data folders are, in a source checkout and in an installed wheel.

The repository keeps ``conf/``, ``worlds/`` and ``robots/`` at its top level; the wheel
ships them inside the package (``quadnav/conf`` ...). Every lookup goes through here so
that no code depends on the current directory.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def _data_dir(name: str) -> Path:
    installed = _PACKAGE / name
    if installed.is_dir():
        return installed
    checkout = _PACKAGE.parent / name
    if checkout.is_dir():
        return checkout
    raise FileNotFoundError(
        f"quadnav data folder {name!r} not found in {installed} or {checkout}; "
        "reinstall quadnav (pip install .)"
    )


CONF_DIR = _data_dir("conf")
WORLDS_DIR = _data_dir("worlds")
ROBOTS_DIR = _data_dir("robots")
REPO_ROOT = _PACKAGE.parent


def resolve_data_path(path: str | Path, folder: Path) -> Path:
    """A path as given if it exists, else relative to one of quadnav's data folders."""
    p = Path(path).expanduser()
    if p.is_absolute() or p.exists():
        return p
    candidate = folder / p
    return candidate if candidate.exists() else p
