# quadnav's primary config: one option per pluggable stage (see README.md, "Config groups").
# `quadnav` with no arguments runs the whole pipeline on the flat world.
defaults:
  - world: flat
  - robot: robosimian
  - heightmap: trimesh
  - costmap: report
  - planner/body: astar
  - planner/steps: astar
  - gait: crawl
  - collision: pybullet
  - sim: none
  - _self_
  - preset: quadnav      # quadnav | report_like (quadnav's additions off)
  - experiment: null

# seeds everything random (fractal worlds take world.seed, which defaults to this)
seed: 0

# the scatter list of candidate footholds (report section 2.3)
scatter:
  granularity: 0.1   # metres between candidate footholds
  max_cost: 0.9      # footholds above this (normalised) cost are left out

# a run reaches the goal when the final torso is this close to it (metres)
goal_tolerance_m: 0.2

# stop the pipeline after a stage: world, robot, maps, body, steps, motion, sim (null = all)
stop_after: null

# the MCAP trace (trace.mcap)
trace:
  rate_hz: 20        # the per-tick topics (/tf, joints, feet, metrics, /sim/...) at this rate (Hz);
                     # null = every control tick (100 Hz: ~58 MB for a flat run, 20 Hz: about a fifth)

hydra:
  job:
    name: quadnav  # the app's name in --help and its log file (quadnav.log), not the module's
    chdir: false
  callbacks:
    progress:  # "jobs done / total, failures so far" on the terminal during sweeps
      _target_: quadnav.progress.SweepProgress
  run:
    # sub-second part, so two runs started in the same second do not share a directory
    dir: results/runs/${now:%Y-%m-%d}/${now:%H-%M-%S.%f}_${hydra.runtime.choices.world}
  sweep:
    dir: results/sweeps/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
