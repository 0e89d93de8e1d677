# @package _global_
# experiment=random_trials: the report's "future testing" (section 3): many trials, each with a
# random start, goal and heading and a random world (fractal terrain and obstacle layouts
# are seeded by `seed`). Trial i uses seed=i, so every trial can be re-run on its own:
#   quadnav experiment=random_trials                        (20 trials per world type)
#   quadnav experiment=random_trials 'seed=range(100)'      (100)
# The table then gives, per world type, the success rate and each metric's mean and std.
# Poses stand clear of the world's obstacles; the obstacle world lays its boxes out from the
# seed around them (world.layout=random, see quadnav.world.obstacle). Both are plain, seeded
# steps of the world stage (world.random_poses, quadnav.world.poses).
trial:
  poses:                         # each world's random_poses (conf/world/*.yaml read trial.poses)
    margin: 1.0                  # poses at least this far inside world.region (metres)
    min_distance: 3.0            # start and goal at least this far apart (metres)
    clearance: 1.0               # poses this far from every obstacle footprint: robosimian's feet lie 0.91 m from its centre, plus the 0.05 m foot (metres)
  obstacle_layout: random        # world=obstacle places its boxes from the seed (fixed: the built-in layout)
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: fractal,obstacle    # random terrain and random obstacle layouts
      seed: range(20)            # trial seeds: poses, terrain and everything random
  sweep:
    dir: results/sweeps/random_trials
    subdir: ${hydra.job.override_dirname}
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:
      _target_: quadnav.app.progress.SweepReport
      by: [world]                # success rate and the metrics' distribution per world type
