# @package _global_
# experiment=paper_code: the report's worlds with the parameters of the report's published code
# (JeremySMorgan/SUNLAMP, src/utils/project_constants.py), which differ from the report's text.
#   quadnav experiment=paper_code
#   quadnav-report results/sweeps/paper results/sweeps/paper_code --by world experiment
# shows both parameter sets side by side. Constants with no quadnav key are listed at the end.
heightmap:
  resolution: 0.01               # HM_X_GRANULARITY = HM_Y_GRANULARITY = .01
costmap:
  max_slope_deg: 20.0            # CMAP_MAX_NONPENALIZED_SLOPE = 20
  edge_slope_deg: 60.0           # CMAP_SLOPE_HEURISTIC_MAX_CONSIDERED_DEGREE = 60
  slope_difference_weight: 7.5   # CMAP_ROUGHNESS_HEURISTIC_COEFF = 7.5 (the slope-difference heuristic's weight)
  # the code's gradient is h[i+1] - h[i-1], with no division by 2 dx: the true gradient times
  # 2 dx = 0.02 at its 0.01 m map, where quadnav's default 0.01 takes the gradient in m per cm
  grad_scale: 0.02
planner:
  body:
    w_g: 1.0                     # HLTRAJ_G_WEIGHT = 1.0
    w_h: 5.0                     # HLTRAJ_H_WEIGHT = 5.0
    dx: 0.2                      # HLTRAJ_DELTAX = .2
    dy: 0.2                      # HLTRAJ_DELTAY = .2
  steps:
    dl: 0.125                    # the code's step distance dL
scatter:
  granularity: 0.06              # X_STEP_SIZE_FS_SCATTER = Y_STEP_SIZE_FS_SCATTER = .06
gait:
  step_height: 0.35              # STEP_HEIGHT = .35: a factor on the step distance D (h 4 d (D - d) / D) ...
  swing_height: per_distance     # ... so the apex is 0.35 D (0.06 m for D = 0.175), not 0.35 m
robot:
  support_margin: 0.05           # SUPPORT_TRIANGLE_SAFETY_MARGIN = .05 (the crawl and the step planner alike)
# Not mapped (no quadnav key), with their values in the code:
#   CMAP_STEP_SIZEX = CMAP_STEP_SIZEY = .04   (cost map on its own 4 cm grid; quadnav's is the height map's)
#   CMAP_NORMALIZED_MAX_VALUE = 1.0 (quadnav normalises to 1 too), CMAP_STEP_COSTFN_DIF_SLOPE_COEFF = 2.0,
#   CMAP_STEP_COSTFN_SEARCH_SIZE = .045, CMAP_STEP_COSTFN_MIN_HEIGHT_DIF = .01,
#   CMAP_STEP_COSTFN_BASELINE_COST = 1.5, CMAP_SLOPE_HEURISTIC_COEFF = 0.01, COST_MAP_SEARCH_MARGIN_WIDTH = .01
#   USE_CONVMAP = False, CONV_X_WIDTH = CONV_Y_WIDTH = .015
#   BASE_STATE_END_EFF_DX_FROM_TORSO = .67, BASE_STATE_END_EFF_DY_FROM_TORSO = .61, TORSO_Z_DESIRED = .65
#     (robots/robosimian/robot.yaml has the report's base state and nominal height)
#   HLTRAJ_YAW_OFFSET = 3.0, HLTRAJ_GOAL_THRESHOLD = .6, HLTRAJ_BASE_COST = 0.0,
#   HLTRAJ_NB_POINTS_BTWN_PATH_NODES = 5, SEARCH_SPACE_X_MARGIN = SEARCH_SPACE_Y_MARGIN = .25
#   STEPSEQ_MAX_FEASIBLE_LEG_TRANSLATION = .65, STEPSEQ_KINEMATIC_FEASIBILITY_CIRC_RADIUS = .75,
#   STEPSEQ_KINEMATIC_INFEASIBILITY_CIRC_RADIUS_CENTERED_AT_COMTRI_DIAG_MIDPOINT = .3,
#   STEPSEQ_KINEMATIC_INFEASIBILITY_CIRC_RADIUS_CENTERED_AT_ADJACENT_ENDEFFECTORS = .35,
#   STEPSEQ_NONPENALIZED_WIDTH_FROM_BASESTATE_Y = .2, STEPSEQ_MAX_FOOTHOLD_TO_COM_ALONG_FOOTHOLD_INCENTER_LINE_DIST = .92
#   (and _d2 = .951), STEPSEQ_MAX_DIAGNOL_DIST = 1.9, STEPSEQ_D12_3D_MULTIPLIER = 1.05,
#   STEPSEQ_USE_Z_IN_MAX_DIST_CALCS = 1, STEPSEQ_HEIGHT_AROUND_ENDEFF_R = .165
#   STEPSEQ_TRANSLATION_DISTANCE = 0.1, STEPSEQ_ZERO_COST_RADIUS = .15, STEPSEQ_GOAL_THRESHOLD = .5,
#   STEPSEQ_G_WEIGHT = STEPSEQ_H_WEIGHT = 1.0 (quadnav's step A* weighs its terms differently),
#   STEPSEQ_HEIGHT_NEAR_ENDEFF_COST_COEFF = 5.0, STEPSEQ_DIST_FROM_HL_TRAJ_COST_COEFF = .75,
#   STEPSEQ_TERRAIN_COST_COEFF = .6, STEPSEQ_IDEAL_LOCATION_COST_COEFF = .8,
#   STEPSEQ_PREDICTED_HOOK_COLLISION_COST = 15.0, STEPSEQ_HOOK_SAFETY_MARGIN = .01
#   MIN_TORSO_CLEARANCE = .25, MOTION_PLANNER_SAMPLE_COUNT = 500, MOTION_PLANNER_RETRY_COUNT = 2,
#   KLAMPT_MPLANNER_ALGO = "sbl", END_CONFIG_SAMPLE_COUNT = 100, CONTROLLER_DT = .0075,
#   PHYSICS_SIM_CONTROLLER_DT = .01, END_RANGE_MULTIPLIER = 1.15 (scales the legs' reach ranges)
#   the kinematic constants (END_EFFECTOR_HEIGHT = .138, END_AFFECTOR_RADIUS = .05, LEG_LENGTH = .775,
#     SHOULDER_X/Y/Z, TORSO_W/L): robosimian's model in robots/robosimian carries them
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
      _target_: quadnav.app.progress.SweepReport
      with_report: true
