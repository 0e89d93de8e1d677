"""JSON schemas of the Foxglove well-known message types the trace uses.

Foxglove recognises a channel by its schema *name* (``foxglove.FrameTransforms`` ...); the
schema body is what the MCAP reader and other tools see. The bodies here follow the
``jsonschema`` definitions published with the Foxglove SDK (``schemas/jsonschema/*.json``),
built from the same small pieces (time, Vector3, Quaternion, Pose, Color, Point3) rather
than pasted as 40 kB literals. Only the fields quadnav writes are required to be right;
the others are listed so the schema documents the message fully.
"""

from __future__ import annotations

import json
from typing import Any

Schema = dict[str, Any]


def _obj(title: str, description: str, properties: dict[str, Any], **extra: Any) -> Schema:
    return {
        "title": title,
        "description": description,
        "type": "object",
        "properties": properties,
        **extra,
    }


def _num(description: str) -> Schema:
    return {"type": "number", "description": description}


def _array(items: Schema, description: str) -> Schema:
    return {"type": "array", "items": items, "description": description}


def time(description: str = "Timestamp") -> Schema:
    return {
        "type": "object",
        "title": "time",
        "properties": {
            "sec": {"type": "integer", "minimum": 0},
            "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999},
        },
        "description": description,
    }


def vector3(description: str = "Point denoting position in 3D space") -> Schema:
    return _obj(
        "foxglove.Vector3",
        description,
        {a: _num(f"{a} coordinate length") for a in "xyz"},
    )


def vector2(description: str) -> Schema:
    return _obj("foxglove.Vector2", description, {a: _num(f"{a} coordinate length") for a in "xy"})


def quaternion(description: str = "Quaternion denoting orientation in 3D space") -> Schema:
    return _obj("foxglove.Quaternion", description, {a: _num(f"{a} value") for a in "xyzw"})


def pose(description: str) -> Schema:
    return _obj("foxglove.Pose", description, {"position": vector3(), "orientation": quaternion()})


def color(description: str = "A color in RGBA format") -> Schema:
    return _obj(
        "foxglove.Color",
        description,
        {
            c: _num(f"{name} value between 0 and 1")
            for c, name in zip("rgba", ("Red", "Green", "Blue", "Alpha"), strict=False)
        },
    )


def point3() -> Schema:
    return _obj(
        "foxglove.Point3",
        "A point representing a position in 3D space",
        {a: _num(f"{a} coordinate position") for a in "xyz"},
    )


def _enum(title: str, description: str, names: list[str]) -> Schema:
    return {
        "title": title,
        "description": description,
        "oneOf": [{"title": n, "const": i} for i, n in enumerate(names)],
    }


# ---- the well-known types --------------------------------------------------------------------


def frame_transforms() -> Schema:
    transform = _obj(
        "foxglove.FrameTransform",
        "A transform between two reference frames in 3D space",
        {
            "timestamp": time("Timestamp of transform"),
            "parent_frame_id": {"type": "string", "description": "Name of the parent frame"},
            "child_frame_id": {"type": "string", "description": "Name of the child frame"},
            "translation": vector3("Translation component of the transform"),
            "rotation": quaternion("Rotation component of the transform"),
        },
    )
    return _obj(
        "foxglove.FrameTransforms",
        "An array of FrameTransform messages",
        {"transforms": _array(transform, "Array of transforms")},
    )


def joint_states() -> Schema:
    joint = _obj(
        "foxglove.JointState",
        "The state of a single joint (revolute or prismatic).",
        {
            "name": {"type": "string", "description": "Joint name"},
            "position": _num(
                "Joint position. Radians for revolute joints, meters for prismatic joints."
            ),
            "velocity": _num(
                "Joint velocity. Rad/s for revolute joints, m/s for prismatic joints."
            ),
            "acceleration": _num("Joint acceleration."),
            "effort": _num("Joint effort (force or torque)."),
        },
        required=["name"],
    )
    return _obj(
        "foxglove.JointStates",
        "The state of a set of joints at a given time.",
        {
            "timestamp": time("Timestamp of the joint states"),
            "joints": _array(joint, "Joint states"),
        },
        required=["timestamp", "joints"],
    )


def grid() -> Schema:
    field = _obj(
        "foxglove.PackedElementField",
        "A field present within each element in a byte array of packed elements.",
        {
            "name": {"type": "string", "description": "Name of the field"},
            "offset": {
                "type": "integer",
                "minimum": 0,
                "description": "Byte offset from start of data buffer",
            },
            "type": _enum(
                "foxglove.NumericType",
                "Type of data in the field. Integers are stored using little-endian byte order.",
                [
                    "UNKNOWN",
                    "UINT8",
                    "INT8",
                    "UINT16",
                    "INT16",
                    "UINT32",
                    "INT32",
                    "FLOAT32",
                    "FLOAT64",
                ],
            ),
        },
    )
    return _obj(
        "foxglove.Grid",
        "A 2D grid of data",
        {
            "timestamp": time("Timestamp of grid"),
            "frame_id": {"type": "string", "description": "Frame of reference"},
            "pose": pose("Origin of grid's corner relative to frame of reference"),
            "column_count": {
                "type": "integer",
                "minimum": 0,
                "description": "Number of grid columns",
            },
            "cell_size": vector2("Size of single grid cell along x and y axes, relative to `pose`"),
            "row_stride": {
                "type": "integer",
                "minimum": 0,
                "description": "Number of bytes between rows in `data`",
            },
            "cell_stride": {
                "type": "integer",
                "minimum": 0,
                "description": "Number of bytes between cells in `data`",
            },
            "fields": _array(field, "Fields in `data`"),
            "data": {
                "type": "string",
                "contentEncoding": "base64",
                "description": "Grid cell data, interpreted using `fields`, row-major (y-major)",
            },
        },
    )


def _line_primitive() -> Schema:
    return _obj(
        "foxglove.LinePrimitive",
        "A primitive representing a series of points connected by lines",
        {
            "type": _enum(
                "foxglove.LineType",
                "Drawing primitive to use for lines",
                ["LINE_STRIP", "LINE_LOOP", "LINE_LIST"],
            ),
            "pose": pose("Origin of lines relative to reference frame"),
            "thickness": _num("Line thickness"),
            "scale_invariant": {
                "type": "boolean",
                "description": "Thickness in screen pixels (true) or metres",
            },
            "points": _array(point3(), "Points along the line"),
            "color": color("Solid color to use for the whole line"),
            "colors": _array(color(), "Per-point colors"),
            "indices": _array(
                {"type": "integer", "minimum": 0}, "Indices into the `points` and `colors` arrays"
            ),
        },
    )


def _triangle_primitive() -> Schema:
    return _obj(
        "foxglove.TriangleListPrimitive",
        "A primitive representing a set of triangles or a surface tiled by triangles",
        {
            "pose": pose("Origin of triangles relative to reference frame"),
            "points": _array(
                point3(), "Vertices to use for triangles, interpreted as a list of triples"
            ),
            "color": color("Solid color to use for the whole shape"),
            "colors": _array(color(), "Per-vertex colors"),
            "indices": _array(
                {"type": "integer", "minimum": 0}, "Indices into the `points` and `colors` arrays"
            ),
        },
    )


def _sized_primitive(title: str, description: str, extra: dict[str, Any] | None = None) -> Schema:
    props = {
        "pose": pose("Position of the centre and orientation"),
        "size": vector3("Size along each axis"),
    }
    props.update(extra or {})
    props["color"] = color(f"Color of the {description.split()[-1]}")
    return _obj(title, f"A primitive representing a {description}", props)


def _model_primitive() -> Schema:
    return _obj(
        "foxglove.ModelPrimitive",
        "A primitive representing a 3D model file loaded from an external URL or embedded data",
        {
            "pose": pose("Origin of model relative to reference frame"),
            "scale": vector3("Scale factor to apply to the model along each axis"),
            "color": color("Solid color to use for the whole model if `override_color` is true."),
            "override_color": {
                "type": "boolean",
                "description": "Use `color` instead of the model's materials",
            },
            "url": {"type": "string", "description": "URL pointing to model file"},
            "media_type": {
                "type": "string",
                "description": "Media type of embedded model (e.g. `model/stl`)",
            },
            "data": {
                "type": "string",
                "contentEncoding": "base64",
                "description": "Embedded model",
            },
        },
    )


def _text_primitive() -> Schema:
    return _obj(
        "foxglove.TextPrimitive",
        "A primitive representing a text label",
        {
            "pose": pose("Position of the center of the text box and orientation of the text"),
            "billboard": {"type": "boolean", "description": "Always face the camera (true)"},
            "font_size": _num("Font size (height of one line of text)"),
            "scale_invariant": {
                "type": "boolean",
                "description": "Font size in screen pixels (true) or metres",
            },
            "color": color("Color of the text"),
            "text": {"type": "string", "description": "Text"},
        },
    )


def scene_update() -> Schema:
    deletion = _obj(
        "foxglove.SceneEntityDeletion",
        "Command to remove previously published entities",
        {
            "timestamp": time("Timestamp of the deletion"),
            "type": _enum(
                "foxglove.SceneEntityDeletionType",
                "Type of deletion action to perform",
                ["MATCHING_ID", "ALL"],
            ),
            "id": {
                "type": "string",
                "description": "Identifier which must match if `type` is `MATCHING_ID`.",
            },
        },
    )
    duration = time(
        "Length of time (relative to `timestamp`) after which the entity is removed; 0 = never"
    )
    duration["title"] = "duration"
    kv = _obj(
        "foxglove.KeyValuePair",
        "A key with its associated value",
        {
            "key": {"type": "string", "description": "Key"},
            "value": {"type": "string", "description": "Value"},
        },
    )
    entity = _obj(
        "foxglove.SceneEntity",
        "A visual element in a 3D scene.",
        {
            "timestamp": time("Timestamp of the entity"),
            "frame_id": {"type": "string", "description": "Frame of reference"},
            "id": {"type": "string", "description": "Identifier for the entity"},
            "lifetime": duration,
            "frame_locked": {
                "type": "boolean",
                "description": "Follow the frame `frame_id` as it moves (true)",
            },
            "metadata": _array(kv, "Additional user-provided metadata associated with the entity"),
            "arrows": _array(
                _sized_primitive("foxglove.ArrowPrimitive", "arrow"), "Arrow primitives"
            ),
            "cubes": _array(_sized_primitive("foxglove.CubePrimitive", "cube"), "Cube primitives"),
            "spheres": _array(
                _sized_primitive("foxglove.SpherePrimitive", "sphere"), "Sphere primitives"
            ),
            "cylinders": _array(
                _sized_primitive(
                    "foxglove.CylinderPrimitive",
                    "cylinder",
                    {
                        "bottom_scale": _num("0-1, bottom face ratio"),
                        "top_scale": _num("0-1, top face ratio"),
                    },
                ),
                "Cylinder primitives",
            ),
            "lines": _array(_line_primitive(), "Line primitives"),
            "triangles": _array(_triangle_primitive(), "Triangle list primitives"),
            "texts": _array(_text_primitive(), "Text primitives"),
            "models": _array(_model_primitive(), "Model primitives"),
        },
    )
    return _obj(
        "foxglove.SceneUpdate",
        "An update to the entities displayed in a 3D scene",
        {
            "deletions": _array(deletion, "Scene entities to delete"),
            "entities": _array(entity, "Scene entities to add or replace"),
        },
    )


SCHEMAS = {
    "foxglove.FrameTransforms": frame_transforms,
    "foxglove.JointStates": joint_states,
    "foxglove.Grid": grid,
    "foxglove.SceneUpdate": scene_update,
}


def schema_bytes(name: str) -> bytes:
    """The encoded schema body for the MCAP schema record ``name``."""
    return json.dumps(SCHEMAS[name](), separators=(",", ":")).encode()
