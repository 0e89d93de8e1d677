"""Command-line entry points: ``quadnav`` (the Hydra app) and ``quadnav-report``.

Hydra is imported here and in ``quadnav.app.config`` only; the stages never see it.
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig

from quadnav.errors import MissingDependency, QuadnavError
from quadnav.io.results import NOT_FAILED
from quadnav.paths import CONF_DIR

log = logging.getLogger("quadnav")


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base="1.3")
def _app(cfg: DictConfig) -> dict | float | None:
    from quadnav.app.runner import run

    hc = HydraConfig.get()
    out_dir = Path(hc.runtime.output_dir)
    multirun = hc.mode == RunMode.MULTIRUN
    if cfg.get("tune") is not None:  # experiment=tune_steps: a job is a trial, returning a float
        from quadnav.app.tuning import trial

        return trial(cfg, out_dir)
    try:
        row = run(cfg, out_dir)
    except QuadnavError as exc:
        if multirun:  # the row is written; let the sweep go on
            log.error("%s: %s", out_dir, exc)
            return None
        _exit_on(exc)
    status = row.get("status")
    summary = f"quadnav: {row.get('world')}: {status}" + (
        f" ({row.get('message')})" if row.get("message") else ""
    )
    print(f"{summary} -> {out_dir}")
    if status not in NOT_FAILED and not row.get("skipped") and not multirun:
        sys.exit(1)
    return row


def main() -> None:
    """``quadnav [overrides...]``: check the overrides compose, then run the Hydra app."""
    from quadnav.app.overrides import check_overrides

    try:
        problem = check_overrides(sys.argv[1:])
    except MissingDependency as exc:
        _exit_on(exc)
    if problem:
        print(f"quadnav: error: {problem}", file=sys.stderr)
        sys.exit(2)
    _app()


def _exit_on(exc: QuadnavError) -> None:
    """One line on stderr; exit 3 for a missing package, 2 for bad input."""
    if isinstance(exc, MissingDependency):
        print(f"quadnav: missing dependency: {exc}", file=sys.stderr)
        sys.exit(3)
    print(f"quadnav: error: {exc}", file=sys.stderr)
    sys.exit(2)


def report_main(argv: list[str] | None = None) -> None:
    """``quadnav-report DIR... [--by KEY ...] [--out PATH] [--plots]``."""
    from quadnav.io.tables import main as tables_main

    try:
        sys.exit(tables_main(sys.argv[1:] if argv is None else argv))
    except QuadnavError as exc:
        print(f"quadnav-report: error: {exc}", file=sys.stderr)
        sys.exit(2)
