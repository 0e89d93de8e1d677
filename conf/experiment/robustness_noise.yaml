# @package _global_
# experiment=robustness_noise: success rate against the point-cloud range noise. The height map
# is sensed by the simulated depth camera (heightmap=pointcloud) with Gaussian range noise of
# heightmap.noise_sigma metres; each value is walked on each world with 5 seeds (layouts). The
# sweep ends with robustness_heightmap.noise_sigma.csv and a PNG per world in the sweep
# directory: the success rate (clean walks only) against sigma with 95 % Wilson intervals.
#   quadnav experiment=robustness_noise                           (4 worlds x 5 sigmas x 5 seeds)
#   quadnav experiment=robustness_noise 'seed=range(20)'          (tighter intervals)
#   OMP_NUM_THREADS=1 quadnav experiment=robustness_noise hydra/launcher=joblib hydra.launcher.n_jobs=2
# The other robustness sweeps: robustness_resolution, robustness_blocks, robustness_terraces,
# robustness_fractal (results/README.md, "Robustness curves").
defaults:
  - override /heightmap: pointcloud
trial:
  obstacle_layout: random       # world=obstacle lays its boxes out from the seed (as terrain_suite)
trace:
  rate_hz: 10                    # a sweep keeps small traces
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: obstacle,blocks,terraces,fractal
      heightmap.noise_sigma: 0.0,0.005,0.01,0.02,0.04   # metres of range noise (0.04: the start pose already fails)
      seed: range(5)
  sweep:
    dir: results/sweeps/robustness_noise
    subdir: ${hydra.job.override_dirname}   # named by the job's overrides: stable across re-runs
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:
      _target_: quadnav.app.progress.SweepReport
      robustness: heightmap.noise_sigma   # robustness_heightmap.noise_sigma.csv + one PNG per world (quadnav.io.robustness)
