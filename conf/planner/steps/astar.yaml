# The report's step-sequence planner: A* over scatter-list foothold indices, section 2.5
# (quadnav.planning.steps.astar.AStarStepPlanner). A successor moves the next limb of the
# step order to a foothold near its desired foothold and pays
#   w_x (X_d - X)^2 + w_y (Y_d - Y)^2 + w_c C(X, Y) + w_stability max(0, stability_target_m - margin)
# (X along, Y across the desired torso heading); heuristic (Algorithm 7 shape) on the estimated torso:
#   w_h' sqrt(h_wx rem^2 + h_wyaw dyaw^2), rem = body path left (or h_wx dx^2 + h_wy dy^2 to the goal: heuristic=report)
_target_: quadnav.planning.steps.astar.AStarStepPlanner
dl: null                 # step distance dL along the body path (metres); null = the robot's step_length (robots/<name>/robot.yaml; robosimian: the report's 0.175)
phase_correction: true   # shift by dL (1 - m/4) for the m-th limb of a cycle so each foot steps dL (false: report's dL, steps settle at 8/5 dL)
turn_limit: true         # the desired heading turns at most dL / (farthest base-state foot's distance) per step from the torso's
                         # (robosimian: 11 deg): a body path's sharp turn or a turn on the spot is walked over several steps
                         # (false: the report's, the path's heading, which asks one step for a whole turn)
successor_radius: null   # candidate footholds within this of the desired one (metres); null = the robot's Reach.foot_radius
w_x: 20.0                # parabola weight of the error along the desired torso heading (per m^2)
w_y: 5.0                 # parabola weight of the error across it (per m^2): dodging sideways round a blocked foothold is cheaper than overshooting
w_c: 1.0                 # weight of the foothold cost map (normalised 0..1)
w_stability: 10.0        # weight of the support-margin hinge (per metre short of the target); 0 = the report
stability_target_m: null # support margins at or above this cost nothing (metres); null = the robot's stability_target (robosimian: 0.25, its square stance gives 0.30)
stability_point: support_centroid  # torso position during a swing: support_centroid (where the crawl puts it) or torso (mean of the feet)
w_h: 2.0                 # heuristic weight (per metre of path left): high enough that a good step lowers f (a fast, near-greedy search), low
                         # enough that overshooting the desired foothold does not pay (best overshoot ~ w_h / (8 w_x) m)
heuristic: path          # path = remaining body-path length from the torso's closest point; report = Algorithm 7's distance to the goal
h_step_cost: true        # add to w_h the typical step cost per metre (w_c x foothold cost near the path + grid rounding,
                         # 4 steps per dL): without it a costly terrain makes f grow along every branch and the search goes wide
h_cost_to_go: true       # ... as a local cost-to-go: the mean rate over the body path still ahead (each base-state foot's
                         # median foothold cost within its successor radius); false = the median near the whole path, everywhere
h_wx: 1.0                # heuristic / goal metric weight of x (per m^2; the path heuristic's weight of the remaining length)
h_wy: 1.0                # heuristic / goal metric weight of y (per m^2)
h_wyaw: 1.0              # heuristic / goal metric weight of yaw (per rad^2), wrapped to +-pi
goal_threshold: 0.1      # goal when the metric error of the estimated torso is below this
full_cycle_goal: true    # ... and only after whole cycles, so the robot ends standing square
max_height_diff_m: 0.45  # a foothold may differ from the terrain under the desired foothold by at most this (metres):
                         # a bound on the search only; what the limbs reach is the torso-shift check's (3-D reach).
                         # 0.3 refused every step onto a 0.35 m terrace, the desired foothold being just below it
w_shift: .inf            # a move the crawl cannot shift the torso for (no point of the staying feet's triangle,
                         # shrunk by the robot's support_margin, in all five range circles) costs this; .inf
                         # forbids it, 0 turns the check off (the report)
shift_reach_margin_m: 0.03 # that point must lie this far inside every range circle (metres): slack for the IK
shift_3d: true           # 3-D reach in that check: each range circle shrunk by its foot's height above the plane of the
                         # five feet (reach_model.effective_range_radius, the robot's vertical_range), as the gait does;
                         # false = circles at nominal height on flat ground (a foot 0.25 m below the others still fits)
shift_max_tilt_rad: 0.35 # the torso tilts this far towards the plane of its feet (radians, [0, pi/2)): the rest of the
                         # plane's tilt counts as vertical offset; keep it equal to gait.rotation.max_tilt_rad
limb_clearance_m: null   # a foothold is kept only when the limb standing there (shin, knee, ankle: the robot's
                         # limb underside, robot/limb_underside.py, at the torso's height and pitch over that foot)
                         # clears the terrain around it by this much (metres); a shin leans out over a block beside
                         # its foot, a rear knee drops over a riser as the torso pitches up. null = the robot's
                         # limb_clearance (robosimian 0.02 m; others scaled by nominal height); false turns it off
pose_check: true         # a step is kept only when some torso height serves it (planning/steps/pose_check.py): over
                         # the shift region's centre, tilted to the plane of the feet, every limb of the step's waypoint
                         # (the four feet, the landing, the swing's corners) inside its reach band by pose_slack_m and
                         # the torso and shoulders clear of the terrain, as the gait will ask (false: the report's)
pose_slack_m: null       # ... that far inside (metres); null = the robot's: 0.03 m at robosimian's 0.65 m nominal height,
                         # scaled by nominal height (the gait's own pose differs a little; every waypoint it left short
                         # of its band on terraces had < 0.03 m here)
max_start_snap_m: 0.2    # the start's base-state feet must have a foothold this close (metres)
max_expansions: 20000    # expansion budget; then status no_step_plan
max_time_s: 15.0         # budget of one plan in CPU seconds (the same on a loaded machine); then status no_step_plan.
                         # A terrace shorter than the robot took 2,200-7,900 expansions, 2.7-9.7 s here (3 of the
                         # terrain suite's 10 terraces) before commit_m; 0.9-1.8 s with it. Seeds 10-39: up to
                         # 18,600 expansions (17 s) where a plan was found in 20,000
expand_batch: 8          # once the search stalls (no progress along the path for 32 expansions), states popped (lowest f
                         # first) and expanded together: their successors are scored in one
                         # vectorised pass (1 = plain A*, one state at a time)
lazy_checks: true        # the costly rules (limb clearance, torso shift, torso pose) judge a successor only when the
                         # search pops it, not every one it scores (the same plans; false: every successor at once)
check_ahead: 2           # ... the next this many open entries popped and judged together (one vectorised pass)
inflate_after: 128       # once the search has made no progress along the path for this many expansions (a plateau of
                         # f: a terrace's descent, a gap between blocks), the heuristic's weight grows by
                         # inflate_factor, again after as many more, up to max_inflation (0 = plain A*, never)
inflate_factor: 1.5      # (> 1)
max_inflation: 8.0       # (>= 1; 4 planned 25 of the 30 terraces seeds 10-39 where 8 plans 27, both with commit_m)
commit_m: 0.5            # once the grown weight has got the search this far past where it stalled (metres along the
                         # body path), the weight returns to 1 and the open states behind that point wait in reserve
                         # (drawn on only if those ahead run out); 0 = the weight stays grown for the rest of the plan
stall_radius_scale: 1.5  # while the search has stalled (no progress for 32 expansions), successors come from this times
                         # the successor radius (>= 1; 1 = never wider): a rear foot below a riser reaches footholds
                         # further up the tread than the first ones, which the limb clearance refuses
