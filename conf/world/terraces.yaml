# Terraces up and then down across the route, with a few low blocks on them
# (quadnav.world.terraces.TerracesWorld), like the report's step worlds.
# `world.step_heights=[0.1,0.2]` gives two steps up (0.1, then 0.2) and the same two down.
_target_: quadnav.world.terraces.TerracesWorld
name: terraces           # world name in result rows
seed: ${seed}            # places the blocks on the terraces; the same seed gives the same world
region: [0.0, 0.0, 11.0, 4.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [1.5, 2.0, 0.0]   # torso start [x, y, yaw] (metres, radians), on the floor before the terraces
goal: [9.5, 2.0, 0.0]    # torso goal [x, y, yaw], on the floor after them, 8 m from the start
step_heights: [0.15, 0.25, 0.35]   # rise of each step on the way up (metres, each 0.10-0.40); the way down repeats them in reverse
tread: 1.0               # depth of every terrace along the route (metres, >= 0.3)
first_edge: 3.0          # x of the first step's edge from the region's left side (metres; nudged off the cell lattice)
blocks_per_terrace: 2    # low blocks on each terrace (seeded, any yaw)
block_height: [0.10, 0.15]   # [min, max] block height (metres)
block_length: [0.1, 0.9]     # [min, max] block length (metres), as in world=blocks
block_width: [0.1, 0.35]     # [min, max] block width (metres)
edge_clearance: 0.1      # blocks stay this far from their terrace's edges (metres)
