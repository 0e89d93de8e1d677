# The report's statically stable crawl (section 2.6): torso shift, then swing, per step.
_target_: quadnav.gait.crawl.CrawlGait
rate_hz: 100                 # control rate (ticks per second of motion)
step_height: null            # swing apex above the chord between the footholds (m); null = the robot's step_height (robosimian: the report's 0.12)
swing_height: apex           # apex: step_height is the swing's height; per_distance: a factor on the horizontal step distance D (apex = step_height x D, the report's code)
swing_duration_s: 1.0        # time a foot is in the air (s)
shift_speed: 0.25            # mean torso speed during a shift (m/s)
shift_min_duration_s: 0.4    # shortest torso shift (s)
max_rotation_rate: 0.5       # bound on the torso's angular speed, i.e. change per tick x rate (rad/s)
swing_clearance: 0.05        # the foot crosses this far above the terrain within its radius (m): it lifts straight up, crosses, sets straight down
max_step_height: 0.3         # ... but never lifts more than this above the higher foothold (m)
max_foot_tilt_rad: 0.6       # a foot normal to the ground tilts at most this (rad, 34 deg): on a block's edge the map's gradient is no
                             # surface a sole stands on (59 deg at a 0.23 m block's corner), the foot rests on the edge; null: unbounded (the report)
swing_min_phase: 0.15        # least share of a swing's time for each of lift, cross and lower (in (0, 1/3))
height_window: 0.2           # torso_height=terrain: torso height = mean terrain height within this radius, + nominal height (m)
contact_height: 0.01         # a foot rising straight off (or onto) its foothold is in stance while its sole is within this of the terrain within its radius (m)
torso_height: reach          # reach | terrain: each waypoint's height chosen with its attitude so every limb it serves is inside its reach band (reach_model), or the report's terrain under the torso + nominal height
height_span: null            # torso_height=reach: heights searched within the feet's mean height + nominal height +- this (m); null = 0.3 scaled by the nominal height / 0.65 (robosimian 0.3)
body_clearance: null         # ... the torso's and shoulders' shapes stay this far above the terrain near them (m), counted with the limbs' slack; null = robosimian's 0.05 scaled
height_weight: 4.0           # ... cost per m^2 of departure from that height, against metres of the limbs' reach slack
level_weight: 0.1            # ... cost per rad^2 of roll and pitch (a level torso when reach allows)
slack_target: null           # ... reach slack (m) each served limb (and the torso over the terrain) should keep: less costs its shortfall, more is worth nothing; null = robosimian's 0.1 scaled
fold_margin: null            # ... the reach band's folded end raised by this for the slack target, by half of it for the hard barrier (m): the IK still reaches where the thigh touches the torso; null = robosimian's 0.05 scaled
slack_scale: 0.01            # ... softness of that hinge (m)
torso_rotation: optimise     # optimise | fixed (fixed = roll = pitch = 0, yaw = heading: the report)
rotation:                    # the torso attitude's bounds (searched when torso_rotation=optimise)
  max_tilt_rad: 0.35         # roll and pitch bound (rad)
  max_yaw_offset_rad: 0.35   # yaw bound around the stance's heading (rad)
  max_change_rad: 0.2        # largest change of roll, pitch or yaw from one torso waypoint to the next (rad)
  vertical_range: null       # vertical foot offset (from the plane of the feet) at which a range circle of the support region shrinks to nothing (m); null = the robot's vertical_range (robosimian 0.25)
  smoothness: 0.5            # cost per rad^2 of change from the previous waypoint, against metres of the limbs' reach slack
cspace_planner: ompl         # ompl | none: plan a colliding swing or shift in configuration space
cspace:                      # the configuration-space planner (used when cspace_planner=ompl)
  planner: rrtconnect        # rrtconnect | prm
  time_limit_s: 0.5          # planning time per transition (s)
  resolution: 0.01           # collision-checking resolution along edges (fraction of the space's extent)
  seed: 0                    # OMPL's process-wide seed
check_collisions: true       # check every tick with the collision backend
com: torso                   # torso | links: the centre of mass used for the stability margin
settle: true                 # end with a shift of the torso over the final stance
max_replans: 10              # closed loop: a step whose motion is not clean (IK failure, collision, no stability
                             # margin) is undone and the rest re-planned from its stance with that move banned, at
                             # most this many times per walk (row column step_replans); 0 walks the plan open loop
