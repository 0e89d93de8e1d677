"""Where the files a robot spec or a URDF names live: ``package://`` and the data packages.

A URDF names its meshes ``package://PKG/path`` and leaves it to the reader to find the ROS
package ``PKG``. ROS tools find it as a folder whose ``package.xml`` says
``<name>PKG</name>``: rospack crawls ``ROS_PACKAGE_PATH``, ament looks in
``<prefix>/share/PKG`` for each prefix of ``AMENT_PREFIX_PATH``. quadnav does the same, and
first looks up the URDF's own folders, since a URDF is usually shipped inside its package
(example-robot-data's are: ``share/example-robot-data/package.xml`` sits above them), so
no environment variable is needed for a package that carries its own URDFs.

The robot spec's ``urdf:`` key may also name a file inside a Python data package:
``pybullet_data://a1/a1.urdf`` or ``example_robot_data://go1_description/urdf/go1.urdf``.
"""

from __future__ import annotations

import os
import re
import sys
from functools import cache
from importlib import metadata
from pathlib import Path

from quadnav.errors import InputError, MissingDependency

PACKAGE = "package://"
FILE = "file://"
PYBULLET_DATA = "pybullet_data://"
EXAMPLE_ROBOT_DATA = "example_robot_data://"
# example-robot-data ships no Python module: its files are data of the distribution,
# under cmeel.prefix/share/example-robot-data/ (the ROS package of that name)
ERD_DISTRIBUTION = "example-robot-data"
ERD_PACKAGE_XML = "share/example-robot-data/package.xml"
ERD_EXTRA = "quadnav[robots]"

_NAME = re.compile(r"<name>\s*([^<\s]+)\s*</name>")


def package_name(folder: Path) -> str | None:
    """The ``<name>`` of ``folder/package.xml``, or None if there is none."""
    xml = folder / "package.xml"
    if not xml.is_file():
        return None
    match = _NAME.search(xml.read_text(errors="replace"))
    return match.group(1) if match else None


def package_roots(package: str, near: Path) -> list[Path]:
    """Folders that may hold ROS package ``package``, most likely first.

    The folders above ``near`` whose ``package.xml`` names the package (or, for a package
    copied without its ``package.xml``, that are called like it), then those in
    ``ROS_PACKAGE_PATH`` (an entry that is the package or holds it), then
    ``<prefix>/share/<package>`` of each ``AMENT_PREFIX_PATH`` prefix.
    """
    roots = [d for d in [near, *near.parents] if package_name(d) == package]
    roots += [d for d in [near, *near.parents] if d.name == package and d not in roots]
    for entry in _path_list("ROS_PACKAGE_PATH"):
        roots += [d for d in (entry, entry / package) if package_name(d) == package]
    roots += [prefix / "share" / package for prefix in _path_list("AMENT_PREFIX_PATH")]
    return roots


def _path_list(variable: str) -> list[Path]:
    return [Path(p) for p in os.environ.get(variable, "").split(os.pathsep) if p]


def resolve_package_uri(filename: str, base: Path, where: str) -> Path:
    """A URDF's ``filename`` attribute to a file; ``base`` is the URDF's folder.

    ``package://PKG/rest`` is ``rest`` in the first package root that has it; as a last
    resort, ``PKG/rest`` and ``rest`` relative to ``base`` (what pybullet tries, for URDFs
    whose meshes were copied beside them). Raises ``InputError`` naming the places tried.
    """
    if filename.startswith(FILE):
        return Path(filename[len(FILE) :])
    if not filename.startswith(PACKAGE):
        return (base / filename).resolve()
    package, _, rest = filename[len(PACKAGE) :].partition("/")
    tried = [root / rest for root in package_roots(package, base.resolve())]
    tried += [base / package / rest, base / rest]
    for file in tried:
        if file.is_file():
            return file.resolve()
    raise InputError(
        f"{where}: mesh {filename} not found: no ROS package {package!r} with that file above "
        f"the URDF, in ROS_PACKAGE_PATH or AMENT_PREFIX_PATH (tried {', '.join(map(str, tried))})"
    )


def resolve_spec_urdf(text: str, yaml_file: Path) -> Path:
    """A robot spec's ``urdf:`` value to a path: a data-package URI, absolute or relative."""
    if text.startswith(PYBULLET_DATA):
        import pybullet_data

        return Path(pybullet_data.getDataPath()) / text[len(PYBULLET_DATA) :]
    if text.startswith(EXAMPLE_ROBOT_DATA):
        return (
            example_robot_data_root(f"robot spec {yaml_file}: urdf {text}")
            / (text[len(EXAMPLE_ROBOT_DATA) :])
        )
    p = Path(text).expanduser()
    return p if p.is_absolute() else (yaml_file.parent / p)


def example_robot_data_root(context: str, search_path: tuple[str, ...] | None = None) -> Path:
    """``share/example-robot-data/robots``, or ``MissingDependency`` naming the extra.

    ``search_path``: the folders to look for the distribution in (default ``sys.path``).
    """
    root = _example_robot_data_share(search_path or tuple(sys.path))
    if root is None:
        raise MissingDependency(
            ERD_DISTRIBUTION,
            f"{context}; it comes with quadnav's extra: python -m pip install '{ERD_EXTRA}'",
        )
    return root / "robots"


@cache
def _example_robot_data_share(search_path: tuple[str, ...]) -> Path | None:
    for dist in metadata.distributions(name=ERD_DISTRIBUTION, path=list(search_path)):
        for file in dist.files or []:
            if str(file).endswith(ERD_PACKAGE_XML):
                return Path(str(dist.locate_file(file))).parent
    return None
