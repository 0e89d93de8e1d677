# @package _global_
# preset=report_like: the report's planners and crawl, with quadnav's additions off, so a table
# shows what each addition buys (experiment=paper runs both presets on every world).
gait:
  torso_rotation: fixed          # roll = pitch = 0, yaw = heading (the report)
  cspace_planner: none           # no configuration-space planner for colliding transitions
  max_replans: 0                 # open loop: the plan is walked as planned
  max_foot_tilt_rad: null        # feet normal to whatever the height map's gradient says
planner:
  body:
    heuristic: report            # Algorithm 3 only, not the exact cost-to-go
  steps:
    w_shift: 0                   # no torso-shift check
    w_stability: 0               # no stability term
    phase_correction: false      # desired footholds dL ahead of the mean of the feet
    turn_limit: false            # ... at the body path's heading, however sharp its turn
    heuristic: report            # Algorithm 7's distance to the goal
    h_step_cost: false           # ... with the plain heuristic weight
    limb_clearance_m: false      # footholds are not checked against the limbs standing on them
    pose_check: false            # no torso pose check (it needs the torso-shift check's region anyway)
    inflate_after: 0             # plain A*: the heuristic's weight never grows when the search stalls
    stall_radius_scale: 1.0      # ... and its successors never come from further away
