# A horizontal plane at z = 0 (quadnav.world.flat.FlatWorld).
_target_: quadnav.world.flat.FlatWorld
name: flat               # world name in result rows
seed: ${seed}            # poses=random draws the start and goal from it (unused when fixed)
region: [0.0, 0.0, 10.0, 6.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [1.5, 3.0, 0.0]   # torso start [x, y, yaw] (metres, radians)
goal: [8.5, 3.0, 0.0]    # torso goal [x, y, yaw]
# fixed: the start and goal above; random: drawn from `seed` (start near the left end, goal
# near the right end, >= 7 m apart, any heading). experiment=terrain_suite sets trial.flat_poses=random.
poses: ${oc.select:trial.flat_poses,fixed}
