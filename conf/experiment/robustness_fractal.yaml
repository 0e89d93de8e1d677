# @package _global_
# experiment=robustness_fractal: success rate against the fractal terrain's relief, as its
# median slope outside the pads (world.median_slope_deg; 14.5 is the report's terrain). The
# seed draws the terrain.
#   quadnav experiment=robustness_fractal                         (5 slopes x 5 seeds)
#   quadnav experiment=robustness_fractal 'seed=range(20)'
trace:
  rate_hz: 10                    # a sweep keeps small traces
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: fractal
      world.median_slope_deg: 5.0,10.0,14.5,20.0,25.0   # degrees
      seed: range(5)
  sweep:
    dir: results/sweeps/robustness_fractal
    subdir: ${hydra.job.override_dirname}   # named by the job's overrides: stable across re-runs
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:
      _target_: quadnav.app.progress.SweepReport
      robustness: world.median_slope_deg   # robustness_world.median_slope_deg.csv + one PNG per world (quadnav.io.robustness)
