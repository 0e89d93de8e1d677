"""Sweep progress on the terminal: jobs done / total and failures so far.

A Hydra callback, registered in ``conf/config.yaml``::

    hydra:
      callbacks:
        progress:
          _target_: quadnav.app.progress.SweepProgress

``on_multirun_start`` (in the launching process) counts the jobs from the sweep's
overrides and ``hydra.sweeper.params`` and writes the total to ``.progress.json`` in the
sweep directory. ``on_job_end`` runs wherever the job ran (in-process for the basic
launcher, in a worker for joblib or submitit), so it counts finished jobs from the files
every job leaves behind, the ``result.json`` in each run directory, rather than from
in-memory state: the count is right with any launcher and for a re-started sweep whose
completed jobs skip themselves.
"""

from __future__ import annotations

import contextlib
import json
import logging
import math
import sys
import time
from pathlib import Path
from typing import Any

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.experimental.callback import Callback
from omegaconf import DictConfig

from quadnav.io.results import NOT_FAILED, RESULT_FILE

log = logging.getLogger("quadnav.app.progress")

STATE_FILE = ".progress.json"


def count_jobs(
    task_overrides: list[str], sweeper_params: dict[str, Any] | None = None
) -> int | None:
    """Number of jobs the basic sweeper makes: the product of each swept key's values.

    ``sweeper_params`` (``hydra.sweeper.params``) applies where the command line does not
    set the same key. Returns None when a sweep cannot be counted (e.g. an optimiser sweeper).
    """
    parser = OverridesParser.create()
    sizes: dict[str, int] = {}
    try:
        for key, value in (sweeper_params or {}).items():
            sizes[key] = _size(parser.parse_override(f"{key}={value}"))
        for ov in parser.parse_overrides(list(task_overrides)):
            sizes[ov.get_key_element()] = _size(ov)
    except Exception:  # not a basic-sweeper override: no total, progress still counts jobs done
        return None
    return math.prod(sizes.values()) if sizes else 1


def _size(override) -> int:
    return len(list(override.sweep_iterator())) if override.is_sweep_override() else 1


def sweep_status(sweep_dir: Path) -> tuple[int, int]:
    """(finished jobs, failed jobs) from the complete result.json files below ``sweep_dir``."""
    rows = _rows(sweep_dir)
    done = [r for r in rows.values() if r.get("complete")]
    return len(done), sum(r.get("status") not in NOT_FAILED for r in done)


def sweep_failures(sweep_dir: Path) -> dict[str, str]:
    """Run directory (relative to ``sweep_dir``) -> status of every job that did not succeed.

    For a sweep that has ended: an incomplete row (an error, an interrupted job) is a
    failure too, since nothing will finish it now.
    """
    return {
        name: str(row.get("status"))
        for name, row in sorted(_rows(sweep_dir).items())
        if row.get("status") not in NOT_FAILED or not row.get("complete")
    }


def _rows(sweep_dir: Path) -> dict[str, dict]:
    rows = {}
    for path in sweep_dir.rglob(RESULT_FILE):
        try:
            row = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        if isinstance(row, dict):
            rows[str(path.parent.relative_to(sweep_dir))] = row
    return rows


class SweepProgress(Callback):
    """Prints ``[sweep] 3/30 jobs done, 1 failed`` after every job of a multirun, and at the
    end which jobs failed (then the sweep exits 1)."""

    def __init__(self, stream: str = "stderr") -> None:
        self.stream = stream

    def _print(self, text: str) -> None:
        print(text, file=sys.stderr if self.stream == "stderr" else sys.stdout, flush=True)

    def on_multirun_start(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        params = config.hydra.get("sweeper", {}).get("params") or {}
        total = count_jobs(
            list(config.hydra.overrides.task), {str(k): str(v) for k, v in params.items()}
        )
        sweep_dir.mkdir(parents=True, exist_ok=True)
        state = {"total": total, "started": time.time(), "argv": sys.argv[1:]}
        (sweep_dir / STATE_FILE).write_text(json.dumps(state))
        done, failed = sweep_status(sweep_dir)
        already = f", {done} already complete (they skip themselves)" if done else ""
        self._print(f"[sweep] {sweep_dir}: {total if total is not None else '?'} jobs{already}")

    def on_job_end(self, config: DictConfig, job_return: Any, **kwargs: Any) -> None:
        if "MULTIRUN" not in str(config.get("hydra", {}).get("mode")):
            return
        sweep_dir = Path(config.hydra.sweep.dir)
        self._print(f"[sweep] {self._line(sweep_dir)} (last: job {config.hydra.job.num})")

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        """The last line of a sweep; exit 1 when any job failed, naming them.

        Hydra calls the end callbacks in reverse order, so this one (the first registered,
        in conf/config.yaml) runs after an experiment's report: the table is written first.
        """
        sweep_dir = Path(config.hydra.sweep.dir)
        self._print(f"[sweep] finished: {self._line(sweep_dir)} -> quadnav-report {sweep_dir}")
        failures = sweep_failures(sweep_dir)
        if failures:
            listed = ", ".join(f"{name} ({status})" for name, status in failures.items())
            self._print(f"[sweep] {len(failures)} job(s) did not succeed: {listed}")
            sys.exit(1)

    @staticmethod
    def _line(sweep_dir: Path) -> str:
        total = None
        with contextlib.suppress(OSError, ValueError):
            total = json.loads((sweep_dir / STATE_FILE).read_text()).get("total")
        done, failed = sweep_status(sweep_dir)
        return f"{done}/{total if total is not None else '?'} jobs done, {failed} failed"


class SweepReport(Callback):
    """Runs ``quadnav-report`` on the sweep directory when a multirun ends ("then the table")."""

    def __init__(
        self,
        by: list[str] | None = None,
        with_report: bool = False,
        plots: bool = False,
        suite: bool = False,
        paper: bool = False,
        robustness: str | None = None,
    ) -> None:
        self.by = list(by or [])
        self.with_report = with_report
        self.plots = plots
        self.suite = suite
        self.paper = paper
        self.robustness = robustness  # a swept key: success-rate curves (quadnav.io.robustness)

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        from quadnav.io.tables import main as report

        argv = [str(config.hydra.sweep.dir)]
        if self.by:
            argv += ["--by", *self.by]
        argv += ["--with-report"] * self.with_report + ["--plots"] * self.plots
        argv += ["--suite"] * self.suite + ["--paper"] * self.paper
        argv += ["--robustness", self.robustness] if self.robustness else []
        try:
            report(argv)
        except Exception as exc:  # the sweep's results are on disk; the table can be made again
            log.warning("quadnav-report %s failed: %s", " ".join(argv), exc)
