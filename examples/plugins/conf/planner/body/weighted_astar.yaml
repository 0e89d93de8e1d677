# Weighted A* body planner, an example plugin (quadnav_plugins.weighted_astar.WeightedAStarBodyPlanner):
# the built-in A* (planner/body=astar) with its heuristic multiplied by epsilon. Every key of
# astar.yaml is inherited (the defaults list below) and can be overridden as usual,
# e.g. planner.body.dx=0.2.
defaults:
  - astar                # quadnav's own conf/planner/body/astar.yaml, found on the search path
  - _self_

_target_: quadnav_plugins.weighted_astar.WeightedAStarBodyPlanner
epsilon: 2.0             # heuristic inflation (>= 1; 1 = plain A*): path cost <= epsilon * optimal
