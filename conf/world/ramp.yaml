# A tilted plane through the region's centre (quadnav.world.ramp.RampWorld): known-answer slopes.
_target_: quadnav.world.ramp.RampWorld
name: ramp               # world name in result rows
seed: ${seed}            # unused here (no randomness)
region: [0.0, 0.0, 4.0, 3.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [0.8, 1.5, 0.0]   # torso start [x, y, yaw] (metres, radians)
goal: [3.2, 1.5, 0.0]    # torso goal [x, y, yaw]
slope_deg: 10.0          # inclination of the plane (degrees, in (-90, 90))
yaw_deg: 0.0             # heading the plane rises towards (degrees; 0 = +x)
