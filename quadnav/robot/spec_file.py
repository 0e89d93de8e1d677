"""Reading ``robots/<name>/robot.yaml`` into a RobotSpec, with every check done up front.

A spec file looks like::

    name: robosimian
    urdf: robosimian.urdf          # relative to the YAML, absolute, pybullet_data://a1/a1.urdf
                                   # or example_robot_data://go1_description/urdf/go1.urdf
    torso_link: torso
    foot_radius: 0.05
    nominal_height: 0.65
    foot_orientation: true
    limbs:                         # any order; numbers 1 FL, 2 FR, 3 BR, 4 BL
      - {number: 1, joints: [...], foot_link: limb1_foot, base_state: [0.67, 0.61], seed: [...]}
    allowed_collisions: [[link_a, link_b]]
    joint_limits: {joint_name: [lower, upper]}   # for URDF joints without limits (continuous)
    step_length: 0.175             # optional robot-scaled defaults (m) of the planner/gait configs'
    stability_target: 0.25         # nulls: dL, the step planner's margin target, the swing apex;
    step_height: 0.12              # missing ones are robosimian's scaled to the robot (spec.py)
    vertical_range: 0.25           # (and the crawl torso rotation's vertical foot range,
    support_margin: 0.05           # the crawl's support-triangle shrink, the scatter list's
    foothold_spacing: 0.1          # granularity, and the margin by which a planted limb
    limb_clearance: 0.02           # clears the terrain)

Every problem is an ``InputError`` naming the file and the key.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from quadnav.errors import InputError
from quadnav.paths import ROBOTS_DIR
from quadnav.robot.package_paths import resolve_spec_urdf
from quadnav.robot.spec import LimbSpec, RobotSpec
from quadnav.robot.urdf import MOVABLE, Urdf, read_urdf

# optional lengths (m) the planner and gait configs take when theirs are null
SCALE_KEYS = (
    "step_length",
    "stability_target",
    "step_height",
    "vertical_range",
    "support_margin",
    "foothold_spacing",
    "limb_clearance",
)


@dataclass(eq=False)
class RobotFile:
    """A validated spec plus what only the model needs (parsed URDF, seeds, limit overrides)."""

    spec: RobotSpec
    urdf: Urdf
    seeds: np.ndarray | None  # (4, n) joint guess per limb for the nominal posture
    joint_limits: dict[str, tuple[float, float]] = field(default_factory=dict)
    sole_offset: float | None = (
        None  # foot link origin height above the sole (m); None: its sphere radius
    )
    digest: str = ""  # hash of the spec and URDF text (the reach cache key)


def spec_path(spec: str | Path) -> Path:
    """A robot name (``robosimian``), a folder or a YAML path, to the YAML path."""
    p = Path(spec).expanduser()
    if p.suffix in (".yaml", ".yml"):
        return p if p.is_absolute() or p.exists() else ROBOTS_DIR / p
    if p.is_dir():
        return p / "robot.yaml"
    return ROBOTS_DIR / str(spec) / "robot.yaml"


def _need(raw: dict, key: str, file: Path):
    if key not in raw or raw[key] is None:
        raise InputError(f"robot spec {file}: key {key!r} is missing")
    return raw[key]


def _number(raw: dict, key: str, file: Path, positive: bool = True) -> float:
    value = _need(raw, key, file)
    try:
        value = float(value)
    except (TypeError, ValueError) as exc:
        raise InputError(f"robot spec {file}: {key}={value!r} is not a number") from exc
    if positive and not value > 0:
        raise InputError(f"robot spec {file}: {key}={value}: must be > 0 (metres)")
    return value


def load_robot_file(spec: str | Path) -> RobotFile:
    """Read and validate a robot spec; raise ``InputError`` naming the file and key."""
    file = spec_path(spec)
    if not file.is_file():
        raise InputError(f"robot spec {file}: file does not exist (robot={spec})")
    text = file.read_text()
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise InputError(
            f"robot spec {file}: does not parse as YAML ({' '.join(str(exc).split())})"
        ) from exc
    if not isinstance(raw, dict):
        raise InputError(f"robot spec {file}: expected a mapping of keys")
    urdf_path = resolve_spec_urdf(str(_need(raw, "urdf", file)), file)
    try:
        urdf = read_urdf(urdf_path)
    except InputError as exc:
        raise InputError(f"robot spec {file}: key 'urdf': {exc}") from exc
    torso = str(raw.get("torso_link", urdf.root))
    if torso != urdf.root:
        raise InputError(
            f"robot spec {file}: torso_link={torso!r} is not the URDF's root link {urdf.root!r}"
        )

    limbs_raw = _need(raw, "limbs", file)
    if not isinstance(limbs_raw, list) or len(limbs_raw) != 4:
        raise InputError(f"robot spec {file}: key 'limbs' must list 4 limbs")
    numbers = [limb.get("number") if isinstance(limb, dict) else None for limb in limbs_raw]
    if sorted(n for n in numbers if isinstance(n, int)) != [1, 2, 3, 4]:
        raise InputError(
            f"robot spec {file}: key 'limbs[].number'={numbers}: must be a permutation of "
            "1, 2, 3, 4 "
            "(1 front left, 2 front right, 3 back right, 4 back left)"
        )
    limbs: list[LimbSpec] = []
    seeds: list[list[float]] = []
    for limb in sorted(limbs_raw, key=lambda item: item["number"]):
        key = f"limbs[number={limb['number']}]"
        foot = str(_need(limb, "foot_link", file))
        if foot not in urdf.shapes:
            raise InputError(
                f"robot spec {file}: key {key}.foot_link={foot!r} is not a link of {urdf_path}"
            )
        movable = [j.name for j in urdf.path_to(foot) if j.type in MOVABLE]
        joints = [str(j) for j in limb.get("joints", movable)]
        for j in joints:
            if j not in urdf.joints:
                raise InputError(
                    f"robot spec {file}: key {key}.joints: {j!r} is not a joint of {urdf_path}"
                )
        if joints != movable:
            raise InputError(
                f"robot spec {file}: key {key}.joints={joints}: must be the movable joints from "
                f"{torso} to {foot}, in order: {movable}"
            )
        base = limb.get("base_state")
        if not (isinstance(base, list | tuple) and len(base) == 2):
            raise InputError(
                f"robot spec {file}: key {key}.base_state={base!r}: must be [x, y] (metres)"
            )
        limbs.append(
            LimbSpec(int(limb["number"]), tuple(joints), foot, (float(base[0]), float(base[1])))
        )
        seed = limb.get("seed", [0.0] * len(joints))
        if len(seed) != len(joints):
            raise InputError(
                f"robot spec {file}: key {key}.seed has {len(seed)} values for {len(joints)} joints"
            )
        seeds.append([float(v) for v in seed])
    if len({len(limb.joints) for limb in limbs}) != 1:
        raise InputError(
            f"robot spec {file}: key 'limbs': every limb must have the same number of joints"
        )

    allowed = []
    for pair in raw.get("allowed_collisions", []) or []:
        if not (
            isinstance(pair, list | tuple)
            and len(pair) == 2
            and all(p in urdf.shapes for p in pair)
        ):
            raise InputError(
                f"robot spec {file}: key allowed_collisions: {pair!r} is not a pair of URDF links"
            )
        allowed.append((str(pair[0]), str(pair[1])))
    limits = {}
    for name, bounds in (raw.get("joint_limits", {}) or {}).items():
        if name not in urdf.joints or len(bounds) != 2 or not float(bounds[0]) < float(bounds[1]):
            raise InputError(
                f"robot spec {file}: key joint_limits.{name}={bounds!r}: needs a URDF joint "
                "and lower < upper"
            )
        limits[str(name)] = (float(bounds[0]), float(bounds[1]))
    step_order = tuple(int(v) for v in raw.get("step_order", (3, 2, 4, 1)))
    if sorted(step_order) != [1, 2, 3, 4]:
        raise InputError(
            f"robot spec {file}: key step_order={list(step_order)}: must be a permutation of 1..4"
        )
    sole = raw.get("sole_offset")
    spec = RobotSpec(
        name=str(raw.get("name", file.parent.name)),
        urdf=urdf_path,
        limbs=tuple(limbs),
        foot_radius=_number(raw, "foot_radius", file),
        nominal_height=_number(raw, "nominal_height", file),
        step_order=step_order,
        foot_orientation=bool(raw.get("foot_orientation", False)),
        allowed_collisions=tuple(allowed),
        torso_link=torso,
        source=file,
        # robot-scaled planner and gait defaults; missing: scaled from robosimian's (spec.py)
        **{k: _number(raw, k, file) for k in SCALE_KEYS if raw.get(k) is not None},
    )
    digest = hashlib.sha1(text.encode() + urdf_path.read_bytes()).hexdigest()[:16]
    return RobotFile(
        spec, urdf, np.array(seeds), limits, None if sole is None else float(sole), digest
    )
