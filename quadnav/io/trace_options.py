"""TraceOptions: how much of the motion the trace keeps (the config's ``trace`` keys).

Apart from ``quadnav.io.trace`` so that the runner can check and pass it on without
importing mcap and its kin (they load when the trace is written).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from quadnav.validate import positive


@dataclass(frozen=True)
class TraceOptions:
    # the per-tick topics at this rate; None: every control tick (conf/config.yaml's default)
    rate_hz: float | None = 20.0

    def __post_init__(self) -> None:
        if self.rate_hz is not None:
            unit = "Hz, or null for every control tick"
            object.__setattr__(self, "rate_hz", positive(self.rate_hz, "trace.rate_hz", unit))

    @classmethod
    def from_mapping(cls, node: Mapping[str, Any] | None) -> TraceOptions:
        """The options of a ``trace`` node (absent keys: the defaults); ConfigError names a bad
        key."""
        if node is None or "rate_hz" not in node:
            return cls()
        return cls(node["rate_hz"])

    def ticks(self, n: int, dt: float) -> np.ndarray:
        """Indices of the ticks (``dt`` apart) to write: all of them, or one every
        ``1 / rate_hz`` seconds; the first and the last always."""
        if self.rate_hz is None or n == 0:
            return np.arange(n)
        stride = max(1, round(1.0 / (self.rate_hz * dt)))
        idx = np.arange(0, n, stride)
        return idx if idx[-1] == n - 1 else np.append(idx, n - 1)
