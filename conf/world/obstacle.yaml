# A floor with two tall boxes and a low platform (quadnav.world.obstacle.ObstacleWorld).
# box_a stands across the straight start -> goal line; the way around it is >= 2.5 m wide.
_target_: quadnav.world.obstacle.ObstacleWorld
name: obstacle           # world name in result rows
seed: ${seed}            # places the boxes when layout=random (unused when fixed)
region: [0.0, 0.0, 10.0, 6.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [1.5, 3.0, 0.0]   # torso start [x, y, yaw] (metres, radians)
goal: [8.5, 3.0, 0.0]    # torso goal [x, y, yaw]
# fixed: the boxes at their centres below; random: their sizes placed from `seed` (box_a
# across the start -> goal line, the gaps and clearances below). experiment=random_trials
# sets trial.obstacle_layout=random; `world.layout=random` works on its own too.
layout: ${oc.select:trial.obstacle_layout,fixed}
gap: 2.5                 # layout=random: tall boxes this far apart, and box_a this far from one region edge (m)
pose_clearance: 1.0      # layout=random: every box this far from start and goal (robot footprint, m)
walkable_height: 0.3     # boxes up to this tall are walkable platforms, not obstacles to keep apart (m)
boxes:                   # name: {centre: [x, y], size: [sx, sy, sz]} (metres), standing on z = 0
  box_a: {centre: [4.0, 2.6], size: [1.5, 1.5, 0.8]}      # too wide to straddle, too tall to step on
  box_b: {centre: [8.0, 0.9], size: [1.5, 1.5, 0.8]}
  platform: {centre: [6.0, 4.3], size: [2.0, 1.4, 0.08]}  # low: the robot can walk onto it
# null: the start and goal above; {margin, min_distance, clearance}: drawn from `seed` instead
# (quadnav.world.poses), clear of the obstacles. experiment=random_trials sets trial.poses.
random_poses: ${oc.select:trial.poses,null}
