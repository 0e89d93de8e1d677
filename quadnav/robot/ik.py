"""The result of an inverse-kinematics solve."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class IKResult:
    q: np.ndarray  # joint vector, model joint order
    ok: bool  # every foot within tolerance and every joint within its limits
    residual: float  # worst foot position error (m) after the solve
    iterations: int = 0
