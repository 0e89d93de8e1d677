"""Synthetic run states for the trace and figure writers.

The maps, plans and motion are real quadnav value objects built from known numbers (a
ramp rising 0.1 m per metre in x, a straight path, a crawl of a few ticks). The robot is a
small stand-in for quadnav's own RobotModel (link_names, joint_names, link_poses, spec):
four feet hung below the torso at the base-state offsets.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from quadnav.gait.base import Motion
from quadnav.maps.grid_map import GridMap
from quadnav.maps.scatter import build_scatter
from quadnav.maps.terrain import TerrainMaps
from quadnav.planning.body.base import BodyPath
from quadnav.planning.steps.base import FootstepPlan
from quadnav.robot.spec import LimbSpec, RobotSpec
from quadnav.world.world import World

try:  # the runner's own state, once every stage module it imports exists
    from quadnav.pipeline import RunState
except ImportError:  # pragma: no cover - while the stages are being written

    @dataclass
    class RunState:  # same fields as quadnav.pipeline.RunState
        world: Any = None
        robot: Any = None
        maps: Any = None
        body_path: Any = None
        footsteps: Any = None
        motion: Any = None
        sim: dict = field(default_factory=dict)


BASE_STATE = ((0.3, 0.2), (0.3, -0.2), (-0.3, -0.2), (-0.3, 0.2))  # limbs 1 FL, 2 FR, 3 BR, 4 BL
NOMINAL_HEIGHT = 0.4
SLOPE = 0.1  # ramp: z = SLOPE * x


class StandInRobot:
    """Implements the part of RobotModel the writers use: feet below the torso, 3 joints per leg."""

    def __init__(self) -> None:
        limbs = tuple(
            LimbSpec(n, tuple(f"l{n}_j{j}" for j in range(3)), f"foot{n}", BASE_STATE[n - 1])
            for n in range(1, 5)
        )
        self.spec = RobotSpec(
            "standin", Path("standin.urdf"), limbs, 0.03, NOMINAL_HEIGHT, torso_link="torso"
        )
        self.joint_names = tuple(j for limb in limbs for j in limb.joints)
        self.link_names = ("torso", *self.spec.foot_links)
        self.closed = False

    def link_poses(self, torso, q) -> np.ndarray:
        torso = np.asarray(torso, float)
        rot = Rotation.from_quat(torso[3:7])
        offsets = np.column_stack([np.asarray(BASE_STATE), np.full(4, -NOMINAL_HEIGHT)])
        feet = torso[:3] + rot.apply(offsets)
        return np.vstack([torso, np.hstack([feet, np.tile(torso[3:7], (4, 1))])])

    def close(self) -> None:
        self.closed = True


def ramp_world() -> World:
    ground = trimesh.creation.box(extents=(3.0, 2.0, 0.1))
    ground.apply_translation((1.0, 0.0, -0.05))
    block = trimesh.creation.box(extents=(0.2, 0.2, 0.2))
    block.apply_translation((1.0, 0.7, 0.1))
    return World(
        "ramp", [ground], (-0.5, -1.0, 2.5, 1.0), (0.0, 0.0, 0.0), (2.0, 0.0, 0.0), {"block": block}
    )


def ramp_maps(resolution: float = 0.05) -> TerrainMaps:
    height = GridMap.from_region((-0.5, -1.0, 2.5, 1.0), resolution, name="height")
    x, _ = height.mesh_xy()
    height = height.with_data(SLOPE * x)
    gradient = height.with_data(
        np.stack([np.full_like(x, SLOPE), np.zeros_like(x)], axis=-1),
        name="gradient",
        layers=("x", "y"),
    )
    cost_data = np.zeros_like(x)
    cost_data[30:, 50:] = 1.0  # an expensive corner
    cost_data[0, 0] = np.nan  # unknown cell
    cost = height.with_data(cost_data, name="cost")
    return TerrainMaps(height, gradient, cost, build_scatter(height, cost, 0.1, 0.9))


def straight_path(n: int = 11) -> BodyPath:
    xs = np.linspace(0.0, 2.0, n)
    return BodyPath(
        np.column_stack([xs, np.zeros(n), np.zeros(n)]), cost=2.0, expansions=n, search_s=0.01
    )


def crawl_plan(n_steps: int = 8, dl: float = 0.175) -> FootstepPlan:
    initial = np.array([[x, y, SLOPE * x] for x, y in BASE_STATE])
    order = [3, 2, 4, 1]
    legs = np.array([order[i % 4] for i in range(n_steps)])
    stances, cur = [], initial.copy()
    for leg in legs:
        cur = cur.copy()
        cur[leg - 1, 0] += dl
        cur[leg - 1, 2] = SLOPE * cur[leg - 1, 0]
        stances.append(cur)
    indices = np.zeros((n_steps + 1, 4), dtype=int)
    return FootstepPlan(
        initial, legs, np.array(stances), indices, cost=1.0, expansions=40, search_s=0.02
    )


def crawl_motion(n_ticks: int = 12, dt: float = 0.05) -> Motion:
    t = dt * np.arange(n_ticks)
    xs = 0.02 * np.arange(n_ticks)
    yaw = 0.05 * np.arange(n_ticks)
    quat = Rotation.from_euler("z", yaw[:, None]).as_quat()
    torso = np.column_stack([xs, np.zeros(n_ticks), SLOPE * xs + NOMINAL_HEIGHT, quat])
    feet = np.repeat(np.array([[x, y, SLOPE * x] for x, y in BASE_STATE])[None], n_ticks, axis=0)
    swing = (np.arange(n_ticks) // 3) % 4  # which leg swings, changes every 3 ticks
    stance = np.ones((n_ticks, 4), dtype=bool)
    stance[np.arange(n_ticks), swing] = False
    feet[np.arange(n_ticks), swing, 2] += 0.05 * np.sin(np.pi * (np.arange(n_ticks) % 3) / 2)
    ik_ok = np.ones(n_ticks, dtype=bool)
    ik_ok[5] = False
    self_col = np.zeros(n_ticks, dtype=bool)
    self_col[7:9] = True
    margin = 0.08 - 0.005 * np.arange(n_ticks)
    return Motion(
        dt=dt,
        torso=torso,
        joints=np.outer(np.sin(t), np.ones(12)),
        feet=feet,
        stance=stance,
        ik_ok=ik_ok,
        self_collision=self_col,
        env_collision=np.zeros(n_ticks, dtype=bool),
        stability_margin=margin,
        step_index=np.arange(n_ticks) // 3,
    )


def make_state(*parts: str, n_ticks: int = 12) -> RunState:
    """A RunState with ``parts`` (world, robot, maps, body, steps, motion); all by default."""
    parts = parts or ("world", "robot", "maps", "body", "steps", "motion")
    state = RunState()
    if "world" in parts:
        state.world = ramp_world()
    if "robot" in parts:
        state.robot = StandInRobot()
    if "maps" in parts:
        state.maps = ramp_maps()
    if "body" in parts:
        state.body_path = straight_path()
    if "steps" in parts:
        state.footsteps = crawl_plan()
    if "motion" in parts:
        state.motion = crawl_motion(n_ticks)
    return state
