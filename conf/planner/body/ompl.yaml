# The body path by OMPL, the sampling-based peer of the report's A*
# (quadnav.planning.body.ompl_planner.OmplBodyPlanner): SE(2) over the world region, the A*'s
# validity test, and an objective integrating the A*'s state cost along the path.
_target_: quadnav.planning.body.ompl_planner.OmplBodyPlanner
planner: RRTConnect      # RRTConnect (first solution), RRTstar, PRMstar or BITstar (optimise for time_limit_s)
time_limit_s: 1.0        # planning time limit (seconds); no exact solution by then = no_body_path
objective: state_cost    # state_cost = w_g * (foot cost / reference_step_m + step_weight) per metre; path_length
simplify: true           # run OMPL's path simplifier on the solution
simplify_time_s: 0.0     # simplifier time limit (seconds); 0 = until it stops improving, the only reproducible choice
reference_step_m: 0.1    # the path is interpolated to about this spacing (metres; the A* lattice step)
check_resolution_m: 0.02 # motions are validity-checked every this many metres
seed: ${seed}            # OMPL's RNG seed (reproducible plans)
w_g: 1.0                 # travelling weight (as astar)
step_weight: 1.0         # step cost per unit of move length (as astar)
w_x: 1.0                 # metric weight of x differences (per m^2), for the reported path cost
w_y: 1.0                 # metric weight of y differences (per m^2)
w_yaw: 1.0               # metric weight of yaw differences (per rad^2)
cost_threshold: 0.9      # a foot over a cost above this (normalised, 0..1) is untraversable
max_height_spread_m: 0.3 # the four feet's heights may differ by at most this (metres; null = off)
body_clearance_m: 0.3    # ground under the torso (centre, halfway to each foot) may rise at most this above
                         # the feet's mean height (metres; null = off, the report's behaviour)
