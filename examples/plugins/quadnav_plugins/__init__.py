"""Example quadnav plugins: each is a subclass of a quadnav base class plus one YAML file.

- ``WeightedAStarBodyPlanner`` (``planner/body=weighted_astar``): the built-in A* with its
  heuristic inflated by ``epsilon``, for fewer expansions at a bounded loss of path cost.
- ``ObstaclePenaltyCostModel`` (``costmap=obstacle_penalty``): the report's cost map plus a
  penalty that fades with the distance to tall obstacles, so paths keep clear of them.

The option files are in ``examples/plugins/conf`` (add them with
``hydra.searchpath=[file://examples/plugins/conf]``); see ``examples/plugins/README.md``.
"""

from quadnav_plugins.obstacle_penalty_cost import ObstaclePenaltyCostModel
from quadnav_plugins.weighted_astar import WeightedAStarBodyPlanner

__all__ = ["ObstaclePenaltyCostModel", "WeightedAStarBodyPlanner"]
