"""Configuration-space transitions with OMPL (the report's future work, section 2.6).

When the straight interpolation of a swing or a torso shift is in collision, the gait asks
for a collision-free path between the two (collision-free) end configurations in a box of
joint space, the validity checker being a callable around the collision backend. The
report built such a sampler but left it out because it found no paths; here the end
points are the gait's own IK solutions, so only the transition has to be found.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from quadnav.errors import ConfigError

PLANNERS = ("rrtconnect", "prm")
_SEEDED = False


class JointSpacePlanner:
    """Plans a path between two joint vectors inside ``[lower, upper]``.

    ``valid(x)`` returns True for a collision-free vector. ``plan`` returns ``(n, dim)``
    waypoints evenly spaced along the simplified path, start and goal included, or None
    when no exact solution was found within ``time_limit_s``.
    """

    def __init__(
        self,
        planner: str = "rrtconnect",
        time_limit_s: float = 0.5,
        resolution: float = 0.01,
        seed: int = 0,
    ) -> None:
        if planner not in PLANNERS:
            raise ConfigError(
                f"gait.cspace.planner={planner}: must be one of {', '.join(PLANNERS)}"
            )
        if not time_limit_s > 0:
            raise ConfigError(f"gait.cspace.time_limit_s={time_limit_s}: must be > 0 (seconds)")
        if not 0 < resolution < 1:
            raise ConfigError(
                f"gait.cspace.resolution={resolution}: must be in (0, 1) (fraction of the extent)"
            )
        self.planner = planner
        self.time_limit_s = float(time_limit_s)
        self.resolution = float(resolution)
        self.seed = int(seed)
        self.calls = 0
        self.solved = 0

    def plan(
        self,
        start: np.ndarray,
        goal: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
        valid: Callable[[np.ndarray], bool],
        n: int,
    ) -> np.ndarray | None:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou

        global _SEEDED
        ou.setLogLevel(ou.LOG_ERROR)
        if not _SEEDED:
            # OMPL takes one process-wide seed, before its first sampler is made
            ou.RNG.setSeed(self.seed + 1)
            _SEEDED = True
        self.calls += 1
        dim = len(start)
        lower = np.minimum(lower, np.minimum(start, goal))
        upper = np.maximum(upper, np.maximum(start, goal))
        space = ob.RealVectorStateSpace(dim)
        bounds = ob.RealVectorBounds(dim)
        for i in range(dim):
            bounds.setLow(i, float(lower[i]))
            bounds.setHigh(i, float(upper[i]))
        space.setBounds(bounds)
        setup = og.SimpleSetup(space)
        buf = np.empty(dim)

        def check(state) -> bool:
            for i in range(dim):
                buf[i] = state[i]
            return bool(valid(buf))

        setup.setStateValidityChecker(check)
        s0, s1 = space.allocState(), space.allocState()
        for i in range(dim):
            s0[i] = float(start[i])
            s1[i] = float(goal[i])
        setup.setStartAndGoalStates(s0, s1)
        info = setup.getSpaceInformation()
        info.setStateValidityCheckingResolution(self.resolution)
        setup.setPlanner(og.RRTConnect(info) if self.planner == "rrtconnect" else og.PRM(info))
        status = setup.solve(self.time_limit_s)
        if not status or not setup.haveExactSolutionPath():
            return None
        setup.simplifySolution()
        states = setup.getSolutionPath().getStates()
        path = np.array([[s[i] for i in range(dim)] for s in states])
        self.solved += 1
        return resample(path, n)


def resample(path: np.ndarray, n: int) -> np.ndarray:
    """``n`` points evenly spaced by arc length along a polyline ``(k, dim)``, ends kept."""
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0:
        return np.repeat(path[:1], n, axis=0)
    u = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(u, s, path[:, j]) for j in range(path.shape[1])])
