# A floor strewn with low blocks to step over and onto (quadnav.world.blocks.BlocksWorld), like
# the report's obstacle worlds. `world.seed=7` gives another layout; `world.density=1` a sparser one.
# At the default density no foot-wide strip of bare floor joins start and goal: every route
# steps over or onto blocks (tests/world/test_blocks.py).
_target_: quadnav.world.blocks.BlocksWorld
name: blocks             # world name in result rows
seed: ${seed}            # places and sizes the blocks; the same seed gives the same layout
region: [0.0, 0.0, 10.0, 4.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [1.5, 2.0, 0.0]   # torso start [x, y, yaw] (metres, radians), on bare floor
goal: [8.5, 2.0, 0.0]    # torso goal [x, y, yaw], on bare floor, 7 m from the start
density: 6.0             # blocks per square metre (of the region grown by 0.2 m: 275 blocks on 10 m x 4 m)
height: [0.10, 0.25]     # [min, max] block height (metres), drawn uniformly
length: [0.1, 0.9]       # [min, max] block length (metres), at a uniform random yaw
width: [0.1, 0.35]       # [min, max] block width (metres)
pose_clearance: 1.2      # no block within this of start and goal: feet at 0.91 m + foot + cost smoothing (metres)
