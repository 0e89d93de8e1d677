# @package _global_
# experiment=robustness_blocks: success rate against the blocks world's block density
# (world.density, blocks per square metre; the seed lays the blocks out). One of the three
# terrain-difficulty sweeps (robustness_terraces: step height, robustness_fractal: relief):
# each world has its own difficulty key, so each is its own sweep.
#   quadnav experiment=robustness_blocks                          (5 densities x 5 seeds)
#   quadnav experiment=robustness_blocks 'seed=range(20)'
trace:
  rate_hz: 10                    # a sweep keeps small traces
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: blocks
      world.density: 1.0,2.0,4.0,6.0,8.0   # blocks per square metre (6: the default)
      seed: range(5)
  sweep:
    dir: results/sweeps/robustness_blocks
    subdir: ${hydra.job.override_dirname}   # named by the job's overrides: stable across re-runs
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:
      _target_: quadnav.app.progress.SweepReport
      robustness: world.density   # robustness_world.density.csv + one PNG per world (quadnav.io.robustness)
