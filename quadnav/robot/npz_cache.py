"""The robot's sampled tables on disk: one ``.npz`` per table, never trusted when unreadable.

The reach, the limbs' undersides and the reach bands are sampled from the model (seconds
each) and kept in ``reach_cache_dir``, keyed by the robot's digest and each table's version.
"""

from __future__ import annotations

import logging
import os
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import TypeVar

import numpy as np

log = logging.getLogger(__name__)

T = TypeVar("T")
# what np.load and a reader raise on a truncated, foreign or stale file
UNREADABLE = (OSError, KeyError, ValueError, EOFError, zipfile.BadZipFile)


def read_npz(path: Path | None, parse: Callable[[np.lib.npyio.NpzFile], T], what: str) -> T | None:
    """``parse`` of the file at ``path``; None when there is no file or it is unreadable
    (then the caller samples the table again)."""
    if path is None or not path.exists():
        return None
    try:
        with np.load(path) as data:
            return parse(data)
    except UNREADABLE as exc:
        log.warning("ignoring unreadable %s cache %s: %s", what, path, exc)
        return None


def write_npz(path: Path | None, arrays: dict[str, np.ndarray], what: str) -> None:
    """Write ``arrays`` to ``path`` atomically (a temporary file per process: a sweep's
    workers race here); a read-only home logs a warning and does not stop the run."""
    if path is None:
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp.npz")
        np.savez(tmp, **arrays)
        tmp.replace(path)
    except OSError as exc:
        log.warning("could not cache %s in %s: %s", what, path, exc)
