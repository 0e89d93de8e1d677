# @package _global_
# experiment=terrain_suite: the project's headline number. The full pipeline on every built-in
# world of the report's terrain classes, 10 seeds each; the seed changes the layout or terrain
# (on flat, the start and goal). One row per world: success rate (clean walks only), counts of
# each failure status, median and 95th-percentile time of each stage, IK-failure ticks and
# collision seconds summed over the runs:
#   quadnav experiment=terrain_suite                                    (60 runs)
#   OMP_NUM_THREADS=1 quadnav experiment=terrain_suite hydra/launcher=joblib hydra.launcher.n_jobs=2
#   quadnav experiment=terrain_suite sim=pybullet 'seed=range(2)' hydra.sweep.dir=results/sweeps/terrain_suite_sim
# (the last: every world replayed in physics, the judge of a kinematic walk). The table lands in
# the sweep directory as terrain_suite.md; results/terrain_suite.md is the committed copy.
trial:
  obstacle_layout: random        # world=obstacle lays its boxes out from the seed
  flat_poses:                    # world=flat draws its start and goal from the seed (world.random_poses)
    margin: 1.0                  # at least this far inside the region (metres)
    min_distance: 7.0            # at least this far apart, like every other world's (metres)
    clearance: 0.0               # (a plane has no obstacles)
trace:
  rate_hz: 10                    # a sweep keeps small traces (60 runs)
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: flat,obstacle,blocks,terraces,fractal,cinder_blocks
      seed: range(10)
  sweep:
    dir: results/sweeps/terrain_suite
    subdir: ${hydra.job.override_dirname}
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:
      _target_: quadnav.app.progress.SweepReport
      suite: true                # the terrain-suite table (terrain_suite.md), not the plain one
