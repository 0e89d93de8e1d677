# The report's high-level trajectory planner: A* over a torso (x, y, yaw) lattice, section 2.4
# (quadnav.planning.body.astar.AStarBodyPlanner). Step cost of entering state q:
#   w_g * (sum of the cost map under the four base-state feet at q + step_weight * |move|)
# with |move| = sqrt(w_x dx^2 + w_y dy^2 + w_yaw dyaw^2); heuristic w_h * the same metric to the goal.
_target_: quadnav.planning.body.astar.AStarBodyPlanner
dx: 0.1                  # lattice step in x (metres, > 0)
dy: 0.1                  # lattice step in y (metres, > 0)
dyaw_deg: 22.5           # lattice step in yaw (degrees); 360 / dyaw_deg must be a whole number
w_g: 1.0                 # travelling weight (report: 1.0)
w_h: 1.0                 # heuristic weight (report: 1.0); <= w_g * step_weight keeps A* optimal
w_x: 1.0                 # metric weight of x differences (per m^2)
w_y: 1.0                 # metric weight of y differences (per m^2)
w_yaw: 1.0               # metric weight of yaw differences (per rad^2), wrapped to +-pi
step_weight: 1.0         # step cost per unit of move length (the report's "step-cost")
goal_threshold: 0.25     # goal reached when the metric error is below this (>= half a lattice diagonal)
heuristic: auto          # report = Algorithm 3 only; terrain = max(Algorithm 3, 2-D Dijkstra bound);
                         # lattice = exact cost-to-go (3-D Dijkstra); auto = terrain, then lattice if slow
auto_expansions: 250     # heuristic=auto: expansions with the terrain bound before switching to lattice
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
w_crab: 2.0              # crabbing: each move also costs w_g * w_crab * its x-y length * sin^2(direction of travel
                         # - heading); walking backwards is free (sin^2); sideways costs 3x forwards; 0 = off
w_turn: 5.0              # turning: each move also costs w_g * w_turn * |yaw change| (per radian; a 22.5 deg turn ~ 2 m
                         # of travel): without it the heading wiggles with every cheaper foothold, and the step planner
                         # spreads wide where the stance turns 45 deg in 0.2 m; 0 = off (the metric's yaw term only)
max_expansions: 500000   # expansion budget; then status no_body_path
time_budget_s: 20.0      # wall-clock budget of one plan (seconds); then no_body_path (load-dependent:
                         # max_expansions is the reproducible limit)
max_lattice_states: 20000000  # refuse bigger lattices (memory: ~40 bytes per state)
lattice_bound_max_states: 3000000  # heuristic=lattice refuses, auto stays terrain above this many
                                   # states (the exact bound's graph: ~300 bytes per state)
