# @package _global_
# experiment=robustness_terraces: success rate against the terraces' step height. Each value
# is three equal steps up (and the same three down); the curve's x is the highest step of the
# list (quadnav.io.robustness). The seed places the blocks on the terraces.
#   quadnav experiment=robustness_terraces                        (4 step heights x 5 seeds)
#   quadnav experiment=robustness_terraces 'seed=range(20)'
trace:
  rate_hz: 10                    # a sweep keeps small traces
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: terraces
      world.step_heights: "[0.1,0.1,0.1],[0.2,0.2,0.2],[0.3,0.3,0.3],[0.4,0.4,0.4]"   # metres (0.10-0.40 each)
      seed: range(5)
  sweep:
    dir: results/sweeps/robustness_terraces
    subdir: ${hydra.job.override_dirname}   # named by the job's overrides: stable across re-runs
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:
      _target_: quadnav.app.progress.SweepReport
      robustness: world.step_heights   # robustness_world.step_heights.csv + one PNG per world (quadnav.io.robustness)
