"""Traces and figures written by real runs of the pipeline (``quadnav.app.runner.run``)."""

from __future__ import annotations

import pytest

from tests.io.test_trace import check_schemas, read_trace

FAST = ["heightmap.resolution=0.1"]


def _run(cfg_factory, tmp_path, *overrides):
    from quadnav.app.runner import run

    out = tmp_path / "run"
    row = run(cfg_factory(*FAST, *overrides), out)
    return row, out


def _read(path):
    """The trace's summary and message count per topic, every message decoded (read_trace)."""
    summary, msgs, _, _ = read_trace(path)
    check_schemas(summary)
    return summary, {topic: len(messages) for topic, messages in msgs.items()}


def test_run_stopped_after_maps_leaves_trace_and_figure(cfg_factory, tmp_path):
    row, out = _run(cfg_factory, tmp_path, "world=ramp", "stop_after=maps")
    assert row["status"] == "stopped" and not row.get("output_errors")
    _, counts = _read(out / "trace.mcap")
    assert counts["/map/height"] == 1 and counts["/scene/terrain"] == 1
    assert "/joint_states" not in counts
    assert (out / "figures" / "cost_map.png").is_file()


@pytest.mark.slow
def test_full_run_trace_has_one_joint_state_per_tick(cfg_factory, tmp_path):
    row, out = _run(
        cfg_factory, tmp_path, "world=flat", "world.goal=[3.0,3.0,0.0]", "trace.rate_hz=null"
    )
    assert row["status"] == "ok", row["message"]
    assert not row.get("output_errors"), row.get("output_errors")
    summary, counts = _read(out / "trace.mcap")
    assert counts["/joint_states"] == row["n_ticks"] == counts["/tf"] == counts["/metrics"]
    for name in ("cost_map.png", "stability_margin.png", "foot_heights.png"):
        assert (out / "figures" / name).is_file()
