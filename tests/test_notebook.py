"""examples/quickstart.ipynb: executed for real in a Jupyter kernel, and stored executed.

The notebook is the Python API's tutorial (issue 18, part 5): it runs a world, shows the
run's figures, reads its trace and compares two body planners. Executing it here (nbclient
starts an ipykernel, exactly as Jupyter does) catches an API change that breaks it; the
second test keeps the committed file executed and small, as the README promises.
"""

from __future__ import annotations

import nbformat
import pytest
from nbclient import NotebookClient

from quadnav.paths import REPO_ROOT

NOTEBOOK = REPO_ROOT / "examples" / "quickstart.ipynb"
MAX_BYTES = 300_000  # a few small PNGs and tables; full-size figures would be ~100 kB each


def _outputs(nb, kind: str) -> list[str]:
    """Every output of ``kind`` (a MIME type, or "stream"), in cell order."""
    found = []
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            if kind == "stream" and out.output_type == "stream":
                found.append(out.text)
            elif kind in out.get("data", {}):
                found.append(out.data[kind])
    return found


@pytest.mark.slow
def test_quickstart_notebook_executes(tmp_path, monkeypatch):
    monkeypatch.setenv("OMP_NUM_THREADS", "1")  # the kernel inherits it: 2 cores, shared
    nb = nbformat.read(NOTEBOOK, as_version=4)
    for cell in nb.cells:  # the stored outputs must not count: only what runs now
        if cell.cell_type == "code":
            cell.outputs = []
    # any cell that raises fails here (CellExecutionError names the cell and the error)
    client = NotebookClient(
        nb, timeout=180, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()

    text = "\n".join(_outputs(nb, "text/plain") + _outputs(nb, "stream"))
    assert "('ok', True, " in text  # the step world walked cleanly
    assert len(_outputs(nb, "image/png")) == 2  # the cost map and the stability margin
    assert "cost_map.png" in text
    # the trace's summary, its /metrics table and a decoded protobuf /tf message
    assert "foxglove.FrameTransforms" in text and "quadnav.Metrics" in text
    assert "('world', 'base_link', 0.8, 1.5)" in text  # the step world's start pose
    # both planners walked: the comparison table has a row each
    table = next(t for t in _outputs(nb, "text/plain") if "planner_body" in t)
    assert "astar" in table and "ompl" in table and table.count(" ok ") == 2


def test_stored_notebook_is_executed_and_small():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(c.outputs for c in code), "run it and save it with its outputs"
    assert not [o for c in code for o in c.outputs if o.output_type == "error"]
    assert NOTEBOOK.stat().st_size < MAX_BYTES
