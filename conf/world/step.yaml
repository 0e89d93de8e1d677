# A flat floor with one step up across the path (quadnav.world.step.StepWorld): known-answer edge.
_target_: quadnav.world.step.StepWorld
name: step               # world name in result rows
seed: ${seed}            # unused here (no randomness)
region: [0.0, 0.0, 4.0, 3.0]   # [xmin, ymin, xmax, ymax] of the maps (metres)
start: [0.8, 1.5, 0.0]   # torso start [x, y, yaw] (metres, radians)
goal: [3.2, 1.5, 0.0]    # torso goal [x, y, yaw], on top of the step
step_height: 0.1         # height of the step (metres, > 0)
step_x: null             # x of the step's edge (metres); null = region middle, off the cell lattice
