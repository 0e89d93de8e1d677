"""The trace of a real run decoded whole: every message of every topic, by its own schemas.

One run of the pipeline on a small flat world (real maps, plan, crawl and robot); a replay
record (the synthetic one of ``test_trace_sim``) is added to its state so that the
``/sim/...`` topics are in the file too. ``read_trace`` decodes each message: a Foxglove
topic's with the protobuf schema in the file (the Foxglove SDK's own, ``check_schemas``),
re-encoded to the very bytes written; a quadnav topic's as JSON valid against its schema.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
from pathlib import Path

import numpy as np
import pytest
from hydra.core.global_hydra import GlobalHydra

from quadnav.io import trace_topics as T
from quadnav.io.trace import sim_ticks, write_trace
from quadnav.io.trace_options import TraceOptions
from tests.io.test_trace import check_schemas, read_trace
from tests.io.test_trace_sim import synthetic_sim

REPO = Path(__file__).resolve().parents[2]
SMALL_FLAT = [
    "world=flat",
    "world.region=[0.0,0.0,3.5,2.5]",
    "world.start=[1.0,1.25,0.0]",
    "world.goal=[2.2,1.25,0.0]",
    "heightmap.resolution=0.1",
]


@pytest.fixture(scope="module")
def real_run(tmp_path_factory):
    """(run state, its trace with the replay topics added, the run's row)."""
    from quadnav.app.config import compose
    from quadnav.app.runner import config_yaml, run
    from quadnav.pipeline import RunState

    tmp = tmp_path_factory.mktemp("real_run")
    state = RunState()
    try:
        cfg = compose([f"hydra.run.dir={tmp / 'run'}", f"cache={tmp / 'cache'}", *SMALL_FLAT])
        row = run(cfg, tmp / "run", state=state)
    finally:
        GlobalHydra.instance().clear()
    assert row["status"] == "ok", row["message"]
    state.sim = {"sim_fell": False, "trace": synthetic_sim(state.motion)}
    path = write_trace(tmp / "trace.mcap", state, TraceOptions(), config_yaml(cfg))
    return state, path, row


def test_every_message_of_a_real_run_decodes(real_run):
    state, path, row = real_run
    summary, msgs, attachments, metadata = read_trace(path)  # asserts every message decoded
    check_schemas(summary)
    assert set(msgs) == {topic for topic, _ in T.ALL_TOPICS}
    assert T.CONFIG_ATTACHMENT in attachments and "quadnav.errors" not in metadata

    # the per-tick topics at 20 Hz (and the last tick), stamped with motion time from 0
    motion = state.motion
    ticks = TraceOptions().ticks(motion.n_ticks, motion.dt)
    stamps = [round(float(motion.times[k]) * 1e9) for k in ticks]
    for topic in ("/tf", "/joint_states", "/scene/feet", "/metrics"):
        assert [t for t, _ in msgs[topic]] == stamps, topic
    assert [m["tick"] for _, m in msgs["/metrics"]] == ticks.tolist()
    for (t, tf), (_, js) in zip(msgs["/tf"], msgs["/joint_states"], strict=True):
        assert {x.timestamp.ToNanoseconds() for x in tf.transforms} == {t}
        assert js.timestamp.ToNanoseconds() == t
        assert len(tf.transforms) == len(state.robot.link_names)
        assert [j.name for j in js.joints] == list(motion.joint_names)
    last = msgs["/tf"][-1][1].transforms[0].translation
    np.testing.assert_allclose([last.x, last.y, last.z], motion.torso[-1, :3])
    assert msgs["/metrics"][-1][1]["ik_ok"] and row["ik_failures"] == 0

    # the scene once; the replay one message per motion tick kept
    for topic in ("/map/height", "/map/cost", "/scene/terrain", "/scene/robot", "/sim/robot"):
        assert len(msgs[topic]) == 1, topic
    n_sim = len(sim_ticks(state.sim["trace"]["t"], motion.dt))  # one per motion tick
    n_sim = len(TraceOptions().ticks(n_sim, motion.dt))  # at 20 Hz
    assert len(msgs["/sim/tf"]) == len(msgs["/sim/metrics"]) == n_sim
    assert len(msgs["/sim/contacts"]) == n_sim
    grid = msgs["/map/height"][0][1]
    heights = np.frombuffer(grid.data, "<f4").reshape(-1, grid.column_count)
    assert heights.shape == state.maps.height.shape
    np.testing.assert_allclose(heights, state.maps.height.data, atol=1e-6)  # flat: z = 0


def _readme_snippet() -> str:
    """The Python block under "Reading it in Python" in results/README.md, as written."""
    text = (REPO / "results" / "README.md").read_text()
    section = text[text.index("Reading it in Python") :]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_readme_snippet_reads_the_trace(real_run, tmp_path):
    state, path, _ = real_run
    (tmp_path / "trace.mcap").write_bytes(path.read_bytes())
    out = io.StringIO()
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        with contextlib.redirect_stdout(out):
            exec(compile(_readme_snippet(), "results/README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    lines = out.getvalue().splitlines()
    n = len(TraceOptions().ticks(state.motion.n_ticks, state.motion.dt))
    assert len(lines) == 2 * n  # /tf's torso, then /metrics' margin, per tick kept
    t, x, y, z = map(float, lines[n - 1].split())
    np.testing.assert_allclose([t, x, y, z], [state.motion.times[-1], *state.motion.torso[-1, :3]])
    t, margin = map(float, lines[-1].split())
    assert margin == pytest.approx(state.motion.stability_margin[-1])
