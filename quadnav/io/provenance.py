"""Where a result came from: config choices, overrides, seed, git commit, package version."""

from __future__ import annotations

import functools
import platform
import subprocess
from typing import Any

from quadnav import __version__
from quadnav.paths import REPO_ROOT


@functools.cache
def git_commit() -> str | None:
    """The checkout's commit (with ``-dirty`` when it has uncommitted changes), or None."""
    if not (REPO_ROOT / ".git").exists():
        return None
    try:
        sha = subprocess.run(
            ["git", "-C", str(REPO_ROOT), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "-C", str(REPO_ROOT), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{sha}-dirty" if dirty else sha


def provenance(choices: dict[str, str], overrides: list[str], seed: int) -> dict[str, Any]:
    return {
        "choices": dict(choices),
        "overrides": list(overrides),
        "seed": seed,
        "git_commit": git_commit(),
        "quadnav_version": __version__,
        "python": platform.python_version(),
        "machine": f"{platform.system()} {platform.machine()}",
    }
