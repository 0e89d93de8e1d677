# Seeded fBm rough terrain (quadnav.world.fractal.FractalWorld): `world.seed=7` gives another world.
# The default is the report's kind of terrain: about 1 m of relief over the walked region,
# median slope 14.5 deg, 95th percentile 25-30 deg (tests/world/test_fractal.py, seeds 0-5).
# The region is long and narrow like the report's walked region (8.5 m x 3 m): 8 m between
# the pads, 4 m wide so the 1.2 m wide robot has room to weave between hills.
# The gentle terrain of earlier versions (+-0.1 m, median slope 3 deg), exactly:
#   world=fractal world.median_slope_deg=null world.amplitude=0.1 world.wavelength=2.0
#   world.octaves=4 world.pad_height=0.0 world.flatten_blend=0.5
#   world.region=[0,0,10,6] world.start=[1.5,3,0] world.goal=[8.5,3,0]
_target_: quadnav.world.fractal.FractalWorld
name: fractal            # world name in result rows
seed: ${seed}            # noise seed; the same seed gives the same terrain
region: [0.0, 0.0, 11.0, 4.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [1.5, 2.0, 0.0]   # torso start [x, y, yaw] (metres, radians), on a flat pad
goal: [9.5, 2.0, 0.0]    # torso goal [x, y, yaw], on a flat pad, 8 m from the start
median_slope_deg: 14.5   # scale: the median slope outside the pads becomes this (degrees); null = use amplitude
amplitude: null          # scale instead: the largest |z| becomes this (metres); give exactly one of the two
roughness: 0.5           # weight ratio of successive octaves, (0, 1]: higher = rougher
wavelength: 4.0          # wavelength of the first octave (metres): sets the relief for a given slope
octaves: 5               # noise layers, each half the wavelength of the previous (shortest: 0.25 m)
spacing: 0.05            # distance between mesh vertices (metres)
flatten_radius: 1.0      # a flat pad within this distance of start and goal (robosimian's feet: 0.91 m) (metres)
flatten_blend: 1.0       # ... blending smoothly into the noise over this distance (metres)
pad_height: null         # height of the pads before scaling (metres); null = the noise's mean around each pose
# null: the start and goal above; {margin, min_distance, clearance}: drawn from `seed` instead
# (quadnav.world.poses), clear of the obstacles. experiment=random_trials sets trial.poses.
random_poses: ${oc.select:trial.poses,null}
