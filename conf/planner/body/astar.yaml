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
max_height_spread_m: 0.3 # the four feet's heights may differ by at most this (metres; null = off)
body_clearance_m: 0.3    # ground under the torso (centre, halfway to each foot) may rise at most this above
                         # the feet's mean height (metres; null = off, the report's behaviour)
max_expansions: 500000   # expansion budget; then status no_body_path
time_budget_s: 20.0      # wall-clock budget of one plan (seconds); then no_body_path (load-dependent:
                         # max_expansions is the reproducible limit)
max_lattice_states: 20000000  # refuse bigger lattices (memory: ~40 bytes per state)
lattice_bound_max_states: 3000000  # heuristic=lattice refuses, auto stays terrain above this many
                                   # states (the exact bound's graph: ~300 bytes per state)
