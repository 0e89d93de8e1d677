"""A cache of stage outputs across runs and sweeps: maps and body paths, by content hash.

A sweep over the step planner's weights on one world builds the same maps and body path in
every job; with the cache they are built once. An entry is stored under the SHA-256 of what
made it, as canonical JSON: the world's, the stage's and the earlier stages' resolved
config, the seed, and quadnav's version *and source* (``source_digest``: every module's
bytes), so an edited planner never serves a stale path. Entries are quadnav pickles, read
through the safe unpickler; one that cannot be read is deleted and rebuilt, never trusted.

``root`` is a folder (default ``~/.cache/quadnav/stages``, the top-level ``cache`` key;
``cache=off`` disables it). It is kept under ``max_bytes`` (2 GiB): after each store the
least recently used entries go first (a hit refreshes an entry's time).
"""

from __future__ import annotations

import functools
import hashlib
import json
import logging
import os
from pathlib import Path
from typing import Any

from quadnav import __version__
from quadnav.errors import InputError
from quadnav.io import pickles

log = logging.getLogger(__name__)

PACKAGE_DIR = Path(__file__).resolve().parents[1]


@functools.cache
def source_digest() -> str:
    """SHA-256 over quadnav's own source files (path and bytes), computed once per process."""
    h = hashlib.sha256(__version__.encode())
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        h.update(str(path.relative_to(PACKAGE_DIR)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def content_key(stage: str, inputs: Any) -> str:
    """The cache key of ``stage`` made from ``inputs`` (JSON-able: configs, seeds, digests)."""
    text = json.dumps(
        {"stage": stage, "inputs": inputs, "quadnav": source_digest()},
        sort_keys=True,
        default=str,
    )
    return hashlib.sha256(text.encode()).hexdigest()


class StageCache:
    """Stage outputs on disk under ``root/<stage>/<key>.pkl``."""

    def __init__(self, root: str | Path, max_bytes: int = 2 * 2**30) -> None:
        self.root = Path(root).expanduser()
        self.max_bytes = int(max_bytes)

    def _path(self, stage: str, key: str) -> Path:
        return self.root / stage / f"{key}.pkl"

    def get(self, stage: str, key: str) -> Any | None:
        """The stored value, or None (missing, or unreadable: then it is deleted)."""
        path = self._path(stage, key)
        if not path.is_file():
            return None
        try:
            value = pickles.load(path, kind=f"cache:{stage}")
            os.utime(path)  # recently used: the last to be evicted
            return value
        except InputError as exc:
            log.warning("stage cache: %s is unusable, rebuilding it (%s)", path, exc)
            path.unlink(missing_ok=True)
            return None

    def put(self, stage: str, key: str, value: Any) -> None:
        """Store ``value``; a cache that cannot be written only costs the reuse."""
        path = self._path(stage, key)
        try:
            # a name of its own per process: two sweep workers may store the same entry
            tmp = path.with_name(f"{path.name}.{os.getpid()}")
            pickles.dump(value, tmp, kind=f"cache:{stage}")
            os.replace(tmp, path)
            self._evict()
        except OSError as exc:
            log.warning("stage cache: cannot store %s (%s)", path, exc)

    def _evict(self) -> None:
        """Delete the least recently used entries until the cache fits in ``max_bytes``."""
        entries = []
        for p in self.root.glob("*/*.pkl"):
            try:
                st = p.stat()
            except OSError:  # deleted by another worker meanwhile
                continue
            entries.append((st.st_mtime, st.st_size, p))
        total = sum(size for _, size, _ in entries)
        for _, size, p in sorted(entries):
            if total <= self.max_bytes:
                break
            p.unlink(missing_ok=True)
            total -= size
