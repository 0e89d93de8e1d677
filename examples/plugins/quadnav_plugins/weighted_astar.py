"""Weighted A*: the built-in body planner with its heuristic inflated by ``epsilon``.

The built-in ``AStarBodyPlanner`` uses the heuristic ``w_h * h0`` where ``h0`` is a
consistent lower bound of the cost-to-go when ``w_h`` is admissible (the report's
``w_h = 1``). Weighted A* searches with ``epsilon * w_h * h0`` instead: the search runs
greedily towards the goal and expands far fewer states, and the path it returns costs at
most ``epsilon`` times the optimal lattice path's (the classic weighted-A* bound, which
holds without re-opening closed states because ``h0`` is consistent).

This is a plugin of the ``planner/body`` group: a subclass of a built-in planner that
changes one thing, selected with ``planner/body=weighted_astar`` (the YAML file in
``examples/plugins/conf``) or ``planner.body._target_=quadnav_plugins.WeightedAStarBodyPlanner``.
"""

from __future__ import annotations

import math

from quadnav.errors import ConfigError
from quadnav.planning.body.astar import AStarBodyPlanner


class WeightedAStarBodyPlanner(AStarBodyPlanner):
    """A* with the heuristic weight multiplied by ``epsilon`` (>= 1; 1 is the built-in A*).

    Takes every keyword of ``AStarBodyPlanner`` (``conf/planner/body/astar.yaml``) plus
    ``epsilon``; ``plan`` receives, returns and raises exactly what ``BodyPlanner.plan``
    does. The path cost is at most ``epsilon`` times the optimum when the base ``w_h`` is
    admissible (``w_h <= w_g * step_weight``, and ``<= 1`` with ``heuristic: terrain``).
    """

    def __init__(self, epsilon: float = 2.0, **params) -> None:
        try:
            eps = float(epsilon)
        except (TypeError, ValueError):
            eps = math.nan
        if not (math.isfinite(eps) and eps >= 1.0):
            raise ConfigError(
                f"planner.body.epsilon={epsilon}: must be a finite number >= 1 "
                "(1 = plain A*; the path costs at most epsilon times the optimum)"
            )
        super().__init__(**params)  # validates the A* keys, w_h included
        self.epsilon = eps
        # the parent's plan() reads cfg.w_h for the heuristic (both the report's and the
        # terrain bound), so inflating it here is the whole algorithmic change
        self.cfg.w_h = eps * self.cfg.w_h
