"""The trace's topics, frame ids and its own schemas, in one place.

Anyone reading a ``trace.mcap`` (a Foxglove layout, a notebook, a test) finds here what
each topic holds. Frames are z-up, metres, quaternions xyzw.
"""

from __future__ import annotations

import json

# ---- frames ------------------------------------------------------------------------------------
WORLD_FRAME = "world"  # the fixed frame: the world's own coordinates
BASE_FRAME = "base_link"  # the torso; every link's frame is a child of it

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

ALL_TOPICS = (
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

# ---- attachments -------------------------------------------------------------------------------
CONFIG_ATTACHMENT = "config.yaml"  # the composed config, as YAML
CONFIG_MEDIA_TYPE = "application/yaml"
PROFILE = ""  # no ROS profile: plain JSON messages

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

# ---- the /metrics schema ------------------------------------------------------------------------
METRICS_SCHEMA = {
    "title": "quadnav.Metrics",
    "description": "Per-tick checks of the motion (one message per control tick)",
    "type": "object",
    "properties": {
        "timestamp": {
            "type": "object",
            "title": "time",
            "properties": {
                "sec": {"type": "integer", "minimum": 0},
                "nsec": {"type": "integer", "minimum": 0},
            },
            "description": "Motion time of the tick",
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
        "stance": {
            "type": "array",
            "items": {"type": "boolean"},
            "description": "Feet on the ground, limbs 1..4",
        },
    },
    "required": [
        "timestamp",
        "tick",
        "ik_ok",
        "self_collision",
        "env_collision",
        "stability_margin",
    ],
}


def metrics_schema_bytes() -> bytes:
    return json.dumps(METRICS_SCHEMA, separators=(",", ":")).encode()
