# @package _global_
# experiment=tune_steps: Hydra's Optuna sweeper over the step planner's weights (needs the extra:
# pip install ".[tune]"). One Hydra job is one trial: a weight setting run over the training set,
# tune.worlds x tune.seeds, every run a terrain-suite run (experiment=terrain_suite's layouts and
# poses; the maps and body paths come from the stage cache after the first trial). The job returns
#   objective = success_rate - tune.expansion_weight * median_step_expansions     (maximised)
# over its runs: success_rate counts clean walks only (`success`); the step search's expansions
# stand for its planning time, as they do not move with the machine's load (the rows' times are
# wall-clock: 4x apart on this shared 2-core machine for the same search). At 1e-6 a whole
# 20,000-expansion budget costs 0.02, less than one walk more in 24 runs: success first, planning
# effort as the tie-break (quadnav.io.tuning; the median step-plan time is reported beside it).
#   quadnav experiment=tune_steps tune.n_jobs=2                 (20 trials x 9 runs, then the check)
#   quadnav experiment=tune_steps hydra.sweeper.n_trials=40     (a longer study)
# When the trials end, the best weights and the defaults run on the held-out seeds (the terrain
# suite's own, 0-9: the training seeds are not among them) and tune_steps.md lands in the sweep
# directory (results/tune_steps.md is the committed copy); `python -m quadnav.app.tuning
# results/sweeps/tune_steps` runs that check again. Hydra's own optimization_results.yaml there has
# best_params and best_value; each trial's directory a trial.json and its runs.
defaults:
  - override /hydra/sweeper: optuna

tune:
  worlds: [blocks, terraces, flat]   # the training worlds: the suite's hard ones (the rest walk 100 %)
  seeds: [100, 101, 102]             # training seeds (layouts, poses), none of the held-out ones
  expansion_weight: 1.0e-6           # objective's weight of the median step expansions (per expansion)
  run_overrides: [experiment=terrain_suite]  # every run starts from these (then the job's overrides)
  n_jobs: 1                          # runs at once within a trial and in the held-out check (processes)
  held_out:
    worlds: ${tune.worlds}
    seeds: [0, 1, 2, 3, 4, 5]        # of the terrain suite's seeds 0-9
  defaults_on_training: true         # also score the defaults on the training runs (for scale)

hydra:
  mode: MULTIRUN
  sweeper:
    direction: maximize
    study_name: tune_steps
    storage: null                    # in memory; a re-run with the same sweep dir re-asks the same
                                     # (seeded) weights and their finished runs skip themselves
    n_trials: 20
    n_jobs: 1                        # trials per batch; >1 only with a parallel launcher
    sampler:
      seed: 0
      n_startup_trials: 8            # random trials before TPE models the objective
    params:                          # the weights that move the search (conf/planner/steps/astar.yaml)
      planner.steps.w_x: tag(log, interval(5.0, 80.0))      # along-heading foothold error (default 20)
      planner.steps.w_y: tag(log, interval(1.0, 20.0))      # across-heading error (default 5)
      planner.steps.w_c: tag(log, interval(0.25, 4.0))      # foothold cost map (default 1)
      planner.steps.w_stability: interval(0.0, 30.0)        # support-margin hinge (default 10)
      planner.steps.w_h: interval(1.0, 4.0)                 # heuristic weight: greed vs search width (default 2)
  sweep:
    dir: results/sweeps/tune_steps
  callbacks:
    progress:                        # one line per trial, and no exit 1 for a failed run (data here)
      _target_: quadnav.app.tuning.TrialProgress
    report:
      _target_: quadnav.app.tuning.TuneReport
