# The body path by OMPL, the sampling-based peer of the report's A*
# (quadnav.planning.body.ompl_planner.OmplBodyPlanner): SE(2) over the world region, the A*'s
# validity test, and an objective integrating the A*'s state cost along the path.
_target_: quadnav.planning.body.ompl_planner.OmplBodyPlanner
planner: RRTConnect      # RRTConnect (first solution), RRTstar, PRMstar or BITstar (optimise for time_limit_s)
                         # (PRMstar only with objective=path_length: it costs paths in a second thread, which
                         # cannot call the Python state cost while solve() holds Python's lock)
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
foot_slack_m: 0.1        # a foot's cost is the cheapest cost map cell within this (metres; a square): the step planner
                         # moves feet to cheap footholds nearby, and a 0.12 m keep-out band along a block face must
                         # not block every lattice row of states crossing it; 0 = the cost at the foot (the report)
max_height_spread_m: null # the four feet's heights may differ by at most this (metres; null = off: an absolute
                         # spread refuses a 15 deg ramp, 0.36-0.48 m; the relief rules below are relative)
body_clearance_m: 0.4    # ground under the torso (centre, halfway to each foot) may rise at most this above the plane
                         # of the feet there (metres; null = off, the report's behaviour). Robosimian's torso box is
                         # 0.25 m tall, its underside 0.525 m above the feet at nominal height: 0.4 leaves 0.125 m.
                         # 0.3 refused straddling world=terraces' 1 m top tread (0.35 m above the feet on both sides)
max_leg_offset_m: 0.15   # reach test at the crawl's torso height: the most stretched limb may be at most this
                         # far (metres) off its nominal height, given the feet's plane, its twist and
                         # torso_tilt_deg (robosimian: reach_model.effective_range_radius shrinks its 0.30 m range circles
                         # to 0.24 m at 0.15 m off, 0 at its vertical_range 0.25 m); null = off
torso_tilt_deg: 15.0     # the crawl's torso follows the feet's plane up to this tilt (degrees, [0, 90)); the
                         # rest of a steeper plane's tilt is taken up by the limbs in height (the gait's max_tilt_rad
                         # is 0.35 = 20 deg: 5 deg kept in hand, as the body lattice sees the feet coarsely)
w_side_slope: 2.0        # cost per tan^2 of the feet's plane's roll across the heading (a 20 deg side slope:
                         # 0.26 per state, ~2.6 m of flat travel per metre); 0 = off
w_roughness: 1.0         # cost of the reach test's limb offset, per max_leg_offset_m (0..1 per state); 0 = off
