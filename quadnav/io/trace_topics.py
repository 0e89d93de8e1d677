"""The trace's topics, frame ids and its own schemas, in one place.

Anyone reading a ``trace.mcap`` (a Foxglove layout, a notebook, a test) finds here what
each topic holds. Frames are z-up, metres, quaternions xyzw.

A ``foxglove.*`` topic is protobuf, with the schema the Foxglove SDK ships (its
``foxglove.messages`` classes write it). quadnav's own topics (``quadnav.*``) are JSON, with
the JSON Schemas below: closed (no property they do not list), every property always
written is required, and the tests check every message of a trace against them.
"""

from __future__ import annotations

import json

# ---- frames ------------------------------------------------------------------------------------
WORLD_FRAME = "world"  # the fixed frame: the world's own coordinates
BASE_FRAME = "base_link"  # the torso; every link's frame is a child of it
# the physics replay's (sim=pybullet) own tree: world -> sim/world (identity) -> sim/base_link
# -> sim/<link>, so the simulated robot stands beside the planned one in the same 3D view
SIM_PREFIX = "sim/"
SIM_WORLD_FRAME = SIM_PREFIX + WORLD_FRAME
SIM_BASE_FRAME = SIM_PREFIX + BASE_FRAME

# ---- topics: (topic, schema name) ---------------------------------------------------------------
TF = ("/tf", "foxglove.FrameTransforms")  # world -> base_link -> every link, one message per tick
JOINT_STATES = ("/joint_states", "foxglove.JointStates")  # one message per tick
TERRAIN = ("/scene/terrain", "foxglove.SceneUpdate")  # the world's meshes, once at t = 0
BODY_PATH = ("/scene/body_path", "foxglove.SceneUpdate")  # the planned torso route, once
FOOTSTEPS = ("/scene/footsteps", "foxglove.SceneUpdate")  # one entity per footstep, once
START_GOAL = ("/scene/start_goal", "foxglove.SceneUpdate")  # arrows at start and goal, once
ROBOT = ("/scene/robot", "foxglove.SceneUpdate")  # frame-locked link shapes, once
FEET = (
    "/scene/feet",
    "foxglove.SceneUpdate",
)  # commanded feet per tick (stance green, swing orange)
HEIGHT_MAP = ("/map/height", "foxglove.Grid")  # FLOAT32 field `elevation`: renders as terrain
COST_MAP = ("/map/cost", "foxglove.Grid")  # FLOAT32 field `cost`
METRICS = ("/metrics", "quadnav.Metrics")  # per tick: ik_ok, collisions, stability margin

# the physics replay (sim=pybullet), decimated from the physics rate to the motion's ticks
SIM_TF = (
    "/sim/tf",
    "foxglove.FrameTransforms",
)  # world -> sim/world -> sim/base_link -> sim/<link>
SIM_ROBOT = ("/sim/robot", "foxglove.SceneUpdate")  # link shapes locked to the sim/ frames, once
SIM_CONTACTS = ("/sim/contacts", "foxglove.SceneUpdate")  # simulated feet: in contact or not
SIM_METRICS = ("/sim/metrics", "quadnav.SimMetrics")  # torso error vs plan, contacts, forces

PLAN_TOPICS = (
    TF,
    JOINT_STATES,
    TERRAIN,
    BODY_PATH,
    FOOTSTEPS,
    START_GOAL,
    ROBOT,
    FEET,
    HEIGHT_MAP,
    COST_MAP,
    METRICS,
)
SIM_TOPICS = (SIM_TF, SIM_ROBOT, SIM_CONTACTS, SIM_METRICS)
ALL_TOPICS = PLAN_TOPICS + SIM_TOPICS

# ---- attachments -------------------------------------------------------------------------------
CONFIG_ATTACHMENT = "config.yaml"  # the composed config, as YAML
CONFIG_MEDIA_TYPE = "application/yaml"
PROFILE = ""  # no ROS profile: Foxglove's protobuf messages and quadnav's JSON ones

# ---- colours (r, g, b, a) -----------------------------------------------------------------------
# one colour per leg, limb order 1 FL, 2 FR, 3 BR, 4 BL (same as the figures)
LEG_COLORS = (
    (0.89, 0.10, 0.11, 1.0),
    (0.22, 0.49, 0.72, 1.0),
    (0.30, 0.69, 0.29, 1.0),
    (0.60, 0.31, 0.64, 1.0),
)
TERRAIN_COLOR = (0.62, 0.58, 0.52, 1.0)
OBSTACLE_COLOR = (0.45, 0.40, 0.35, 1.0)
PATH_COLOR = (1.0, 0.85, 0.0, 1.0)
LINK_COLOR = (0.75, 0.75, 0.80, 0.8)
STANCE_COLOR = (0.1, 0.8, 0.1, 1.0)
SWING_COLOR = (1.0, 0.5, 0.0, 1.0)
SIM_LINK_COLOR = (0.30, 0.55, 0.95, 0.5)  # the simulated robot: a translucent blue ghost
CONTACT_COLOR = (0.1, 0.8, 0.1, 1.0)  # simulated foot touching the world
NO_CONTACT_COLOR = (0.9, 0.1, 0.1, 1.0)  # simulated foot in the air

# ---- the /metrics schema ------------------------------------------------------------------------
_SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"
_FOUR_BOOLS = {"type": "array", "items": {"type": "boolean"}, "minItems": 4, "maxItems": 4}
METRICS_SCHEMA = {
    "$schema": _SCHEMA_DIALECT,
    "title": "quadnav.Metrics",
    "description": "Per-tick checks of the motion (one message per control tick)",
    "type": "object",
    "properties": {
        "timestamp": {
            "type": "object",
            "title": "time",
            "properties": {
                "sec": {"type": "integer", "minimum": 0},
                "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999},
            },
            "required": ["sec", "nsec"],
            "additionalProperties": False,
            "description": "Motion time of the tick (from 0 at the start of the motion)",
        },
        "tick": {"type": "integer", "minimum": 0, "description": "Control tick index"},
        "step": {"type": "integer", "description": "Footstep the tick belongs to"},
        "ik_ok": {"type": "boolean", "description": "Inverse kinematics reached every foot target"},
        "self_collision": {"type": "boolean", "description": "The robot is in self collision"},
        "env_collision": {"type": "boolean", "description": "The robot collides with the world"},
        "stability_margin": {
            "type": ["number", "null"],
            "description": "Metres from the CoM projection to the support polygon edge; "
            "negative = outside; null = unknown",
        },
        "stance": {**_FOUR_BOOLS, "description": "Feet on the ground, limbs 1..4"},
    },
    "required": [
        "timestamp",
        "tick",
        "step",
        "ik_ok",
        "self_collision",
        "env_collision",
        "stability_margin",
        "stance",
    ],
    "additionalProperties": False,
}


# ---- the /sim/metrics schema --------------------------------------------------------------------
_FOUR_NUMBERS = {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4}
SIM_METRICS_SCHEMA = {
    "$schema": _SCHEMA_DIALECT,
    "title": "quadnav.SimMetrics",
    "description": "The physics replay against the plan, one message per motion tick",
    "type": "object",
    "properties": {
        "timestamp": METRICS_SCHEMA["properties"]["timestamp"],
        "tick": {"type": "integer", "minimum": 0, "description": "Motion tick (planned pose's)"},
        "sample": {"type": "integer", "minimum": 0, "description": "Physics step index"},
        "torso_err_m": {
            "type": "number",
            "description": "Distance of the simulated torso from the planned one (m)",
        },
        "torso_err_xyz_m": {
            "type": "array",
            "items": {"type": "number"},
            "minItems": 3,
            "maxItems": 3,
            "description": "Simulated minus planned torso position x, y, z (m); "
            "only with the plan's motion",
        },
        "tilt_deg": {
            "type": "number",
            "description": "Angle between the simulated and planned torso z axes (degrees)",
        },
        "joint_err_rad": {
            "type": "number",
            "description": "Largest |measured - commanded| joint position (rad)",
        },
        "contacts": {**_FOUR_BOOLS, "description": "Simulated foot touches the world, limbs 1..4"},
        "planned_stance": {
            **_FOUR_BOOLS,
            "description": "Planned stance, limbs 1..4; only with the plan's motion",
        },
        "contact_force_n": {
            **_FOUR_NUMBERS,
            "description": "Normal contact force on each foot, limbs 1..4 (N)",
        },
        "body_contact_force_n": {
            "type": "number",
            "description": "Normal contact force on every link that is not a foot (N)",
        },
        "load_frac": {
            "type": "number",
            "description": "Total contact force over the robot's weight",
        },
    },
    "required": [
        "timestamp",
        "tick",
        "sample",
        "torso_err_m",
        "tilt_deg",
        "joint_err_rad",
        "contacts",
        "contact_force_n",
        "body_contact_force_n",
        "load_frac",
    ],
    "additionalProperties": False,
}

# the trace's own (non-Foxglove) schemas, by name
OWN_SCHEMAS = {METRICS[1]: METRICS_SCHEMA, SIM_METRICS[1]: SIM_METRICS_SCHEMA}


def own_schema_bytes(name: str) -> bytes | None:
    """The encoded schema of one of the trace's own schemas, or None for a Foxglove one."""
    schema = OWN_SCHEMAS.get(name)
    return None if schema is None else json.dumps(schema, separators=(",", ":")).encode()
