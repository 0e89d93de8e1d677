# @package _global_
# experiment=random_trials: the report's "future testing" (section 3): many trials, each with a
# random start, goal and heading and a random world (fractal terrain and obstacle layouts
# are seeded by `seed`). Trial i uses seed=i, so every trial can be re-run on its own:
#   quadnav experiment=random_trials                        (20 trials per world type)
#   quadnav experiment=random_trials 'seed=range(100)'      (100)
# The table then gives, per world type, the success rate and each metric's mean and std.
# Poses are drawn without looking at obstacles: a pose on a box is a trial that ends
# invalid_start / invalid_goal, and counts as a failure, as it would for a user.
trial:
  margin: 1.0                    # poses at least this far inside world.region (metres)
  min_distance: 3.0              # start and goal at least this far apart (metres)
world:
  start: ${trial_pose:start,${seed},${world.region},${trial.margin},${trial.min_distance}}
  goal: ${trial_pose:goal,${seed},${world.region},${trial.margin},${trial.min_distance}}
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
    trial_resolvers:             # registers ${trial_pose:...} wherever a job runs
      _target_: quadnav.trials.TrialResolvers
    report:
      _target_: quadnav.progress.SweepReport
      by: [world]                # success rate and the metrics' distribution per world type
