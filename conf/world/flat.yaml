# A horizontal plane at z = 0 (quadnav.world.flat.FlatWorld).
_target_: quadnav.world.flat.FlatWorld
name: flat               # world name in result rows
seed: ${seed}            # unused here (no randomness); kept so world.seed works on every world
region: [0.0, 0.0, 10.0, 6.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [1.5, 3.0, 0.0]   # torso start [x, y, yaw] (metres, radians)
goal: [8.5, 3.0, 0.0]    # torso goal [x, y, yaw]
