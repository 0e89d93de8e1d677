# A horizontal plane at z = 0 (quadnav.world.flat.FlatWorld).
_target_: quadnav.world.flat.FlatWorld
name: flat               # world name in result rows
seed: ${seed}            # random_poses draws the start and goal from it (unused otherwise)
region: [0.0, 0.0, 10.0, 6.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [1.5, 3.0, 0.0]   # torso start [x, y, yaw] (metres, radians)
goal: [8.5, 3.0, 0.0]    # torso goal [x, y, yaw]
# null: the start and goal above; {margin, min_distance, clearance}: drawn from `seed` instead
# (quadnav.world.poses). experiment=terrain_suite sets trial.flat_poses: 7 m apart, any heading.
random_poses: ${oc.select:trial.flat_poses,${oc.select:trial.poses,null}}
