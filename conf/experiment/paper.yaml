# @package _global_
# experiment=paper: the report's table, read honestly. The report's worlds (flat, obstacle, and
# its kind of fractal hills) and quadnav's report-like worlds (blocks, terraces), each run with
# quadnav's defaults (preset=quadnav) and with the report's planners (preset=report_like), as one
# multirun sweep; then the table beside the report's own numbers:
#   quadnav experiment=paper            (add hydra/launcher=joblib to run the jobs in parallel)
# Jobs land in results/sweeps/paper/<overrides>; a re-run skips the finished ones (delete the
# folder, or set hydra.sweep.dir, to run them again). The sweep writes paper_table.md (the
# report's five columns and a source per row) and paper_table.csv (every column);
# results/paper_table.md and .csv are the committed copies.
trace:
  rate_hz: 10                    # small traces: the table needs none of the per-tick topics
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: flat,obstacle,fractal,blocks,terraces
      preset: quadnav,report_like
  sweep:
    dir: results/sweeps/paper
    subdir: ${hydra.job.override_dirname}   # named by the job's overrides: stable across re-runs
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:                            # quadnav-report --paper on the sweep when it ends
      _target_: quadnav.app.progress.SweepReport
      paper: true                      # the report's own numbers as rows beside ours
