# The report's cost map plus a penalty near tall obstacles, an example plugin
# (quadnav_plugins.obstacle_penalty_cost.ObstaclePenaltyCostModel):
#   cost = clip(report cost + penalty_weight * max(1 - d / penalty_radius_m, 0), 0, 1)
# with d the distance (metres) to the nearest cell rising more than obstacle_height_m above
# the lowest height within ground_window_m. Every key of report.yaml is inherited.
defaults:
  - report               # quadnav's own conf/costmap/report.yaml, found on the search path
  - _self_

_target_: quadnav_plugins.obstacle_penalty_cost.ObstaclePenaltyCostModel
obstacle_height_m: 0.15  # a cell this far (metres) above the local ground is an obstacle (0.08 m platforms are not)
ground_window_m: 0.5     # side of the square (metres) whose lowest height is the local ground
penalty_radius_m: 0.5    # the penalty fades linearly to 0 at this distance from an obstacle (metres)
penalty_weight: 0.5      # penalty on an obstacle cell (normalised cost units; the cost is clipped to 1)
