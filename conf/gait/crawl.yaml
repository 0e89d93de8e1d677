# The report's statically stable crawl (section 2.6): torso shift, then swing, per step.
_target_: quadnav.gait.crawl.CrawlGait
rate_hz: 100                 # control rate (ticks per second of motion)
step_height: null            # swing apex above the chord between the footholds (m); null = the robot's step_height (robosimian: the report's 0.12)
swing_duration_s: 1.0        # time a foot is in the air (s)
shift_speed: 0.25            # mean torso speed during a shift (m/s)
shift_min_duration_s: 0.4    # shortest torso shift (s)
max_rotation_rate: 0.5       # bound on the torso's angular speed, i.e. change per tick x rate (rad/s)
support_margin: null         # the support triangle is shrunk by this before the centroid is taken (m); null = the robot's support_margin (robosimian 0.05)
swing_clearance: 0.05        # the arc's apex is raised to clear the terrain under it by this (m)
max_step_height: 0.3         # ... but never above this apex (m)
height_window: 0.2           # torso height = mean terrain height within this radius, + nominal height (m)
contact_height: 0.01         # a swing foot lower than this above the terrain at lift-off/touch-down is in stance (m)
torso_rotation: optimise     # optimise | fixed (fixed = roll = pitch = 0, yaw = heading: the report)
rotation:                    # the torso rotation optimiser (used when torso_rotation=optimise)
  max_tilt_rad: 0.35         # roll and pitch bound (rad)
  max_yaw_offset_rad: 0.35   # yaw bound around the stance's heading (rad)
  max_change_rad: 0.2        # largest change of roll, pitch or yaw from one torso waypoint to the next (rad)
  vertical_range: null       # vertical foot offset at which a limb counts as out of range (m); null = the robot's vertical_range (robosimian 0.25)
  smoothness: 0.5            # weight of the squared change from the previous waypoint
cspace_planner: ompl         # ompl | none: plan a colliding swing or shift in configuration space
cspace:                      # the configuration-space planner (used when cspace_planner=ompl)
  planner: rrtconnect        # rrtconnect | prm
  time_limit_s: 0.5          # planning time per transition (s)
  resolution: 0.01           # collision-checking resolution along edges (fraction of the space's extent)
  seed: 0                    # OMPL's process-wide seed
check_collisions: true       # check every tick with the collision backend
com: torso                   # torso | links: the centre of mass used for the stability margin
settle: true                 # end with a shift of the torso over the final stance
