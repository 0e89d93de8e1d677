# quadnav's primary config: one option per pluggable stage (see README.md, "Config groups").
# `quadnav` with no arguments runs the whole pipeline on the flat world.
defaults:
  - world: flat
  - robot: robosimian
  - heightmap: trimesh
  - costmap: report
  - planner/body: astar
  - planner/steps: astar
  - gait: crawl
  - collision: pybullet
  - sim: none
  - _self_
  - preset: quadnav      # quadnav | report_like (quadnav's additions off)
  - experiment: null

# seeds everything random (fractal worlds take world.seed, which defaults to this)
seed: 0

# the scatter list of candidate footholds (report section 2.3)
scatter:
  granularity: null  # metres between candidate footholds; null = the robot's foothold_spacing
                     # (robosimian 0.1 m; others 0.1 m scaled by nominal height / 0.65)
  max_cost: 0.9      # footholds above this (normalised) cost are left out

# a run reaches the goal when the final torso is this close to it (metres)
goal_tolerance_m: 0.2

# stop the pipeline after a stage: world, robot, maps, body, steps, motion, sim (null = all)
stop_after: null

# maps and body paths reused across runs and sweeps, stored by a hash of what made them
# (their configs, the seed, quadnav's source): a folder, or off
cache: ~/.cache/quadnav/stages

# plan.pkl holds the body path and the footsteps; true adds the whole motion (every tick:
# ~13 MB per 5 minutes of walking; the trace has it at trace.rate_hz either way)
save_motion: false

# the MCAP trace (trace.mcap)
trace:
  rate_hz: 20        # the per-tick topics (/tf, joints, feet, metrics, /sim/...) at this rate (Hz);
                     # null = every control tick (100 Hz: ~58 MB for a flat run, 20 Hz: about a fifth)

hydra:
  help:  # `quadnav --help`: what the app does first, then Hydra's groups and the config
    header: |
      quadnav: plan and walk a quadruped (robosimian by default) across a world. One run:
      height map -> foothold cost map -> body path (A* over x, y, yaw) -> footstep plan (A*)
      -> crawl gait with full-body IK and collision checks -> optional physics replay,
      written to a run directory (maps/*.pkl, plan.pkl, trace.mcap, figures/, result.json).

        quadnav                                    the flat world, every default
        quadnav world=blocks robot=laikago         pick an option per group (below)
        quadnav -m world=flat,fractal 'seed=range(5)'   a sweep (one run directory per job)
        quadnav experiment=terrain_suite           the headline table (results/terrain_suite.md)
        quadnav-report DIR --by world              one table over many runs (CSV + Markdown)

      Exit codes: 0 a clean walk (status ok) or a run stopped by stop_after; 1 a run or a
      sweep job that did not succeed (its status says why: no_step_plan, ik_failure ...);
      2 bad input (one line naming the key); 3 a missing Python package.
    footer: |
      Statuses, outputs and experiments: results/README.md. Worlds: worlds/README.md.
  job:
    name: quadnav  # the app's name in --help and its log file (quadnav.log), not the module's
    chdir: false
  callbacks:
    progress:  # "jobs done / total, failures so far" on the terminal during sweeps
      _target_: quadnav.app.progress.SweepProgress
  run:
    # sub-second part, so two runs started in the same second do not share a directory
    dir: results/runs/${now:%Y-%m-%d}/${now:%H-%M-%S.%f}_${hydra.runtime.choices.world}
  sweep:
    dir: results/sweeps/${now:%Y-%m-%d_%H-%M-%S}
    subdir: ${hydra.job.num}
