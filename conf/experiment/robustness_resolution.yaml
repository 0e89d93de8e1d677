# @package _global_
# experiment=robustness_resolution: success rate against the height map's cell size
# (heightmap.resolution, ray cast from the world: heightmap=trimesh). Each value is walked on
# each world with 5 seeds; the sweep ends with robustness_heightmap.resolution.csv and a PNG per
# world (success rate, clean walks only, with 95 % Wilson intervals).
#   quadnav experiment=robustness_resolution                      (4 worlds x 4 cell sizes x 5 seeds)
#   quadnav experiment=robustness_resolution 'seed=range(20)'
trial:
  obstacle_layout: random       # world=obstacle lays its boxes out from the seed (as terrain_suite)
trace:
  rate_hz: 10                    # a sweep keeps small traces
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: obstacle,blocks,terraces,fractal
      heightmap.resolution: 0.02,0.04,0.06,0.08   # metres per cell (0.02: the default)
      seed: range(5)
  sweep:
    dir: results/sweeps/robustness_resolution
    subdir: ${hydra.job.override_dirname}   # named by the job's overrides: stable across re-runs
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:
      _target_: quadnav.app.progress.SweepReport
      robustness: heightmap.resolution   # robustness_heightmap.resolution.csv + one PNG per world (quadnav.io.robustness)
