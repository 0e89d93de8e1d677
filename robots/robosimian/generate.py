"""Write robosimian.urdf and robot.yaml from the proportions in README.md.

Run ``python robots/robosimian/generate.py`` after changing a number here; both files are
committed, so nothing runs this at load time.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent

# --- the report author's RoboSimian numbers (SUNLAMP src/utils/project_constants.py) ---
TORSO = (0.94, 0.41, 0.25)  # length, width (given); height (chosen)
SHOULDER = (0.293, 0.206, -0.209)  # shoulder yaw axis from the torso centre
BASE_STATE = (0.67, 0.61)  # nominal feet from the torso centre
NOMINAL_HEIGHT = 0.65
FOOT_RADIUS = 0.05
FOOT_HEIGHT = 0.138  # wrist centre to sole
LIMB_LENGTH = 0.775  # shoulder-pitch axis to wrist centre, fully stretched (two equal segments)

# --- chosen (see README.md) ---
COXA = 0.15  # shoulder yaw axis to shoulder pitch axis
L1 = L2 = LIMB_LENGTH / 2
LIMBS = {1: (1, 1), 2: (1, -1), 3: (-1, -1), 4: (-1, 1)}  # number: (sign x, sign y)
# name, axis, lower, upper
JOINTS = [
    ("shoulder_yaw", "0 0 1", -1.0, 1.0),
    ("shoulder_pitch", "0 1 0", -1.4, 1.4),
    ("upper_roll", "1 0 0", -1.5, 1.5),
    ("elbow", "0 1 0", 0.0, 2.6),
    ("lower_roll", "1 0 0", -1.5, 1.5),
    ("wrist_pitch", "0 1 0", -1.8, 1.8),
    ("wrist_yaw", "0 0 1", -1.5, 1.5),
]
EFFORT, VELOCITY = 300.0, 2.0  # N m, rad/s: a geared actuator of a 120 kg robot


def inertia_box(m, x, y, z):
    return (m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12)


def inertia_cyl(m, r, h):  # axis along z
    side = m * (3 * r * r + h * h) / 12
    return (side, side, m * r * r / 2)


def inertia_sphere(m, r):
    v = 2 * m * r * r / 5
    return (v, v, v)


def fmt(values) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def link(name, mass, inertia, shapes=(), inertial_xyz=(0, 0, 0)) -> str:
    """A link with the same primitives as visual and collision geometry."""
    geoms = []
    for geom, xyz, rpy in shapes:
        for tag in ("visual", "collision"):
            geoms.append(
                f'    <{tag}>\n      <origin xyz="{fmt(xyz)}" rpy="{fmt(rpy)}"/>\n'
                f"      <geometry>{geom}</geometry>\n    </{tag}>"
            )
    ixx, iyy, izz = inertia
    body = "\n".join(geoms)
    return (
        f'  <link name="{name}">\n    <inertial>\n      <origin xyz="{fmt(inertial_xyz)}"/>\n'
        f'      <mass value="{mass:g}"/>\n'
        f'      <inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0"'
        f' izz="{izz:.6g}"/>\n'
        f"    </inertial>\n{body}\n  </link>"
    )


def joint(
    name, kind, parent, child, xyz=(0, 0, 0), rpy=(0, 0, 0), axis=None, lower=None, upper=None
) -> str:
    text = f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n'
    text += f'    <child link="{child}"/>\n'
    text += f'    <origin xyz="{fmt(xyz)}" rpy="{fmt(rpy)}"/>\n'
    if axis is not None:
        text += f'    <axis xyz="{axis}"/>\n'
        text += f'    <limit lower="{lower:g}" upper="{upper:g}"'
        text += f' effort="{EFFORT:g}" velocity="{VELOCITY:g}"/>\n'
        text += '    <dynamics damping="1.0" friction="0.1"/>\n'
    return text + "  </joint>"


def nominal_angles() -> list[float]:
    """Joint angles that put the feet at the base state, flat, with the torso at nominal height."""
    horizontal = math.hypot(BASE_STATE[0] - SHOULDER[0], BASE_STATE[1] - SHOULDER[1]) - COXA
    drop = NOMINAL_HEIGHT + SHOULDER[2] - FOOT_HEIGHT
    d = math.hypot(horizontal, drop)
    phi = math.atan2(drop, horizontal)  # pitch (down) of the pitch-axis-to-wrist line
    alpha = math.acos((L1 * L1 + d * d - L2 * L2) / (2 * L1 * d))
    q2 = phi - alpha  # elbow up: the upper arm rises above the line
    q4 = math.pi - math.acos((L1 * L1 + L2 * L2 - d * d) / (2 * L1 * L2))
    q6 = math.pi / 2 - q2 - q4  # the foot segment points straight down
    return [0.0, q2, 0.0, q4, 0.0, q6, 0.0]


def ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rpy_of(r):
    return (math.atan2(r[2, 1], r[2, 2]), math.asin(-r[2, 0]), math.atan2(r[1, 0], r[0, 0]))


def urdf() -> str:
    parts = ['<?xml version="1.0"?>', '<robot name="robosimian">']
    lx, ly, lz = TORSO
    shapes = [(f'<box size="{fmt(TORSO)}"/>', (0, 0, 0), (0, 0, 0))]
    mount_len = -SHOULDER[2] - lz / 2  # yaw actuator from the torso's underside to the shoulder
    for sx, sy in LIMBS.values():
        xyz = (sx * SHOULDER[0], sy * SHOULDER[1], -lz / 2 - mount_len / 2 + 0.01)
        shapes.append(
            (f'<cylinder radius="0.06" length="{mount_len + 0.02:.4g}"/>', xyz, (0, 0, 0))
        )
    parts.append(link("torso", 60.0, inertia_box(60.0, *TORSO), shapes))
    half = math.pi / 2
    rest = nominal_angles()
    for number, (sx, sy) in LIMBS.items():
        p = f"limb{number}_"
        psi = math.atan2(sy * (BASE_STATE[1] - SHOULDER[1]), sx * (BASE_STATE[0] - SHOULDER[0]))
        seg1, seg2 = L1 - 0.1, L2 - 0.1  # cylinders stop 5 cm short of each joint axis
        # link name, mass, inertia, shapes, inertial origin
        links = [
            (
                "coxa",
                3.0,
                inertia_box(3.0, COXA, 0.09, 0.09),
                [('<box size="0.15 0.09 0.09"/>', (COXA / 2, 0, 0), (0, 0, 0))],
                (COXA / 2, 0, 0),
            ),
            ("hip", 0.5, inertia_sphere(0.5, 0.04), [], (0, 0, 0)),
            (
                "thigh",
                5.0,
                inertia_cyl(5.0, 0.045, seg1),
                [(f'<cylinder radius="0.045" length="{seg1:.4g}"/>', (L1 / 2, 0, 0), (0, half, 0))],
                (L1 / 2, 0, 0),
            ),
            ("knee", 0.5, inertia_sphere(0.5, 0.04), [], (0, 0, 0)),
            (
                "shin",
                4.0,
                inertia_cyl(4.0, 0.04, seg2),
                [(f'<cylinder radius="0.04" length="{seg2:.4g}"/>', (L2 / 2, 0, 0), (0, half, 0))],
                (L2 / 2, 0, 0),
            ),
            ("wrist", 0.5, inertia_sphere(0.5, 0.03), [], (0, 0, 0)),
        ]
        ankle_len = FOOT_HEIGHT - FOOT_RADIUS
        links.append(
            (
                "ankle",
                1.5,
                inertia_cyl(1.5, 0.035, ankle_len),
                [
                    (
                        f'<cylinder radius="0.035" length="{ankle_len:.4g}"/>',
                        (ankle_len / 2, 0, 0),
                        (0, half, 0),
                    )
                ],
                (ankle_len / 2, 0, 0),
            )
        )
        origins = [
            ((sx * SHOULDER[0], sy * SHOULDER[1], SHOULDER[2]), (0, 0, psi)),
            ((COXA, 0, 0), (0, 0, 0)),
            ((0, 0, 0), (0, 0, 0)),
            ((L1, 0, 0), (0, 0, 0)),
            ((0, 0, 0), (0, 0, 0)),
            ((L2, 0, 0), (0, 0, 0)),
            ((0, 0, 0), (0, 0, 0)),
        ]
        parent = "torso"
        for (jname, axis, lo, hi), (xyz, rpy), (lname, mass, inertia, shp, com) in zip(
            JOINTS, origins, links, strict=True
        ):
            parts.append(link(p + lname, mass, inertia, shp, com))
            parts.append(joint(p + jname, "revolute", parent, p + lname, xyz, rpy, axis, lo, hi))
            parent = p + lname
        # the foot frame is the torso's orientation in the nominal posture (rolls and yaws zero)
        r_ankle = rz(psi) @ ry(rest[1] + rest[3] + rest[5])
        parts.append(
            link(
                p + "foot",
                0.5,
                inertia_sphere(0.5, FOOT_RADIUS),
                [(f'<sphere radius="{FOOT_RADIUS:g}"/>', (0, 0, 0), (0, 0, 0))],
            )
        )
        parts.append(
            joint(
                p + "foot_fixed", "fixed", parent, p + "foot", (ankle_len, 0, 0), rpy_of(r_ankle.T)
            )
        )
    parts.append("</robot>")
    return "\n".join(parts) + "\n"


def robot_yaml() -> str:
    rest = nominal_angles()
    lines = [
        "# RoboSimian-like robot: written by generate.py (edit that, not this); see README.md",
        "name: robosimian",
        "urdf: robosimian.urdf          # relative to this file",
        "torso_link: torso",
        f"foot_radius: {FOOT_RADIUS:g}   # end-effector radius (m): cost window, foot sphere",
        f"nominal_height: {NOMINAL_HEIGHT:g}   # torso centre above the ground, base state (m)",
        "foot_orientation: true         # 7-DOF limbs: foot position and orientation commanded",
        "step_order: [3, 2, 4, 1]       # back right, front right, back left, front left",
        "# robot-scaled defaults of the planner/gait configs' nulls: the report's numbers",
        "step_length: 0.175             # step planner dL (m)",
        "stability_target: 0.25         # step planner: margins above this cost nothing (m)",
        "step_height: 0.12              # crawl swing apex above the chord (m)",
        "vertical_range: 0.25           # crawl torso rotation: a foot's vertical range (m)",
        "support_margin: 0.05           # crawl: the support triangle is shrunk by this (m)",
        "limbs:",
    ]
    for number, (sx, sy) in LIMBS.items():
        p = f"limb{number}_"
        lines += [
            f"  - number: {number}",
            f"    joints: [{', '.join(p + j[0] for j in JOINTS)}]",
            f"    foot_link: {p}foot",
            f"    base_state: [{sx * BASE_STATE[0]:g}, {sy * BASE_STATE[1]:g}]",
            f"    seed: [{', '.join(f'{v:.4f}' for v in rest)}]   # nominal posture guess",
        ]
    lines.append("allowed_collisions: []")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    (HERE / "robosimian.urdf").write_text(urdf())
    (HERE / "robot.yaml").write_text(robot_yaml())
    print("nominal angles", [round(v, 4) for v in nominal_angles()])
