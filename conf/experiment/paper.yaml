# @package _global_
# experiment=paper: the report's three worlds with the report's parameters (the defaults),
# as one multirun sweep, then the table beside the report's own numbers:
#   quadnav experiment=paper            (add hydra/launcher=joblib to run the worlds in parallel)
# Jobs land in results/sweeps/paper/world=<name>; a re-run skips the finished ones
# (delete the folder, or set hydra.sweep.dir, to run them again).
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: flat,obstacle,fractal     # the report's worlds (section 3)
  sweep:
    dir: results/sweeps/paper
    subdir: ${hydra.job.override_dirname}   # named by the job's overrides: stable across re-runs
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:                            # quadnav-report on the sweep when it ends
      _target_: quadnav.progress.SweepReport
      with_report: true                # the report's own numbers as rows beside ours
