"""A small URDF reader: the link tree, joint origins/axes/limits and collision primitives.

Only what the kinematics and the collision backends need. Meshes are loaded with trimesh
and kept as convex hulls, so every backend (pybullet, fcl, trimesh) sees the same shape.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import trimesh

from quadnav.errors import InputError
from quadnav.robot.package_paths import resolve_package_uri
from quadnav.robot.transforms import make_transform

MOVABLE = ("revolute", "continuous")
# the kinematics turn joints about an axis and nothing else: a joint that slides or floats
# read as fixed would give a robot that looks right and moves wrong, so it is refused
JOINT_TYPES = (*MOVABLE, "fixed")


@dataclass(frozen=True, eq=False)
class Shape:
    """One collision primitive of a link, in the link frame."""

    kind: str  # "box" | "cylinder" | "sphere" | "mesh"
    origin: np.ndarray  # (4, 4) shape frame in the link frame
    size: tuple[float, ...] = ()  # box (x, y, z); cylinder (radius, length); sphere (radius,)
    mesh: trimesh.Trimesh | None = None  # convex hull in the shape frame, for "mesh"

    @property
    def bounding_centre(self) -> np.ndarray:
        """Centre (shape frame) of the enclosing sphere ``bounding_radius``."""
        if self.kind == "mesh" and self.mesh is not None:
            return np.asarray(self.mesh.bounds).mean(axis=0)
        return np.zeros(3)

    @property
    def bounding_radius(self) -> float:
        """Radius of a sphere about ``bounding_centre`` that encloses the shape."""
        if self.kind == "sphere":
            return self.size[0]
        if self.kind == "box":
            return 0.5 * float(np.linalg.norm(self.size))
        if self.kind == "cylinder":
            return float(np.hypot(self.size[0], 0.5 * self.size[1]))
        return float(np.max(np.linalg.norm(self.mesh.vertices - self.bounding_centre, axis=1)))


@dataclass(eq=False)
class Joint:
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray  # (4, 4) child joint frame in the parent link frame
    axis: np.ndarray  # (3,) unit axis in the joint frame
    lower: float = -np.inf
    upper: float = np.inf


@dataclass(eq=False)
class Urdf:
    path: Path
    name: str
    links: list[str]
    joints: dict[str, Joint]  # by name
    shapes: dict[str, list[Shape]]  # collision primitives by link
    masses: dict[str, float] = field(default_factory=dict)
    parent_joint: dict[str, Joint] = field(default_factory=dict)  # by child link

    @property
    def root(self) -> str:
        roots = [name for name in self.links if name not in self.parent_joint]
        return roots[0]

    def path_to(self, link: str) -> list[Joint]:
        """The joints from the root to ``link``, root first."""
        chain: list[Joint] = []
        while link in self.parent_joint:
            joint = self.parent_joint[link]
            chain.append(joint)
            link = joint.parent
        return chain[::-1]


def _floats(text: str | None, n: int, default: float, where: str) -> tuple[float, ...]:
    if text is None:
        return (default,) * n
    try:
        values = tuple(float(v) for v in text.split())
    except ValueError as exc:
        raise InputError(f"{where}: {text!r} is not {n} numbers") from exc
    if len(values) != n:
        raise InputError(f"{where}: {text!r} is not {n} numbers")
    return values


def _origin(elem: ET.Element | None, where: str) -> np.ndarray:
    if elem is None:
        return np.eye(4)
    return make_transform(
        _floats(elem.get("xyz"), 3, 0.0, where + " xyz"),
        _floats(elem.get("rpy"), 3, 0.0, where + " rpy"),
    )


def _shapes(elem: ET.Element, base: Path, where: str) -> list[Shape]:
    shape = _shape(elem, base, where)
    if shape is None:
        return []
    if shape.kind != "mesh" or shape.mesh is None:
        return [shape]
    return [Shape("mesh", shape.origin, (), hull) for hull in shape.size]  # type: ignore[arg-type]


def _shape(elem: ET.Element, base: Path, where: str) -> Shape | None:
    origin = _origin(elem.find("origin"), where)
    geom = elem.find("geometry")
    if geom is None or len(geom) == 0:
        return None
    g = geom[0]
    if g.tag == "box":
        return Shape("box", origin, _floats(g.get("size"), 3, 0.0, where + " box size"))
    if g.tag == "cylinder":
        return Shape("cylinder", origin, (float(g.get("radius", 0)), float(g.get("length", 0))))
    if g.tag == "sphere":
        r = float(g.get("radius", 0))
        return Shape("sphere", origin, (r,)) if r > 0 else None
    if g.tag == "mesh":
        filename = g.get("filename", "")
        file = resolve_package_uri(filename, base, where)
        if not file.exists():
            raise InputError(f"{where}: mesh file {file} does not exist")
        scale = np.array(_floats(g.get("scale"), 3, 1.0, where + " mesh scale"))
        loaded = trimesh.load(file, force="mesh")
        loaded.apply_scale(scale)
        # convex decompositions (V-HACD .obj files) are several pieces: hull each piece
        parts = loaded.split(only_watertight=False)
        parts = [p for p in parts if len(p.vertices) >= 4] if 1 < len(parts) <= 32 else [loaded]
        hulls = [trimesh.Trimesh(vertices=p.vertices).convex_hull for p in parts]
        return Shape("mesh", origin, tuple(hulls), hulls[0])  # unpacked by _shapes
    raise InputError(f"{where}: unknown geometry <{g.tag}>")


def read_urdf(path: str | Path) -> Urdf:
    """Parse ``path``; raise ``InputError`` naming the file if it is missing or malformed."""
    path = Path(path)
    if not path.is_file():
        raise InputError(f"urdf {path}: file does not exist")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise InputError(f"urdf {path}: does not parse as XML ({exc})") from exc
    if root.tag != "robot":
        raise InputError(f"urdf {path}: top element is <{root.tag}>, expected <robot>")
    links: list[str] = []
    shapes: dict[str, list[Shape]] = {}
    masses: dict[str, float] = {}
    for link in root.findall("link"):
        name = link.get("name")
        if not name:
            raise InputError(f"urdf {path}: a <link> has no name")
        links.append(name)
        shapes[name] = [
            s
            for c in link.findall("collision")
            for s in _shapes(c, path.parent, f"urdf {path}: link {name} collision")
        ]
        mass = link.find("inertial/mass")
        masses[name] = float(mass.get("value", 0)) if mass is not None else 0.0
    joints: dict[str, Joint] = {}
    for j in root.findall("joint"):
        name = j.get("name", "")
        where = f"urdf {path}: joint {name}"
        parent, child = j.find("parent"), j.find("child")
        if parent is None or child is None:
            raise InputError(f"{where}: needs <parent> and <child>")
        axis = np.array(
            _floats(
                j.find("axis").get("xyz") if j.find("axis") is not None else None, 3, 0.0, where
            )
        )
        if not np.any(axis):
            axis = np.array([1.0, 0.0, 0.0])
        limit = j.find("limit")
        jtype = j.get("type", "")
        if jtype not in JOINT_TYPES:
            raise InputError(
                f"{where}: type {jtype!r} is not supported: quadnav's kinematics handle "
                f"{', '.join(JOINT_TYPES)} joints only (a prismatic, planar or floating joint "
                "cannot be read as fixed)"
            )
        lower, upper = -np.inf, np.inf
        if jtype == "revolute" and limit is not None and limit.get("lower") is not None:
            lower, upper = float(limit.get("lower")), float(limit.get("upper", 0))
        joints[name] = Joint(
            name,
            jtype,
            parent.get("link", ""),
            child.get("link", ""),
            _origin(j.find("origin"), where),
            axis / np.linalg.norm(axis),
            lower,
            upper,
        )
    urdf = Urdf(path, root.get("name", path.stem), links, joints, shapes, masses)
    for joint in joints.values():
        for end in (joint.parent, joint.child):
            if end not in shapes:
                raise InputError(
                    f"urdf {path}: joint {joint.name} names link {end!r}, which is not defined"
                )
        urdf.parent_joint[joint.child] = joint
    if len([n for n in links if n not in urdf.parent_joint]) != 1:
        raise InputError(f"urdf {path}: the links do not form one tree")
    return urdf
