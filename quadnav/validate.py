"""Shared checks of config values: one wording for every key, one place to change it.

Each returns the value converted (a float, an int, the chosen string) or raises
``ConfigError`` naming the key, the value and what it must be, e.g.
``heightmap.resolution='fine': must be a number > 0 (metres per cell)``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from quadnav.errors import ConfigError


def number(
    value: Any,
    key: str,
    *,
    gt: float | None = None,
    ge: float | None = None,
    le: float | None = None,
    lt: float | None = None,
    unit: str = "",
) -> float:
    """``value`` as a finite float within the given bounds."""
    bounds = [
        f"{op} {b:g}" for op, b in ((">", gt), (">=", ge), ("<=", le), ("<", lt)) if b is not None
    ]
    want = (
        "a number" + (" " + " and ".join(bounds) if bounds else "") + (f" ({unit})" if unit else "")
    )
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise ConfigError(f"{key}={value!r}: must be {want}")
    try:
        x = float(value)
    except ValueError:
        raise ConfigError(f"{key}={value!r}: must be {want}") from None
    ok = math.isfinite(x)
    ok = ok and (gt is None or x > gt) and (ge is None or x >= ge)
    ok = ok and (le is None or x <= le) and (lt is None or x < lt)
    if not ok:
        raise ConfigError(f"{key}={value!r}: must be {want}")
    return x


def positive(value: Any, key: str, unit: str = "") -> float:
    return number(value, key, gt=0.0, unit=unit)


def integer(value: Any, key: str, *, ge: int | None = None, le: int | None = None) -> int:
    """``value`` as an int (not a bool, not a float) within the given bounds."""
    bounds = [f"{op} {b}" for op, b in ((">=", ge), ("<=", le)) if b is not None]
    want = "an integer" + (" " + " and ".join(bounds) if bounds else "")
    ok = isinstance(value, int) and not isinstance(value, bool)
    ok = ok and (ge is None or value >= ge) and (le is None or value <= le)
    if not ok:
        raise ConfigError(f"{key}={value!r}: must be {want}")
    return int(value)


def one_of(value: Any, key: str, choices: Sequence[str]) -> str:
    if value not in choices:
        raise ConfigError(f"{key}={value!r}: must be one of {', '.join(map(str, choices))}")
    return str(value)


def grid_cells(
    extent: Sequence[float], step: float, key: str, limit: int, what: str = "the maps"
) -> int:
    """The number of cells of a grid of ``step`` over ``extent`` (x, y sizes), refused above
    ``limit`` with the count and the memory it would take, before anything is allocated."""
    cells = 1
    for size in extent:
        cells *= int(math.floor(size / step + 1e-9)) + 1
    if cells > limit:
        sizes = " x ".join(f"{s:g}" for s in extent)
        gib = cells * 100 / 2**30  # ~100 bytes per cell (maps: the chain that follows; a mesh)
        finest = math.sqrt(math.prod(extent) / limit)
        raise ConfigError(
            f"{key}={step:g}: a grid of {cells:.3g} cells over {sizes} m, about {gib:.1f} GiB "
            f"for {what}; at most {limit:.3g} cells (a {finest:.2g} m resolution or coarser)"
        )
    return cells
