"""Trace-writing benchmark: seconds to write ``trace.mcap`` and its size, on a real run.

    PYTHONPATH=. python benchmarks/bench_trace.py [--baseline REV] [--repeats 5]
        [--state state.pkl] [overrides ...]

Runs the pipeline once (the default run, ``quadnav`` on ``world=flat``, unless overrides
are given; ``--state`` keeps the run's ``RunState`` in a pickle and reuses it next time),
then writes its trace ``--repeats`` times with today's writer. With ``--baseline REV`` the
trace writer of git revision REV (``quadnav/io/trace.py`` and the modules it imports from
``quadnav/io``, loaded from ``git show`` into a package of their own) writes the same state
in the same process, the two taking turns, so the ratio is measured on the same machine
at the same moment (this machine's speed drifts). Prints the median and the best of each
(wall and this process's CPU time, the steadier on a shared machine) and
their ratios; the config attachment is left out of both.
"""

from __future__ import annotations

import argparse
import importlib.util
import pickle
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from quadnav.io.trace import write_trace  # noqa: E402
from quadnav.io.trace_options import TraceOptions  # noqa: E402

_IMPORT = re.compile(r"quadnav\.io(?:\.(\w+)| import (\w+)(?: as \w+)?)")


def baseline_writer(rev: str, into: Path):
    """``write_trace`` of revision ``rev``: its trace.py and every quadnav.io module it
    imports, loaded as a package ``trace_baseline`` (the current quadnav for the rest)."""
    pkg = into / "trace_baseline"
    pkg.mkdir(parents=True, exist_ok=True)
    (pkg / "__init__.py").write_text("")
    todo, done = ["trace"], set()
    while todo:
        name = todo.pop()
        if name in done:
            continue
        done.add(name)
        text = subprocess.run(
            ["git", "show", f"{rev}:quadnav/io/{name}.py"],
            cwd=REPO,
            check=True,
            capture_output=True,
            text=True,
        ).stdout
        for sub, mod in _IMPORT.findall(text):
            todo.append(sub or mod)
        text = text.replace("from quadnav.io.", "from trace_baseline.").replace(
            "from quadnav.io import", "from trace_baseline import"
        )
        (pkg / f"{name}.py").write_text(text)
    sys.path.insert(0, str(into))
    spec = importlib.util.find_spec("trace_baseline.trace")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module.write_trace


def run_state(overrides: list[str], cache: Path | None):
    """The ``RunState`` of one run of the pipeline (from ``cache`` when it exists)."""
    if cache is not None and cache.exists():
        return pickle.loads(cache.read_bytes())
    from quadnav.app.config import compose
    from quadnav.app.runner import run
    from quadnav.pipeline import RunState

    state = RunState()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        cfg = compose([f"hydra.run.dir={out}", f"cache={Path(tmp) / 'cache'}", *overrides])
        row = run(cfg, out, skip_complete=False, state=state)
    print(f"run: status {row['status']}, {row.get('n_ticks')} ticks", flush=True)
    if cache is not None:
        cache.write_bytes(pickle.dumps(state))
    return state


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", help="git revision whose trace writer to compare with")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--state", type=Path, help="pickle of the run's state (made if missing)")
    ap.add_argument("overrides", nargs="*")
    args = ap.parse_args()
    state = run_state(args.overrides, args.state)
    options = TraceOptions.from_mapping(None)
    with tempfile.TemporaryDirectory() as tmp:
        writers = {"now": write_trace}
        if args.baseline:
            writers = {"baseline": baseline_writer(args.baseline, Path(tmp)), **writers}
        times: dict[str, list[float]] = {name: [] for name in writers}
        cpu: dict[str, list[float]] = {name: [] for name in writers}
        sizes: dict[str, int] = {}
        for _ in range(args.repeats):
            for name, write in writers.items():  # taking turns: the same moment for both
                path = Path(tmp) / f"{name}.mcap"
                start, start_cpu = time.perf_counter(), time.process_time()
                write(path, state, options)
                times[name].append(time.perf_counter() - start)
                cpu[name].append(time.process_time() - start_cpu)
                sizes[name] = path.stat().st_size
    med = statistics.median
    for name, ts in times.items():
        print(
            f"{name:>8}: wall median {med(ts):.3f} s, best {min(ts):.3f} s; "
            f"cpu median {med(cpu[name]):.3f} s, best {min(cpu[name]):.3f} s; "
            f"{sizes[name] / 1e6:.2f} MB ({len(ts)} writes)"
        )
    if args.baseline:
        now, base = times["now"], times["baseline"]
        now_cpu, base_cpu = cpu["now"], cpu["baseline"]
        print(
            f"   now / baseline: wall {med(now) / med(base):.2f} (median), "
            f"{min(now) / min(base):.2f} (best); cpu {med(now_cpu) / med(base_cpu):.2f} "
            f"(median), {min(now_cpu) / min(base_cpu):.2f} (best); "
            f"size {sizes['now'] / sizes['baseline']:.2f}"
        )


if __name__ == "__main__":
    main()
