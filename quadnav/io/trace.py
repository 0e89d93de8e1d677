"""The MCAP trace of one run (``trace.mcap``): opens in Foxglove with a 3D view and plots.

``write_trace(path, state, options, config_text)`` receives the run's ``RunState`` (any
field may be None when the run failed part-way), its ``TraceOptions`` and the composed
config as text, and writes whatever exists:

- at t = 0: the terrain meshes, the height and cost maps (``foxglove.Grid``), the body
  path, one entity per footstep, start and goal arrows, and frame-locked link shapes;
- per motion tick: ``/tf`` (world -> base_link -> every link, from forward kinematics),
  ``/joint_states``, the commanded feet and ``/metrics``;
- with a physics replay (``sim=pybullet``: ``state.sim["trace"]``), its samples at the
  motion's ticks: ``/sim/tf`` (world -> sim/world -> sim/base_link -> sim/<link>, forward
  kinematics of the simulated torso and measured joints), ``/sim/robot`` (link shapes
  locked to those frames), ``/sim/contacts`` and ``/sim/metrics`` (torso error vs plan,
  per-foot contact and force).

The Foxglove topics are protobuf, built from the Foxglove SDK's own message classes
(``foxglove.messages``) and written by its MCAP writer (``foxglove.open_mcap``) with the
schemas it ships; quadnav's own ``/metrics`` and ``/sim/metrics`` are JSON with the JSON
Schemas in ``quadnav.io.trace_topics``. Stamps are motion time from a fixed base (0 + t),
never wall time, and the writer is single-threaded, so the same run gives the same bytes.
The composed config is attached. The file is written to a temporary name and renamed when
finished, in a ``finally``, so a trace is always a complete, readable MCAP file, whatever
failed while it was written. Topic names and frames are in ``quadnav.io.trace_topics``.
"""

from __future__ import annotations

import gc
import logging
import os
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import foxglove
import numpy as np
import orjson
from foxglove import channels
from foxglove.mcap import MCAPWriteOptions
from foxglove.messages import (
    ArrowPrimitive,
    Color,
    CubePrimitive,
    CylinderPrimitive,
    Duration,
    FrameTransform,
    FrameTransforms,
    Grid,
    JointState,
    JointStates,
    KeyValuePair,
    LinePrimitive,
    LinePrimitiveLineType,
    ModelPrimitive,
    PackedElementField,
    PackedElementFieldNumericType,
    Point3,
    Pose,
    Quaternion,
    SceneEntity,
    SceneUpdate,
    SpherePrimitive,
    Timestamp,
    Vector2,
    Vector3,
)
from scipy.spatial.transform import Rotation

from quadnav.io import trace_topics as T
from quadnav.io.trace_options import TraceOptions

log = logging.getLogger(__name__)
_NUMPY = orjson.OPT_SERIALIZE_NUMPY  # numpy scalars and arrays in a message serialise as numbers

NS = 1_000_000_000
IDENTITY_Q = (0.0, 0.0, 0.0, 1.0)


# ---- small message builders (foxglove.messages objects are immutable: constants are shared) ----


def stamp(t: float) -> Timestamp:
    """Foxglove time of motion time ``t`` (seconds from the trace's fixed base 0)."""
    ns = to_ns(t)
    return Timestamp(ns // NS, ns % NS)


def json_stamp(t: float) -> dict[str, int]:
    """``stamp(t)`` in a JSON message (quadnav's own topics): ``{"sec": ..., "nsec": ...}``."""
    ns = to_ns(t)
    return {"sec": ns // NS, "nsec": ns % NS}


def to_ns(t: float) -> int:
    return max(int(round(float(t) * NS)), 0)


def vec3(p) -> Vector3:
    return Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2]))


def point3(p) -> Point3:
    return Point3(x=float(p[0]), y=float(p[1]), z=float(p[2]))


def quat(q) -> Quaternion:
    return Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def rgba(c) -> Color:
    return Color(r=float(c[0]), g=float(c[1]), b=float(c[2]), a=float(c[3]))


IDENTITY = quat(IDENTITY_Q)


def pose(p, q=None) -> Pose:
    return Pose(position=vec3(p), orientation=IDENTITY if q is None else quat(q))


FOREVER = Duration(0, 0)  # an entity's lifetime 0: it stays until replaced
ORIGIN = pose((0.0, 0.0, 0.0))
UNIT_SCALE = vec3((1.0, 1.0, 1.0))


def entity(
    eid: str,
    t: float = 0.0,
    frame: str = T.WORLD_FRAME,
    frame_locked: bool = False,
    metadata: tuple[tuple[str, str], ...] = (),
    **prims,
) -> SceneEntity:
    """A ``foxglove.SceneEntity``; ``prims``: its primitive lists (``cubes=[...]`` ...)."""
    return SceneEntity(
        timestamp=stamp(t),
        frame_id=frame,
        id=eid,
        lifetime=FOREVER,
        frame_locked=frame_locked,
        metadata=[KeyValuePair(key=k, value=v) for k, v in metadata],
        **prims,
    )


def scene(entities: list[SceneEntity]) -> SceneUpdate:
    return SceneUpdate(entities=entities)


def yaw_quat(yaw: float) -> tuple[float, float, float, float]:
    return (0.0, 0.0, float(np.sin(yaw / 2)), float(np.cos(yaw / 2)))


def relative_poses(parent: np.ndarray, children: np.ndarray) -> np.ndarray:
    """``(n, 7)`` poses of ``children`` (n, 7) in the frame of ``parent`` (7,)."""
    r_parent = Rotation.from_quat(parent[3:7])
    inv = r_parent.inv()
    pos = inv.apply(children[:, :3] - parent[:3])
    rot = (inv * Rotation.from_quat(children[:, 3:7])).as_quat()
    return np.hstack([pos, rot])


def grid_message(grid, field: str, t: float = 0.0) -> Grid:
    """A ``foxglove.Grid`` of a 2-D GridMap as one FLOAT32 field (NaN where unknown)."""
    data = np.asarray(grid.data, dtype=np.float32)
    if data.ndim != 2:
        raise ValueError(f"grid {grid.name!r} has layers {grid.layers}; pass one layer")
    data = np.where(np.isfinite(data), data, np.float32(np.nan)).astype("<f4")
    ny, nx = data.shape
    half = 0.5 * grid.resolution  # GridMap's origin is a cell centre; Foxglove's pose is the corner
    res = float(grid.resolution)
    return Grid(
        timestamp=stamp(t),
        frame_id=T.WORLD_FRAME,
        pose=pose((grid.origin[0] - half, grid.origin[1] - half, 0.0)),
        column_count=nx,
        cell_size=Vector2(x=res, y=res),
        row_stride=4 * nx,
        cell_stride=4,
        fields=[
            PackedElementField(name=field, offset=0, type=PackedElementFieldNumericType.Float32)
        ],
        data=data.tobytes(),
    )


# ---- the writer ---------------------------------------------------------------------------------


# zstd level 1: a protobuf trace is 1.5 % larger than at the default level 3, and written in
# ~20 % less time (benchmarks/bench_trace.py)
_ZSTD_LEVEL = 1


def _foxglove_channel(schema_name: str):
    """The SDK's channel class of a Foxglove schema (``foxglove.Grid`` -> ``GridChannel``)."""
    return getattr(channels, schema_name.removeprefix("foxglove.") + "Channel")


class TraceWriter:
    """Registers each topic on first use, so a partial run has channels only for what it made.

    A Foxglove topic is a channel of the SDK's (its protobuf schema, the file descriptor set
    the SDK ships); quadnav's own topics are JSON channels with their JSON Schema. The
    channels live in a context of their own, so nothing else logged in the process (the
    SDK's global context) reaches the file. zstd runs in this thread: no worker threads, and
    the same bytes for the same messages wherever it runs.
    """

    def __init__(self, stream) -> None:
        self._context = foxglove.Context()
        options = MCAPWriteOptions(
            profile=T.PROFILE, compression_level=_ZSTD_LEVEL, compression_threads=0
        )
        self._writer = foxglove.open_mcap(stream, context=self._context, writer_options=options)
        self._channels: dict[str, Any] = {}
        self.counts: dict[str, int] = {}

    def _channel(self, topic: str, schema_name: str):
        channel = self._channels.get(topic)
        if channel is None:
            own = T.own_schema_bytes(schema_name)
            if own is None:
                channel = _foxglove_channel(schema_name)(topic, context=self._context)
            else:
                schema = foxglove.Schema(name=schema_name, encoding="jsonschema", data=own)
                channel = foxglove.Channel(
                    topic, schema=schema, message_encoding="json", context=self._context
                )
            self._channels[topic] = channel
        return channel

    def write(self, topic: tuple[str, str], t: float, message) -> None:
        """Log ``message`` (a ``foxglove.messages`` object, or a dict for quadnav's own JSON
        topics) on ``topic`` at motion time ``t``."""
        self.write_ns(topic, to_ns(t), message)

    def write_ns(self, topic: tuple[str, str], ns: int, message) -> None:
        """``write`` at ``ns`` nanoseconds of motion time."""
        name, schema = topic
        channel = self._channels.get(name) or self._channel(name, schema)
        if isinstance(message, dict):  # orjson: numpy scalars and arrays serialise as numbers
            message = orjson.dumps(message, option=_NUMPY)
        channel.log(message, log_time=ns)
        self.counts[name] = self.counts.get(name, 0) + 1

    def attach(self, name: str, media_type: str, data: bytes) -> None:
        self._writer.attach(log_time=0, create_time=0, name=name, media_type=media_type, data=data)

    def metadata(self, name: str, data: dict[str, str]) -> None:
        self._writer.write_metadata(name, {k: str(v) for k, v in data.items()})

    def finish(self) -> None:
        self._writer.close()
        for channel in self._channels.values():
            channel.close()


@dataclass(frozen=True)
class _Inputs:
    """What every part of the trace may read besides the run's state."""

    options: TraceOptions = field(default_factory=TraceOptions)
    config_text: str | None = None  # the composed config (YAML), attached to the file


def write_trace(
    path: str | Path,
    state,
    options: TraceOptions | None = None,
    config_text: str | None = None,
) -> Path:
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
                inputs = _Inputs(options or TraceOptions(), config_text)
                problems = _write_parts(trace, state, inputs)
            finally:
                # finished whatever happened: a run that fails part-way leaves a readable trace
                trace.finish()
    finally:
        if tmp.exists():
            os.replace(tmp, path)
    if problems:
        raise TraceIncomplete(f"{path.name} written without: " + "; ".join(problems))
    return path


@contextmanager
def _cyclic_gc_paused():
    """Pause Python's cyclic garbage collector (reference counting goes on). A trace makes
    ~10^6 short-lived messages and lists, none in a reference cycle, and their churn alone
    sets off full collections that walk every object in the process: in a sweep, ~40 of
    ~90 ms each per run, 5 % of the whole experiment."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _write_parts(trace: TraceWriter, state, inputs: _Inputs) -> list[str]:
    """Write each part; one that fails is left out (the rest is still worth having) and named."""
    problems = []
    for part in _PARTS:  # defined at the end of the module, once every part exists
        name = part.__name__.removeprefix("_write_")
        try:
            with _cyclic_gc_paused():
                part(trace, state, inputs)
        except Exception as exc:
            log.warning("trace: %s left out: %s: %s", name, type(exc).__name__, exc)
            problems.append(f"{name}: {type(exc).__name__}: {exc}")
    if problems:
        trace.metadata("quadnav.errors", {str(i): p for i, p in enumerate(problems)})
    return problems


class TraceIncomplete(RuntimeError):
    """The trace was finished and is readable, but some parts could not be written."""


def _write_header(trace: TraceWriter, state, inputs: _Inputs) -> None:
    if inputs.config_text is not None:
        trace.attach(T.CONFIG_ATTACHMENT, T.CONFIG_MEDIA_TYPE, inputs.config_text.encode())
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


def _write_maps(trace: TraceWriter, state, inputs: _Inputs) -> None:
    maps = getattr(state, "maps", None)
    if maps is None:
        return
    trace.write(T.HEIGHT_MAP, 0.0, grid_message(maps.height, "elevation"))
    trace.write(T.COST_MAP, 0.0, grid_message(maps.cost, "cost"))


def _model(mesh, color, at: Pose = ORIGIN) -> ModelPrimitive:
    return ModelPrimitive(
        pose=at,
        scale=UNIT_SCALE,
        color=rgba(color),
        override_color=True,
        media_type="model/stl",
        data=mesh.export(file_type="stl"),  # binary STL: compact, and Foxglove reads model/stl
    )


def _mesh_model(mesh, eid: str, color) -> SceneEntity:
    return entity(eid, models=[_model(mesh, color)])


def _ground_z(state, xy: np.ndarray) -> np.ndarray:
    maps = getattr(state, "maps", None)
    if maps is None:
        return np.zeros(len(xy))
    z = maps.height.value_at(xy[:, 0], xy[:, 1], outside=0.0)
    return np.nan_to_num(z, nan=0.0)


def _write_world(trace: TraceWriter, state, inputs: _Inputs) -> None:
    world = getattr(state, "world", None)
    if world is None:
        return
    entities = [
        _mesh_model(m, f"terrain/{i}", T.TERRAIN_COLOR) for i, m in enumerate(world.terrain)
    ]
    entities += [
        _mesh_model(m, f"obstacle/{name}", T.OBSTACLE_COLOR) for name, m in world.obstacles.items()
    ]
    trace.write(T.TERRAIN, 0.0, scene(entities))
    poses = np.array([world.start, world.goal], dtype=float)
    z = _ground_z(state, poses[:, :2]) + 0.3
    arrows = []
    for (x, y, yaw), zz, name, c in zip(
        poses, z, ("start", "goal"), ((0, 0.6, 1, 1), (1, 0.2, 0.2, 1)), strict=False
    ):
        arrow = ArrowPrimitive(
            pose=pose((x, y, zz), yaw_quat(yaw)),
            shaft_length=0.3,
            shaft_diameter=0.04,
            head_length=0.1,
            head_diameter=0.1,
            color=rgba(c),
        )
        arrows.append(entity(name, arrows=[arrow]))
    trace.write(T.START_GOAL, 0.0, scene(arrows))


def _write_plan(trace: TraceWriter, state, inputs: _Inputs) -> None:
    path = getattr(state, "body_path", None)
    if path is not None and len(path.poses):
        poses = np.asarray(path.poses, dtype=float)
        z = _ground_z(state, poses[:, :2]) + 0.05
        line = LinePrimitive(
            type=LinePrimitiveLineType.LineStrip,
            pose=ORIGIN,
            thickness=0.03,
            scale_invariant=False,
            points=[point3((x, y, zz)) for (x, y, _), zz in zip(poses, z, strict=False)],
            color=rgba(T.PATH_COLOR),
        )
        trace.write(T.BODY_PATH, 0.0, scene([entity("body_path", lines=[line])]))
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
    trace.write(T.FOOTSTEPS, 0.0, scene(entities))


def _foothold(eid: str, p, limb: int, radius: float, label: str) -> SceneEntity:
    d = 2 * radius
    sphere = SpherePrimitive(pose=pose(p), size=vec3((d, d, d)), color=rgba(T.LEG_COLORS[limb - 1]))
    return entity(eid, spheres=[sphere], metadata=(("limb", str(limb)), ("label", label)))


def _write_robot_shapes(trace: TraceWriter, state, inputs: _Inputs) -> None:
    """One frame-locked entity per link: they move with /tf, so the robot walks in the 3D panel.

    The shapes are the URDF's collision primitives (``RobotModel.link_shapes()``) where the
    model has them, else a box for the torso and a sphere per other link.
    """
    robot = getattr(state, "robot", None)
    if robot is None:
        return
    trace.write(T.ROBOT, 0.0, scene(_link_entities(robot)))


def _link_entities(robot, prefix: str = "", color=T.LINK_COLOR) -> list[SceneEntity]:
    """The frame-locked link shapes of ``robot`` in frames ``prefix + link`` (see above)."""
    spec = getattr(robot, "spec", None)
    foot_links = set(getattr(spec, "foot_links", ()))
    radius = float(getattr(spec, "foot_radius", 0.03) or 0.03)
    shapes = (
        robot.link_shapes() if hasattr(robot, "link_shapes") else [[] for _ in robot.link_names]
    )
    entities = []
    for i, (link, link_shapes) in enumerate(zip(robot.link_names, shapes, strict=True)):
        frame = prefix + (T.BASE_FRAME if i == 0 else link)
        prims = _shape_primitives(link_shapes, color)
        if not any(prims.values()):
            if i == 0:
                prims["cubes"] = [_cube(_torso_size(spec), color)]
            else:
                d = 2 * radius if link in foot_links else 0.06
                sphere = SpherePrimitive(pose=ORIGIN, size=vec3((d, d, d)), color=rgba(color))
                prims["spheres"] = [sphere]
        entities.append(entity(f"{prefix}link/{link}", frame=frame, frame_locked=True, **prims))
    return entities


def _shape_primitives(shapes, link_color=T.LINK_COLOR) -> dict[str, list]:
    """Foxglove primitives of a link's collision shapes (box, cylinder, sphere, convex mesh)."""
    prims: dict[str, list] = {"cubes": [], "cylinders": [], "spheres": [], "models": []}
    for shape in shapes:
        origin = np.asarray(shape.origin, dtype=float)
        p = pose(origin[:3, 3], Rotation.from_matrix(origin[:3, :3]).as_quat())
        color = rgba(link_color)
        if shape.kind == "box":
            prims["cubes"].append(CubePrimitive(pose=p, size=vec3(shape.size), color=color))
        elif shape.kind == "sphere":
            d = 2 * shape.size[0]
            prims["spheres"].append(SpherePrimitive(pose=p, size=vec3((d, d, d)), color=color))
        elif shape.kind == "cylinder":  # URDF and Foxglove cylinders both run along z
            r, length = shape.size[:2]
            size = vec3((2 * r, 2 * r, length))
            prims["cylinders"].append(
                CylinderPrimitive(pose=p, size=size, bottom_scale=1.0, top_scale=1.0, color=color)
            )
        elif shape.kind == "mesh" and shape.mesh is not None:
            prims["models"].append(_model(shape.mesh, link_color, p))
    return prims


def _cube(size, color=T.LINK_COLOR) -> CubePrimitive:
    return CubePrimitive(pose=ORIGIN, size=vec3(size), color=rgba(color))


def _torso_size(spec) -> tuple[float, float, float]:
    """A box inside the base-state feet (the URDF's own shapes are the robot helper's)."""
    try:
        bs = np.asarray(spec.base_state, dtype=float)
        return (0.7 * float(np.ptp(bs[:, 0])), 0.5 * float(np.ptp(bs[:, 1])), 0.12)
    except Exception:
        return (0.4, 0.25, 0.12)


_FK_CHUNK = 500  # ticks whose forward kinematics are computed in one vectorised call


def _write_motion(trace: TraceWriter, state, inputs: _Inputs) -> None:
    motion = getattr(state, "motion", None)
    if motion is None or motion.n_ticks == 0:
        return
    robot = getattr(state, "robot", None)
    joint_names = tuple(motion.joint_names) or tuple(getattr(robot, "joint_names", ()))
    if not joint_names:
        joint_names = tuple(f"joint_{j}" for j in range(motion.joints.shape[1]))
    links = tuple(getattr(robot, "link_names", ())) if robot is not None else ()
    times = motion.times
    torsos = np.asarray(motion.torso, dtype=float)
    qs = np.asarray(motion.joints, dtype=float)
    feet = np.asarray(motion.feet, dtype=float)
    stance = np.asarray(motion.stance, dtype=bool)
    ticks = inputs.options.ticks(motion.n_ticks, motion.dt)
    for first in range(0, len(ticks), _FK_CHUNK):
        chunk = ticks[first : first + _FK_CHUNK]
        # forward kinematics of a chunk of ticks in one batched call
        rel = (
            _relative_link_poses(robot, torsos[chunk], qs[chunk])
            if robot is not None and len(links) > 1
            else None
        )
        # plain floats and bools: the messages below are built from them without conversions
        rel_rows = None if rel is None else rel.tolist()
        torso_rows, q_rows = torsos[chunk].tolist(), qs[chunk].tolist()
        feet_rows, stance_rows = feet[chunk].tolist(), stance[chunk].tolist()
        stamps = np.maximum(np.rint(np.asarray(times)[chunk] * NS), 0).astype(np.int64)  # to_ns
        for j, (k, ns) in enumerate(zip(chunk.tolist(), stamps.tolist(), strict=True)):
            ts = Timestamp(ns // NS, ns % NS)
            link_rel = None if rel is None else rel_rows[j]
            trace.write_ns(T.TF, ns, _transforms(ts, torso_rows[j], link_rel, links))
            joints = [
                JointState(name=n, position=v) for n, v in zip(joint_names, q_rows[j], strict=False)
            ]
            trace.write_ns(T.JOINT_STATES, ns, JointStates(timestamp=ts, joints=joints))
            trace.write_ns(T.FEET, ns, _feet_update(ts, feet_rows[j], stance_rows[j]))
            trace.write_ns(T.METRICS, ns, _metrics(ns, k, motion, stance_rows[j]))


def _transforms(
    ts: Timestamp, torso: list, rel: list | None, links: tuple[str, ...]
) -> FrameTransforms:
    """/tf at ``ts``: world -> base_link -> every link (``rel``: their poses in the torso frame)."""
    return FrameTransforms(
        transforms=_link_transforms(ts, torso, rel, links, T.WORLD_FRAME, T.BASE_FRAME)
    )


def _link_transforms(
    ts: Timestamp, torso: list, rel: list | None, links: tuple[str, ...], world: str, base: str
) -> list[FrameTransform]:
    """``world`` -> ``base`` (the torso) -> ``links[1:]`` (``links[0]`` is the torso itself).

    The hot loop of a trace (three messages per link per tick), so written out inline.
    """
    out = [_transform(ts, world, base, torso[:3], torso[3:7])]
    if rel is not None:
        out += [
            FrameTransform(
                timestamp=ts,
                parent_frame_id=base,
                child_frame_id=name,
                translation=Vector3(x=p[0], y=p[1], z=p[2]),
                rotation=Quaternion(x=p[3], y=p[4], z=p[5], w=p[6]),
            )
            for name, p in zip(links[1:], rel[1:], strict=False)
        ]
    return out


def _transform(ts: Timestamp, parent: str, child: str, p, q) -> FrameTransform:
    return FrameTransform(
        timestamp=ts,
        parent_frame_id=parent,
        child_frame_id=child,
        translation=vec3(p),
        rotation=quat(q),
    )


_FOOT_SIZE = vec3((0.05, 0.05, 0.05))
_STANCE = rgba(T.STANCE_COLOR)
_SWING = rgba(T.SWING_COLOR)


def _feet_update(ts: Timestamp, feet: list, stance: list) -> SceneUpdate:
    """The commanded feet at ``ts`` (``feet``: rows of x, y, z; ``stance``: bools)."""
    spheres = [
        SpherePrimitive(
            pose=Pose(position=Vector3(x=p[0], y=p[1], z=p[2]), orientation=IDENTITY),
            size=_FOOT_SIZE,
            color=_STANCE if on else _SWING,
        )
        for p, on in zip(feet, stance, strict=False)
    ]
    feet_entity = SceneEntity(
        timestamp=ts, frame_id=T.WORLD_FRAME, id="feet", lifetime=FOREVER, spheres=spheres
    )
    return SceneUpdate(entities=[feet_entity])


def _metrics(ns: int, k: int, motion, stance: list[bool]) -> dict:
    """Message ``k`` of /metrics, at ``ns`` (``stance``: the tick's, as bools)."""
    margin = float(motion.stability_margin[k])
    return {
        "timestamp": {"sec": ns // NS, "nsec": ns % NS},
        "tick": k,
        "step": int(motion.step_index[k]),
        "ik_ok": bool(motion.ik_ok[k]),
        "self_collision": bool(motion.self_collision[k]),
        "env_collision": bool(motion.env_collision[k]),
        "stability_margin": margin if np.isfinite(margin) else None,
        "stance": stance,
    }


def sim_ticks(sim_t: np.ndarray, motion_dt: float) -> np.ndarray:
    """Indices of the physics samples nearest the motion's ticks (0, dt, 2 dt ...), and the last.

    The replay records every physics step (240 Hz); the trace keeps one per control tick so
    the file stays the size of the planned part and the two line up tick for tick.
    """
    sim_t = np.asarray(sim_t, dtype=float)
    if len(sim_t) == 0:
        return np.zeros(0, dtype=np.int64)
    ticks = np.arange(0.0, sim_t[-1] + 0.5 * motion_dt, motion_dt)
    idx = np.clip(np.searchsorted(sim_t, ticks), 0, len(sim_t) - 1)
    before = np.clip(idx - 1, 0, len(sim_t) - 1)
    idx = np.where(np.abs(sim_t[before] - ticks) < np.abs(sim_t[idx] - ticks), before, idx)
    return np.unique(np.r_[idx, len(sim_t) - 1])


def _write_sim(trace: TraceWriter, state, inputs: _Inputs) -> None:
    """The physics replay as a second robot (``sim/`` frames), its contacts and its errors."""
    sim = getattr(state, "sim", None) or {}
    rec = sim.get("trace") if isinstance(sim, dict) else None
    if rec is None or len(rec.get("t", ())) == 0:
        return
    motion = getattr(state, "motion", None)
    robot = getattr(state, "robot", None)
    t_all = np.asarray(rec["t"], dtype=float)
    dt = float(motion.dt) if motion is not None else float(rec.get("dt", 1 / 240))
    links = tuple(getattr(robot, "link_names", ())) if robot is not None else ()
    if robot is not None:
        trace.write(
            T.SIM_ROBOT,
            0.0,
            scene(_link_entities(robot, T.SIM_PREFIX, T.SIM_LINK_COLOR)),
        )
    idx = sim_ticks(t_all, dt)
    idx = idx[inputs.options.ticks(len(idx), dt)]  # one per motion tick kept
    torso = np.asarray(rec["torso"], dtype=float)[idx]
    q = np.asarray(rec["joints"], dtype=float)[idx]
    metrics = _sim_metric_arrays(rec, idx, motion)
    feet = np.asarray(rec["feet"], dtype=float)[idx]
    contacts = np.asarray(rec["contacts"], dtype=bool)[idx]
    force = np.asarray(rec["contact_force"], dtype=float)[idx]
    sim_links = tuple(T.SIM_PREFIX + name for name in links)
    for first in range(0, len(idx), _FK_CHUNK):
        chunk = slice(first, first + _FK_CHUNK)
        rel = (
            _relative_link_poses(robot, torso[chunk], q[chunk])
            if robot is not None and len(links) > 1
            else None
        )
        rel_rows = None if rel is None else rel.tolist()
        torso_rows = torso[chunk].tolist()
        for j, k in enumerate(idx[chunk]):
            i = first + j
            t = float(t_all[k])
            ts = stamp(t)
            tf = [_transform(ts, T.WORLD_FRAME, T.SIM_WORLD_FRAME, (0, 0, 0), IDENTITY_Q)]
            tf += _link_transforms(  # sim/world -> sim/base_link -> sim/<link>
                ts,
                torso_rows[j],
                None if rel_rows is None else rel_rows[j],
                sim_links,
                T.SIM_WORLD_FRAME,
                T.SIM_BASE_FRAME,
            )
            trace.write(T.SIM_TF, t, FrameTransforms(transforms=tf))
            trace.write(T.SIM_CONTACTS, t, _contacts_update(t, feet[i], contacts[i], force[i]))
            trace.write(T.SIM_METRICS, t, _sim_metrics(t, i, int(k), metrics))


def _relative_link_poses(robot, torsos: np.ndarray, qs: np.ndarray) -> np.ndarray:
    """``(m, n_links, 7)`` link poses in their torso's frame, for ``m`` configurations."""
    if not hasattr(robot, "link_matrices_batch"):  # a model with per-configuration FK only
        return np.stack(
            [
                relative_poses(t, np.asarray(robot.link_poses(t, q), dtype=float))
                for t, q in zip(torsos, qs, strict=True)
            ]
        )
    mats = np.asarray(robot.link_matrices_batch(torsos, qs), dtype=float)  # (m, L, 4, 4)
    r_t = Rotation.from_quat(torsos[:, 3:7]).as_matrix()  # (m, 3, 3)
    pos = np.einsum("mji,mlj->mli", r_t, mats[:, :, :3, 3] - torsos[:, None, :3])
    rot = np.swapaxes(r_t, 1, 2)[:, None] @ mats[:, :, :3, :3]
    m, n_links = rot.shape[:2]
    quats = _quaternions(rot.reshape(-1, 3, 3)).reshape(m, n_links, 4)
    return np.concatenate([pos, quats], axis=2)


def _quaternions(rot: np.ndarray) -> np.ndarray:
    """``(n, 4)`` unit quaternions (xyzw) of ``n`` rotation matrices ``(n, 3, 3)``.

    Shepperd's method, each matrix by its largest of w, x, y, z, as scipy's
    ``Rotation.from_matrix`` does (the same numbers), without its checks for matrices that
    are not rotations (these are products of rotations): ~3x faster on a run's /tf.
    """
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = np.moveaxis(rot, 0, -1)
    trace = m00 + m11 + m22
    # the four candidates, each exact where its own component is the largest
    candidates = np.stack(
        [
            (1.0 - trace + 2.0 * m00, m10 + m01, m20 + m02, m21 - m12),  # x largest
            (m01 + m10, 1.0 - trace + 2.0 * m11, m21 + m12, m02 - m20),  # y largest
            (m02 + m20, m12 + m21, 1.0 - trace + 2.0 * m22, m10 - m01),  # z largest
            (m21 - m12, m02 - m20, m10 - m01, 1.0 + trace),  # w largest
        ]
    )  # (4 candidates, 4 components, n)
    choice = np.argmax(np.stack([m00, m11, m22, trace]), axis=0)
    q = np.take_along_axis(candidates, choice[None, None, :], axis=0)[0].T
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def _planned_torso(motion, t: np.ndarray) -> np.ndarray:
    """Planned torso at ``t``: position interpolated, orientation of the tick before (as the
    replay's own measures do)."""
    i = np.clip(np.floor(t / motion.dt + 1e-9).astype(np.int64), 0, motion.n_ticks - 1)
    out = np.asarray(motion.torso, dtype=float)[i].copy()
    for axis in range(3):
        out[:, axis] = np.interp(t, motion.times, np.asarray(motion.torso)[:, axis])
    return out


def _z_axis(q: np.ndarray) -> np.ndarray:
    return Rotation.from_quat(q).apply((0.0, 0.0, 1.0))


_SIM_FOOT_SIZE = vec3((0.06, 0.06, 0.06))
_CONTACT = rgba(T.CONTACT_COLOR)
_NO_CONTACT = rgba(T.NO_CONTACT_COLOR)


def _contacts_update(t: float, feet, contacts: np.ndarray, force: np.ndarray) -> SceneUpdate:
    """One entity per simulated foot: green in contact, red in the air; its force in metadata."""
    entities = []
    for limb, (p, on, f) in enumerate(
        zip(np.asarray(feet, dtype=float), contacts, force, strict=False), 1
    ):
        sphere = SpherePrimitive(
            pose=pose(p), size=_SIM_FOOT_SIZE, color=_CONTACT if on else _NO_CONTACT
        )
        meta = (("limb", str(limb)), ("contact", str(bool(on)).lower()), ("force_n", f"{f:.2f}"))
        entities.append(entity(f"sim/foot/{limb}", t, spheres=[sphere], metadata=meta))
    return scene(entities)


def _sim_metric_arrays(rec: dict, idx: np.ndarray, motion) -> dict[str, np.ndarray]:
    """The /sim/metrics values of the samples ``idx``, as arrays (one row per sample)."""
    t = np.asarray(rec["t"], dtype=float)[idx]
    torso = np.asarray(rec["torso"], dtype=float)[idx]
    force = np.asarray(rec["contact_force"], dtype=float)[idx]
    body = rec.get("body_contact_force")
    body_force = np.zeros(len(idx)) if body is None else np.asarray(body, dtype=float)[idx]
    weight = float(rec.get("weight_n", 0.0) or 0.0)
    out = {
        "contacts": np.asarray(rec["contacts"], dtype=bool)[idx],
        "contact_force_n": force,
        "body_contact_force_n": body_force,
        "load_frac": (force.sum(axis=1) + body_force) / weight
        if weight > 0
        else np.zeros(len(idx)),
        "joint_err_rad": np.max(
            np.abs(np.asarray(rec["joints"])[idx] - np.asarray(rec["joints_cmd"])[idx]), axis=1
        )
        if "joints_cmd" in rec
        else np.zeros(len(idx)),
    }
    if motion is None:
        return out | {"tick": np.arange(len(idx))}
    plan = _planned_torso(motion, t)
    err = torso[:, :3] - plan[:, :3]
    cos = np.sum(_z_axis(torso[:, 3:7]) * _z_axis(plan[:, 3:7]), axis=1)
    tick = np.clip(np.floor(t / motion.dt + 1e-9).astype(np.int64), 0, motion.n_ticks - 1)
    return out | {
        "tick": np.rint(t / motion.dt).astype(np.int64),
        "torso_err_m": np.linalg.norm(err, axis=1),
        "torso_err_xyz_m": err,
        "tilt_deg": np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))),
        "planned_stance": np.asarray(motion.stance, dtype=bool)[tick],
    }


def _sim_metrics(t: float, i: int, sample: int, m: dict[str, np.ndarray]) -> dict:
    """Message ``i`` of /sim/metrics (physics step ``sample``) from ``_sim_metric_arrays``."""
    out: dict[str, Any] = {
        "timestamp": json_stamp(t),
        "tick": int(m["tick"][i]),
        "sample": sample,
        "torso_err_m": float(m["torso_err_m"][i]) if "torso_err_m" in m else 0.0,
        "tilt_deg": float(m["tilt_deg"][i]) if "tilt_deg" in m else 0.0,
        "joint_err_rad": float(m["joint_err_rad"][i]),
        "contacts": [bool(c) for c in m["contacts"][i]],
        "contact_force_n": [float(f) for f in m["contact_force_n"][i]],
        "body_contact_force_n": float(m["body_contact_force_n"][i]),
        "load_frac": float(m["load_frac"][i]),
    }
    if "torso_err_xyz_m" in m:
        out["torso_err_xyz_m"] = [float(e) for e in m["torso_err_xyz_m"][i]]
        out["planned_stance"] = [bool(s) for s in m["planned_stance"][i]]
    return out


# the trace's parts, in the order they are written (static scene first, then the ticks)
_PARTS = (
    _write_header,
    _write_maps,
    _write_world,
    _write_plan,
    _write_robot_shapes,
    _write_motion,
    _write_sim,
)
