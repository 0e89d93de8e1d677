# @package _global_
# experiment=paper_code: the report's worlds with the parameters of the report's published code
# (JeremySMorgan/SUNLAMP, src/utils/project_constants.py), which differ from the report's text.
#   quadnav experiment=paper_code
#   quadnav-report results/sweeps/paper results/sweeps/paper_code --by world experiment
# shows both parameter sets side by side. Constants with no quadnav key are listed at the end.
heightmap:
  resolution: 0.01               # height-map granularity 0.01 m
costmap:
  max_slope_deg: 20.0            # maximum non-penalised slope 20 deg
  edge_slope_deg: 60.0           # slopes above 60 deg ignored (taken as edges)
  slope_difference_weight: 7.5   # roughness coefficient 7.5 (assumed: the slope-difference heuristic's weight)
planner:
  body:
    w_g: 1.0                     # HL A* travelling weight 1.0
    w_h: 5.0                     # HL A* heuristic weight 5.0
    dx: 0.2                      # HL A* lattice step 0.2 m
    dy: 0.2
scatter:
  granularity: 0.06              # scatter granularity 0.06 m
gait:
  step_height: 0.35              # step height 0.35 m (assumed: the swing apex)
  max_step_height: 0.35          # ... not capped below it
  support_margin: 0.05           # support-triangle safety margin 0.05 m
# Not mapped (no quadnav key yet): cost-map step 0.04 m (the cost map is computed on the
# height map's grid); end-range multiplier 1.15 (scales the legs' reach ranges).
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      world: flat,obstacle,fractal
  sweep:
    dir: results/sweeps/paper_code
    subdir: ${hydra.job.override_dirname}
  job:
    config:
      override_dirname:
        exclude_keys: [experiment]
  callbacks:
    report:
      _target_: quadnav.progress.SweepReport
      with_report: true
