# A course like the DARPA Robotics Challenge's rough terrain (quadnav.world.cinder_blocks.CinderBlocksWorld),
# 2.4 m wide, walked along +x: floor, a ramp up onto a platform, two zigzag rows of low ridges,
# then a field of cinder blocks stacked 1-3 layers high (up to ~0.65 m) with tops tilted 15 deg
# in alternating directions. The seed jitters the tilts (world.tilt_jitter_deg).
_target_: quadnav.world.cinder_blocks.CinderBlocksWorld
name: cinder_blocks      # world name in result rows
seed: ${seed}            # jitters each cell's tilt; the same seed gives the same course
region: [0.0, 0.0, 10.4, 2.4]   # [xmin, ymin, xmax, ymax] of the maps (metres): the course is the region's width
start: [1.2, 1.2, 0.0]   # torso start [x, y, yaw] (metres, radians), on the floor before the ramp
goal: [9.2, 1.2, 0.0]    # torso goal [x, y, yaw], on the platform after the field, 8 m from the start
ramp_start: 2.4          # x where the ramp leaves the floor (metres)
ramp_slope_deg: 10.0     # the ramp's slope (degrees, in (0, 45)): 0.85 m long up to the platform
platform_height: 0.15    # height of the platform the ridges and blocks stand on (metres)
ridge_x: [3.75, 4.55]    # x of each zigzag row of ridges (metres)
ridge_height: 0.10       # height of a ridge (metres): 4x4 lumber
ridge_width: 0.09        # width of a ridge (metres): 4x4 lumber (3.5 in)
zigzag_depth: 0.4        # a zigzag row spans x .. x + this (metres)
zigzag_segments: 4       # straight pieces in a zigzag row across the course
field_start: 5.5         # x where the cinder-block field begins (metres; nudged off the cell lattice)
levels: [1, 2, 3, 3, 2, 1]   # layers of blocks in each row of cells along x (1-3): up, then down
columns: 6               # cells across the course (each 0.4 m: 2.4 m)
block_size: [0.40, 0.20, 0.15]   # cinder block [length (across), width (along), height] (metres): 16 x 8 x 6 in, rounded; two make a cell
tilt_deg: 15.0           # tilt of each cell's top (degrees), towards +x, +y, -x, -y in turn
tilt_jitter_deg: 2.0     # the seed changes each cell's tilt by up to this (degrees); 0 = exact
