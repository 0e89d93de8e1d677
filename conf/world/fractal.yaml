# Seeded fBm rough terrain (quadnav.world.fractal.FractalWorld): `world.seed=7` gives another world.
_target_: quadnav.world.fractal.FractalWorld
name: fractal            # world name in result rows
seed: ${seed}            # noise seed; the same seed gives the same terrain
region: [0.0, 0.0, 10.0, 6.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [1.5, 3.0, 0.0]   # torso start [x, y, yaw] (metres, radians)
goal: [8.5, 3.0, 0.0]    # torso goal [x, y, yaw]
amplitude: 0.1           # largest |z| of the terrain (metres): rough but walkable
roughness: 0.5           # weight ratio of successive octaves, (0, 1]: higher = rougher
wavelength: 2.0          # wavelength of the first octave (metres)
octaves: 4               # noise layers, each half the wavelength of the previous
spacing: 0.05            # distance between mesh vertices (metres)
flatten_radius: 1.0      # terrain is flat (z = 0) within this distance of start and goal (metres)
flatten_blend: 0.5       # ... and blends smoothly into the noise over this distance (metres)
