"""The MCAP trace of one run (``trace.mcap``): opens in Foxglove with a 3D view and plots.

``write_trace(path, cfg, state)`` receives the run's config and its ``RunState`` (any
field may be None when the run failed part-way) and writes whatever exists:

- at t = 0: the terrain meshes, the height and cost maps (``foxglove.Grid``), the body
  path, one entity per footstep, start and goal arrows, and frame-locked link shapes;
- per motion tick: ``/tf`` (world -> base_link -> every link, from forward kinematics),
  ``/joint_states``, the commanded feet and ``/metrics``.

Stamps are motion time from a fixed base (0 + t), never wall time, so the same run gives
the same file. The composed config is attached. The file is written to a temporary name
and renamed when finished, in a ``finally``, so a trace is always a complete, readable
MCAP file, whatever failed while it was written. Topic names and frames are in
``quadnav.io.trace_topics``.
"""

from __future__ import annotations

import base64
import json
import logging
import os
from pathlib import Path
from typing import Any

import numpy as np
from mcap.writer import Writer
from omegaconf import DictConfig, OmegaConf
from scipy.spatial.transform import Rotation

from quadnav.io import trace_topics as T
from quadnav.io.foxglove_schemas import schema_bytes

log = logging.getLogger(__name__)

NS = 1_000_000_000
IDENTITY_Q = (0.0, 0.0, 0.0, 1.0)


# ---- small message builders ---------------------------------------------------------------------


def stamp(t: float) -> dict[str, int]:
    """Foxglove time of motion time ``t`` (seconds from the trace's fixed base 0)."""
    ns = to_ns(t)
    return {"sec": ns // NS, "nsec": ns % NS}


def to_ns(t: float) -> int:
    return max(int(round(float(t) * NS)), 0)


def vec3(p) -> dict[str, float]:
    return {"x": float(p[0]), "y": float(p[1]), "z": float(p[2])}


def quat(q) -> dict[str, float]:
    return {"x": float(q[0]), "y": float(q[1]), "z": float(q[2]), "w": float(q[3])}


def rgba(c) -> dict[str, float]:
    return {"r": float(c[0]), "g": float(c[1]), "b": float(c[2]), "a": float(c[3])}


def pose(p, q=IDENTITY_Q) -> dict[str, Any]:
    return {"position": vec3(p), "orientation": quat(q)}


def entity(
    eid: str, t: float = 0.0, frame: str = T.WORLD_FRAME, frame_locked: bool = False, **prims
) -> dict:
    return {
        "timestamp": stamp(t),
        "frame_id": frame,
        "id": eid,
        "lifetime": {"sec": 0, "nsec": 0},  # 0: stays until replaced
        "frame_locked": frame_locked,
        "metadata": prims.pop("metadata", []),
        **prims,
    }


def yaw_quat(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, float(np.sin(yaw / 2)), float(np.cos(yaw / 2)))


def relative_poses(parent: np.ndarray, children: np.ndarray) -> np.ndarray:
    """``(n, 7)`` poses of ``children`` (n, 7) in the frame of ``parent`` (7,)."""
    r_parent = Rotation.from_quat(parent[3:7])
    inv = r_parent.inv()
    pos = inv.apply(children[:, :3] - parent[:3])
    rot = (inv * Rotation.from_quat(children[:, 3:7])).as_quat()
    return np.hstack([pos, rot])


def grid_message(grid, field: str, t: float = 0.0) -> dict[str, Any]:
    """A ``foxglove.Grid`` of a 2-D GridMap as one FLOAT32 field (NaN where unknown)."""
    data = np.asarray(grid.data, dtype=np.float32)
    if data.ndim != 2:
        raise ValueError(f"grid {grid.name!r} has layers {grid.layers}; pass one layer")
    data = np.where(np.isfinite(data), data, np.float32(np.nan)).astype("<f4")
    ny, nx = data.shape
    half = 0.5 * grid.resolution  # GridMap's origin is a cell centre; Foxglove's pose is the corner
    return {
        "timestamp": stamp(t),
        "frame_id": T.WORLD_FRAME,
        "pose": pose((grid.origin[0] - half, grid.origin[1] - half, 0.0)),
        "column_count": nx,
        "cell_size": {"x": grid.resolution, "y": grid.resolution},
        "row_stride": 4 * nx,
        "cell_stride": 4,
        "fields": [{"name": field, "offset": 0, "type": 7}],  # 7 = FLOAT32
        "data": base64.b64encode(data.tobytes()).decode(),
    }


# ---- the writer ---------------------------------------------------------------------------------


class TraceWriter:
    """Registers each topic on first use, so a partial run has channels only for what it made."""

    def __init__(self, stream) -> None:
        self._writer = Writer(stream)
        self._writer.start(profile=T.PROFILE, library="quadnav")
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._seq: dict[str, int] = {}
        self.counts: dict[str, int] = {}

    def _channel(self, topic: str, schema_name: str) -> int:
        if topic not in self._channels:
            if schema_name not in self._schemas:
                data = (
                    T.metrics_schema_bytes()
                    if schema_name == T.METRICS[1]
                    else schema_bytes(schema_name)
                )
                self._schemas[schema_name] = self._writer.register_schema(
                    schema_name, "jsonschema", data
                )
            self._channels[topic] = self._writer.register_channel(
                topic, "json", self._schemas[schema_name]
            )
        return self._channels[topic]

    def write(self, topic: tuple[str, str], t: float, message: dict[str, Any]) -> None:
        name, schema = topic
        channel = self._channel(name, schema)
        seq = self._seq.get(name, 0)
        ns = to_ns(t)
        self._writer.add_message(
            channel, ns, json.dumps(message, separators=(",", ":")).encode(), ns, seq
        )
        self._seq[name] = seq + 1
        self.counts[name] = self.counts.get(name, 0) + 1

    def attach(self, name: str, media_type: str, data: bytes) -> None:
        self._writer.add_attachment(0, 0, name, media_type, data)

    def metadata(self, name: str, data: dict[str, str]) -> None:
        self._writer.add_metadata(name, {k: str(v) for k, v in data.items()})

    def finish(self) -> None:
        self._writer.finish()


def write_trace(path: str | Path, cfg: DictConfig | None, state) -> Path:
    """Write ``state`` (a pipeline ``RunState``, fields possibly None) as an MCAP file at ``path``.

    Returns the path. A part that fails (say forward kinematics at tick 40) is logged and
    left out, the file is still finished, renamed into place and valid, and then
    ``TraceIncomplete`` names what is missing (the runner records it in the row).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    problems: list[str] = []
    try:
        with open(tmp, "wb") as stream:
            trace = TraceWriter(stream)
            try:
                problems = _write_parts(trace, state, cfg)
            finally:
                # finished whatever happened: a run that fails part-way leaves a readable trace
                trace.finish()
    finally:
        if tmp.exists():
            os.replace(tmp, path)
    if problems:
        raise TraceIncomplete(f"{path.name} written without: " + "; ".join(problems))
    return path


def _write_parts(trace: TraceWriter, state, cfg) -> list[str]:
    """Write each part; one that fails is left out (the rest is still worth having) and named."""
    problems = []
    for part in _PARTS:  # defined at the end of the module, once every part exists
        name = part.__name__.removeprefix("_write_")
        try:
            part(trace, state, cfg)
        except Exception as exc:
            log.warning("trace: %s left out: %s: %s", name, type(exc).__name__, exc)
            problems.append(f"{name}: {type(exc).__name__}: {exc}")
    if problems:
        trace.metadata("quadnav.errors", {str(i): p for i, p in enumerate(problems)})
    return problems


class TraceIncomplete(RuntimeError):
    """The trace was finished and is readable, but some parts could not be written."""


def _write_header(trace: TraceWriter, state, cfg: DictConfig | None) -> None:
    if cfg is not None:
        trace.attach(T.CONFIG_ATTACHMENT, T.CONFIG_MEDIA_TYPE, config_yaml(cfg).encode())
    world = getattr(state, "world", None)
    motion = getattr(state, "motion", None)
    trace.metadata(
        "quadnav",
        {
            "world": getattr(world, "name", ""),
            "frames": "z-up, metres, quaternions xyzw",
            "time_base": "0 = start of motion (motion time, not wall time)",
            "ticks": motion.n_ticks if motion is not None else 0,
            "dt": motion.dt if motion is not None else "",
        },
    )


def config_yaml(cfg: DictConfig) -> str:
    """The composed config as YAML (without Hydra's own node), resolved where it can be."""
    job = (
        OmegaConf.masked_copy(cfg, [k for k in cfg if k != "hydra"])
        if isinstance(cfg, DictConfig)
        else cfg
    )
    try:
        return OmegaConf.to_yaml(job, resolve=True)
    except Exception:  # an interpolation only Hydra's runtime can resolve
        return OmegaConf.to_yaml(job, resolve=False)


def _write_maps(trace: TraceWriter, state, cfg=None) -> None:
    maps = getattr(state, "maps", None)
    if maps is None:
        return
    trace.write(T.HEIGHT_MAP, 0.0, grid_message(maps.height, "elevation"))
    trace.write(T.COST_MAP, 0.0, grid_message(maps.cost, "cost"))


def _mesh_model(mesh, eid: str, color) -> dict:
    stl = mesh.export(file_type="stl")  # binary STL: compact, and Foxglove reads model/stl
    model = {
        "pose": pose((0.0, 0.0, 0.0)),
        "scale": vec3((1.0, 1.0, 1.0)),
        "color": rgba(color),
        "override_color": True,
        "url": "",
        "media_type": "model/stl",
        "data": base64.b64encode(stl).decode(),
    }
    return entity(eid, models=[model])


def _ground_z(state, xy: np.ndarray) -> np.ndarray:
    maps = getattr(state, "maps", None)
    if maps is None:
        return np.zeros(len(xy))
    z = maps.height.value_at(xy[:, 0], xy[:, 1], outside=0.0)
    return np.nan_to_num(z, nan=0.0)


def _write_world(trace: TraceWriter, state, cfg=None) -> None:
    world = getattr(state, "world", None)
    if world is None:
        return
    entities = [
        _mesh_model(m, f"terrain/{i}", T.TERRAIN_COLOR) for i, m in enumerate(world.terrain)
    ]
    entities += [
        _mesh_model(m, f"obstacle/{name}", T.OBSTACLE_COLOR) for name, m in world.obstacles.items()
    ]
    trace.write(T.TERRAIN, 0.0, {"deletions": [], "entities": entities})
    poses = np.array([world.start, world.goal], dtype=float)
    z = _ground_z(state, poses[:, :2]) + 0.3
    arrows = []
    for (x, y, yaw), zz, name, c in zip(
        poses, z, ("start", "goal"), ((0, 0.6, 1, 1), (1, 0.2, 0.2, 1)), strict=False
    ):
        arrow = {
            "pose": pose((x, y, zz), yaw_quat(yaw)),
            "shaft_length": 0.3,
            "shaft_diameter": 0.04,
            "head_length": 0.1,
            "head_diameter": 0.1,
            "color": rgba(c),
        }
        arrows.append(entity(name, arrows=[arrow]))
    trace.write(T.START_GOAL, 0.0, {"deletions": [], "entities": arrows})


def _write_plan(trace: TraceWriter, state, cfg=None) -> None:
    path = getattr(state, "body_path", None)
    if path is not None and len(path.poses):
        poses = np.asarray(path.poses, dtype=float)
        z = _ground_z(state, poses[:, :2]) + 0.05
        line = {
            "type": 0,  # LINE_STRIP
            "pose": pose((0.0, 0.0, 0.0)),
            "thickness": 0.03,
            "scale_invariant": False,
            "points": [vec3((x, y, zz)) for (x, y, _), zz in zip(poses, z, strict=False)],
            "color": rgba(T.PATH_COLOR),
            "colors": [],
            "indices": [],
        }
        trace.write(
            T.BODY_PATH, 0.0, {"deletions": [], "entities": [entity("body_path", lines=[line])]}
        )
    steps = getattr(state, "footsteps", None)
    if steps is None:
        return
    robot = getattr(state, "robot", None)
    radius = float(getattr(getattr(robot, "spec", None), "foot_radius", 0.03) or 0.03)
    entities = [
        _foothold(f"initial/{limb}", p, limb, radius, "initial")
        for limb, p in enumerate(np.asarray(steps.initial), 1)
    ]
    for i, (leg, target) in enumerate(
        zip(np.asarray(steps.legs), np.asarray(steps.targets), strict=False)
    ):
        entities.append(_foothold(f"step/{i}", target, int(leg), radius, f"step {i}"))
    trace.write(T.FOOTSTEPS, 0.0, {"deletions": [], "entities": entities})


def _foothold(eid: str, p, limb: int, radius: float, label: str) -> dict:
    d = 2 * radius
    sphere = {"pose": pose(p), "size": vec3((d, d, d)), "color": rgba(T.LEG_COLORS[limb - 1])}
    meta = [{"key": "limb", "value": str(limb)}, {"key": "label", "value": label}]
    return entity(eid, spheres=[sphere], metadata=meta)


def _write_robot_shapes(trace: TraceWriter, state, cfg=None) -> None:
    """One frame-locked entity per link: they move with /tf, so the robot walks in the 3D panel.

    The shapes are the URDF's collision primitives (``RobotModel.link_shapes()``) where the
    model has them, else a box for the torso and a sphere per other link.
    """
    robot = getattr(state, "robot", None)
    if robot is None:
        return
    spec = getattr(robot, "spec", None)
    foot_links = set(getattr(spec, "foot_links", ()))
    radius = float(getattr(spec, "foot_radius", 0.03) or 0.03)
    shapes = (
        robot.link_shapes() if hasattr(robot, "link_shapes") else [[] for _ in robot.link_names]
    )
    entities = []
    for i, (link, link_shapes) in enumerate(zip(robot.link_names, shapes, strict=True)):
        frame = T.BASE_FRAME if i == 0 else link
        prims = _shape_primitives(link_shapes)
        if not any(prims.values()):
            if i == 0:
                prims["cubes"] = [_cube(_torso_size(spec))]
            else:
                d = 2 * radius if link in foot_links else 0.06
                sphere = {
                    "pose": pose((0, 0, 0)),
                    "size": vec3((d, d, d)),
                    "color": rgba(T.LINK_COLOR),
                }
                prims["spheres"] = [sphere]
        entities.append(entity(f"link/{link}", frame=frame, frame_locked=True, **prims))
    trace.write(T.ROBOT, 0.0, {"deletions": [], "entities": entities})


def _shape_primitives(shapes) -> dict[str, list]:
    """Foxglove primitives of a link's collision shapes (box, cylinder, sphere, convex mesh)."""
    prims: dict[str, list] = {"cubes": [], "cylinders": [], "spheres": [], "models": []}
    for shape in shapes:
        origin = np.asarray(shape.origin, dtype=float)
        p = pose(origin[:3, 3], Rotation.from_matrix(origin[:3, :3]).as_quat())
        color = rgba(T.LINK_COLOR)
        if shape.kind == "box":
            prims["cubes"].append({"pose": p, "size": vec3(shape.size), "color": color})
        elif shape.kind == "sphere":
            d = 2 * shape.size[0]
            prims["spheres"].append({"pose": p, "size": vec3((d, d, d)), "color": color})
        elif shape.kind == "cylinder":  # URDF and Foxglove cylinders both run along z
            r, length = shape.size[:2]
            size = vec3((2 * r, 2 * r, length))
            prims["cylinders"].append(
                {"pose": p, "size": size, "bottom_scale": 1.0, "top_scale": 1.0, "color": color}
            )
        elif shape.kind == "mesh" and shape.mesh is not None:
            model = _mesh_model(shape.mesh, "", T.LINK_COLOR)["models"][0]
            prims["models"].append({**model, "pose": p})
    return prims


def _cube(size) -> dict:
    return {"pose": pose((0, 0, 0)), "size": vec3(size), "color": rgba(T.LINK_COLOR)}


def _torso_size(spec) -> tuple[float, float, float]:
    """A box inside the base-state feet (the URDF's own shapes are the robot helper's)."""
    try:
        bs = np.asarray(spec.base_state, dtype=float)
        return (0.7 * float(np.ptp(bs[:, 0])), 0.5 * float(np.ptp(bs[:, 1])), 0.12)
    except Exception:
        return (0.4, 0.25, 0.12)


def _write_motion(trace: TraceWriter, state, cfg=None) -> None:
    motion = getattr(state, "motion", None)
    if motion is None or motion.n_ticks == 0:
        return
    robot = getattr(state, "robot", None)
    joint_names = tuple(motion.joint_names) or tuple(getattr(robot, "joint_names", ()))
    if not joint_names:
        joint_names = tuple(f"joint_{j}" for j in range(motion.joints.shape[1]))
    links = tuple(getattr(robot, "link_names", ())) if robot is not None else ()
    times = motion.times
    for k in range(motion.n_ticks):
        t = float(times[k])
        torso = np.asarray(motion.torso[k], dtype=float)
        q = np.asarray(motion.joints[k], dtype=float)
        trace.write(T.TF, t, {"transforms": _transforms(t, torso, robot, q, links)})
        joints = [{"name": n, "position": float(v)} for n, v in zip(joint_names, q, strict=False)]
        trace.write(T.JOINT_STATES, t, {"timestamp": stamp(t), "joints": joints})
        trace.write(T.FEET, t, _feet_update(t, motion.feet[k], motion.stance[k]))
        trace.write(T.METRICS, t, _metrics(t, k, motion))


def _transforms(
    t: float, torso: np.ndarray, robot, q: np.ndarray, links: tuple[str, ...]
) -> list[dict]:
    ts = stamp(t)
    out = [
        {
            "timestamp": ts,
            "parent_frame_id": T.WORLD_FRAME,
            "child_frame_id": T.BASE_FRAME,
            "translation": vec3(torso[:3]),
            "rotation": quat(torso[3:7]),
        }
    ]
    if robot is None or len(links) < 2:
        return out
    rel = relative_poses(torso, np.asarray(robot.link_poses(torso, q), dtype=float))
    for name, p in zip(links[1:], rel[1:], strict=False):  # links[0] is the torso: base_link itself
        out.append(
            {
                "timestamp": ts,
                "parent_frame_id": T.BASE_FRAME,
                "child_frame_id": name,
                "translation": vec3(p[:3]),
                "rotation": quat(p[3:7]),
            }
        )
    return out


def _feet_update(t: float, feet: np.ndarray, stance: np.ndarray) -> dict:
    spheres = [
        {
            "pose": pose(p),
            "size": vec3((0.05, 0.05, 0.05)),
            "color": rgba(T.STANCE_COLOR if on else T.SWING_COLOR),
        }
        for p, on in zip(
            np.asarray(feet, dtype=float), np.asarray(stance, dtype=bool), strict=False
        )
    ]
    return {"deletions": [], "entities": [entity("feet", t, spheres=spheres)]}


def _metrics(t: float, k: int, motion) -> dict:
    margin = float(motion.stability_margin[k])
    return {
        "timestamp": stamp(t),
        "tick": k,
        "step": int(motion.step_index[k]),
        "ik_ok": bool(motion.ik_ok[k]),
        "self_collision": bool(motion.self_collision[k]),
        "env_collision": bool(motion.env_collision[k]),
        "stability_margin": margin if np.isfinite(margin) else None,
        "stance": [bool(s) for s in motion.stance[k]],
    }


# the trace's parts, in the order they are written (static scene first, then the ticks)
_PARTS = (_write_header, _write_maps, _write_world, _write_plan, _write_robot_shapes, _write_motion)
