"""The MCAP trace: read back with the mcap reader, every schema present, partial runs readable.

Every trace a test here reads is decoded message by message: the Foxglove topics with the
protobuf schemas the file carries (which must be the Foxglove SDK's own), re-encoded to the
very bytes written; quadnav's own topics as JSON, each message valid against the JSON
Schema the file carries.
"""

from __future__ import annotations

import gc
import io
import json

import foxglove.messages
import jsonschema
import numpy as np
import pytest
import trimesh
from mcap.decoder import DecoderFactory as McapDecoderFactory
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory
from omegaconf import OmegaConf

from quadnav.app.runner import config_yaml
from quadnav.errors import ConfigError
from quadnav.io import trace_topics as T
from quadnav.io.trace import TraceIncomplete, write_trace
from quadnav.io.trace_options import TraceOptions
from tests.io.synthetic import SLOPE, StandInRobot, make_state

CFG = OmegaConf.create(
    {"seed": 3, "world": {"name": "ramp", "slope_deg": 5.7}, "hydra": {"x": "${now:%H}"}}
)
TEXT = config_yaml(CFG)  # what the runner attaches
EVERY = TraceOptions(rate_hz=None)  # every tick, so counts match the synthetic motion


class JsonDecoderFactory(McapDecoderFactory):
    """Decodes quadnav's own JSON topics, checking each message against its JSON Schema."""

    def decoder_for(self, message_encoding, schema):
        if message_encoding != "json" or schema is None or schema.encoding != "jsonschema":
            return None
        validator = jsonschema.Draft202012Validator(json.loads(schema.data))

        def decode(data: bytes) -> dict:
            message = json.loads(data)
            validator.validate(message)
            return message

        return decode


def read_trace(path):
    """(summary, {topic: [(log_time, decoded message)]}, attachments, metadata).

    Every message is decoded: a Foxglove topic's to its protobuf class (built from the
    schema in the file, ``mcap_protobuf``), which must encode back to the bytes written (so
    no byte went unread); one of quadnav's own topics to a dict valid against its schema.
    """
    with open(path, "rb") as f:
        reader = make_reader(f, decoder_factories=[ProtobufDecoderFactory(), JsonDecoderFactory()])
        summary = reader.get_summary()
        messages: dict[str, list] = {}
        for _, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            if channel.message_encoding == "protobuf":
                assert decoded.SerializeToString() == message.data, channel.topic
            messages.setdefault(channel.topic, []).append((message.log_time, decoded))
        f.seek(0)
        attachments = {a.name: a for a in make_reader(f).iter_attachments()}
        f.seek(0)
        metadata = {m.name: m.metadata for m in make_reader(f).iter_metadata()}
    n_read = sum(len(m) for m in messages.values())
    assert n_read == summary.statistics.message_count  # every message of every topic
    return summary, messages, attachments, metadata


def check_schemas(summary) -> None:
    """Every channel has its topic's schema: a Foxglove one exactly as the SDK ships it
    (protobuf), one of quadnav's own its JSON Schema."""
    expected = dict(T.ALL_TOPICS)
    for channel in summary.channels.values():
        schema = summary.schemas[channel.schema_id]
        assert schema.name == expected[channel.topic]
        if schema.name.startswith("foxglove."):
            sdk = getattr(foxglove.messages, schema.name.removeprefix("foxglove.")).get_schema()
            assert channel.message_encoding == "protobuf" and schema.encoding == "protobuf"
            assert (schema.name, schema.data) == (sdk.name, sdk.data)
        else:
            assert channel.message_encoding == "json" and schema.encoding == "jsonschema"
            body = json.loads(schema.data)
            assert body == T.OWN_SCHEMAS[schema.name] and body["title"] == schema.name
            jsonschema.Draft202012Validator.check_schema(body)


def xyz(v) -> tuple[float, ...]:
    return (v.x, v.y, v.z)


def test_full_trace_reads_back(tmp_path, full_state):
    path = write_trace(tmp_path / "trace.mcap", full_state, EVERY, TEXT)
    summary, msgs, attachments, metadata = read_trace(path)
    check_schemas(summary)
    assert set(msgs) == {t for t, _ in T.PLAN_TOPICS}
    motion = full_state.motion

    # one /joint_states, /tf, /metrics per tick, stamped with motion time from 0
    for topic in ("/joint_states", "/tf", "/metrics"):
        assert len(msgs[topic]) == motion.n_ticks
    tf_times = [t for t, _ in msgs["/tf"]]
    assert tf_times == sorted(tf_times)
    assert tf_times == [round(t * 1e9) for t in motion.times]
    stamp = msgs["/tf"][3][1].transforms[0].timestamp
    assert (stamp.seconds, stamp.nanos) == (0, 150_000_000)
    assert msgs["/metrics"][3][1]["timestamp"] == {"sec": 0, "nsec": 150_000_000}

    # world -> base_link -> every other link; the feet sit at the base state below the torso
    tf = msgs["/tf"][4][1].transforms
    assert [(x.parent_frame_id, x.child_frame_id) for x in tf] == [("world", "base_link")] + [
        ("base_link", f"foot{n}") for n in range(1, 5)
    ]
    assert tf[0].translation.x == pytest.approx(motion.torso[4, 0])
    assert tf[0].rotation.z == pytest.approx(motion.torso[4, 5])
    assert xyz(tf[1].translation) == pytest.approx((0.3, 0.2, -0.4))

    js = msgs["/joint_states"][2][1]
    assert [j.name for j in js.joints] == list(StandInRobot().joint_names)
    assert js.joints[0].position == pytest.approx(motion.joints[2, 0])
    assert js.timestamp.ToNanoseconds() == msgs["/tf"][2][0] == round(motion.times[2] * 1e9)

    metrics = [m for _, m in msgs["/metrics"]]
    assert [m["ik_ok"] for m in metrics].count(False) == 1 and metrics[5]["ik_ok"] is False
    assert sum(m["self_collision"] for m in metrics) == 2
    assert metrics[2]["stability_margin"] == pytest.approx(0.07)

    # the height map as a FLOAT32 `elevation` grid, corner at origin - half a cell
    grid = msgs["/map/height"][0][1]
    hm = full_state.maps.height
    (field,) = grid.fields
    assert (field.name, field.offset, field.type) == ("elevation", 0, 7)  # 7: FLOAT32
    assert (grid.column_count, grid.row_stride, grid.cell_stride) == (
        hm.shape[1],
        4 * hm.shape[1],
        4,
    )
    assert grid.cell_size.x == grid.cell_size.y == hm.resolution
    assert grid.pose.position.x == pytest.approx(hm.origin[0] - hm.resolution / 2)
    elevation = np.frombuffer(grid.data, "<f4").reshape(hm.shape)
    assert elevation[3, 20] == pytest.approx(SLOPE * hm.xs[20], abs=1e-6)
    cost = np.frombuffer(msgs["/map/cost"][0][1].data, "<f4").reshape(hm.shape)
    assert np.isnan(cost[0, 0]) and cost[35, 55] == 1.0

    # one entity per footstep (plus the four initial footholds); one per world mesh
    footsteps = msgs["/scene/footsteps"][0][1].entities
    assert sum(e.id.startswith("step/") for e in footsteps) == full_state.footsteps.n_steps
    assert {m.key: m.value for m in footsteps[0].metadata} == {"limb": "1", "label": "initial"}
    terrain = msgs["/scene/terrain"][0][1].entities
    assert len(terrain) == 2 and terrain[0].models[0].media_type == "model/stl"
    stl = trimesh.load(io.BytesIO(terrain[0].models[0].data), file_type="stl")
    assert len(stl.faces) == len(full_state.world.terrain[0].faces)
    path_pts = msgs["/scene/body_path"][0][1].entities[0].lines[0].points
    assert len(path_pts) == len(full_state.body_path.poses)
    robot = msgs["/scene/robot"][0][1].entities
    assert all(e.frame_locked for e in robot) and robot[0].frame_id == "base_link"
    feet = msgs["/scene/feet"][5][1].entities[0]
    assert [s.color.g > 0.5 for s in feet.spheres] == list(motion.stance[5])
    assert xyz(feet.spheres[0].pose.position) == pytest.approx(motion.feet[5, 0])

    # the composed config is attached (without Hydra's node); stamps are not wall time
    config = OmegaConf.create(attachments[T.CONFIG_ATTACHMENT].data.decode())
    assert config.seed == 3 and "hydra" not in config
    assert metadata["quadnav"]["world"] == "ramp"
    assert summary.statistics.message_end_time == round(motion.times[-1] * 1e9)


def test_trace_is_reproducible(tmp_path, full_state):
    a = write_trace(tmp_path / "a.mcap", full_state, EVERY, TEXT).read_bytes()
    b = write_trace(tmp_path / "b.mcap", full_state, EVERY, TEXT).read_bytes()
    assert a == b


@pytest.mark.parametrize(
    "parts",
    [
        (),
        ("world",),
        ("world", "robot", "maps"),
        ("world", "robot", "maps", "body"),
        ("world", "maps", "body", "steps"),
    ],
)
def test_partial_run_leaves_readable_trace(tmp_path, parts):
    state = make_state(*parts) if parts else make_state("none")
    path = write_trace(tmp_path / "trace.mcap", state, EVERY, TEXT)
    summary, msgs, attachments, _ = read_trace(path)
    check_schemas(summary)
    assert T.CONFIG_ATTACHMENT in attachments
    assert ("/map/height" in msgs) == ("maps" in parts)
    assert ("/scene/body_path" in msgs) == ("body" in parts)
    assert "/joint_states" not in msgs and "/tf" not in msgs


def test_motion_without_robot_still_moves_the_torso(tmp_path):
    state = make_state("maps", "motion")
    _, msgs, _, _ = read_trace(write_trace(tmp_path / "trace.mcap", state, EVERY))
    assert len(msgs["/joint_states"]) == state.motion.n_ticks
    assert all(len(m.transforms) == 1 for _, m in msgs["/tf"])


class FailingRobot(StandInRobot):
    """Forward kinematics breaks at tick 4 (as a crashed physics client would)."""

    def __init__(self) -> None:
        super().__init__()
        self.calls = 0

    def link_poses(self, torso, q):
        self.calls += 1
        if self.calls > 4:
            raise RuntimeError("physics client went away")
        return super().link_poses(torso, q)


def test_exception_mid_write_leaves_finished_trace(tmp_path, full_state):
    full_state.robot = FailingRobot()
    with pytest.raises(TraceIncomplete, match="motion: RuntimeError: physics client went away"):
        write_trace(tmp_path / "trace.mcap", full_state, EVERY, TEXT)
    summary, msgs, _, metadata = read_trace(tmp_path / "trace.mcap")
    check_schemas(summary)
    # forward kinematics runs in chunks of ticks, so the failing chunk's /tf is not written;
    # everything written before it (maps, scene) is kept
    assert len(msgs.get("/tf", [])) < full_state.motion.n_ticks
    assert "/map/height" in msgs and "/scene/footsteps" in msgs
    assert "physics client" in metadata["quadnav.errors"]["0"]
    assert not (tmp_path / "trace.mcap.tmp").exists()
    # the cyclic garbage collector, paused while a part is written, is back on
    assert gc.isenabled()


def test_trace_leaves_a_disabled_collector_disabled(tmp_path, full_state):
    gc.disable()
    try:
        write_trace(tmp_path / "trace.mcap", full_state, EVERY, TEXT)
        assert not gc.isenabled()
    finally:
        gc.enable()


def test_trace_rate_keeps_one_tick_in_k_and_the_last():
    every = TraceOptions(rate_hz=None)
    np.testing.assert_array_equal(every.ticks(5, 0.01), np.arange(5))
    ten = TraceOptions(rate_hz=10.0)
    np.testing.assert_array_equal(ten.ticks(101, 0.01), np.arange(0, 101, 10))
    np.testing.assert_array_equal(ten.ticks(95, 0.01), [*range(0, 95, 10), 94])
    np.testing.assert_array_equal(TraceOptions(rate_hz=1e3).ticks(4, 0.01), np.arange(4))
    assert TraceOptions.from_mapping({"rate_hz": None}) == every
    assert TraceOptions() == TraceOptions.from_mapping(None) == TraceOptions(20.0)
    with pytest.raises(ConfigError, match="trace.rate_hz=0"):
        TraceOptions.from_mapping({"rate_hz": 0})


def test_trace_rate_thins_the_per_tick_topics(tmp_path, full_state):
    n, dt = full_state.motion.n_ticks, full_state.motion.dt
    rate = 1.0 / (3 * dt)  # one tick in three
    write_trace(tmp_path / "all.mcap", full_state, EVERY, TEXT)
    slow = OmegaConf.merge(CFG, {"trace": {"rate_hz": rate}})
    write_trace(tmp_path / "slow.mcap", full_state, TraceOptions.from_mapping(slow.trace), TEXT)
    _, every, _, _ = read_trace(tmp_path / "all.mcap")
    _, thin, _, _ = read_trace(tmp_path / "slow.mcap")
    kept = len(TraceOptions(rate_hz=rate).ticks(n, dt))
    assert kept == len(range(0, n, 3)) + (0 if (n - 1) % 3 == 0 else 1) < n
    for topic in ("/tf", "/joint_states", "/metrics"):
        assert len(every[topic]) == n and len(thin[topic]) == kept, topic
    # the maps and the plan are written once either way; the last tick is kept
    assert len(thin["/map/height"]) == len(every["/map/height"])
    assert thin["/tf"][-1][0] == every["/tf"][-1][0]
