# IIT HyQ from example-robot-data (hyq_no_sensors.urdf; python -m pip install
# "quadnav[robots]", whose pycollada reads its .dae collision meshes). 3-DOF legs (HAA,
# HFE, KFE), position-only feet, URDF joint limits (front knees bend back, hind knees
# forward). Base state and nominal height are the FK of the standing pose HAA 0, HFE 0.6,
# KFE -1.2 rad at the front and HFE -0.6, KFE 1.2 at the back (feet under the hips: the
# foot origin 0.654 m below the trunk), feet on the ground.
name: hyq
urdf: example_robot_data://hyq_description/robots/hyq_no_sensors.urdf
torso_link: base_link
foot_radius: 0.022         # foot sphere radius (m): cost-map window and foot sphere (0.02175)
nominal_height: 0.676      # trunk origin above the ground when standing (m): 0.654 + 0.022
foot_orientation: false
step_order: [3, 2, 4, 1]   # back right, front right, back left, front left
# robot-scaled defaults of the planner/gait configs' nulls (robosimian's, scaled to this size)
step_length: 0.15          # step planner dL (m): ~0.175 x 0.676/0.65, less for the narrow stance
stability_target: 0.10     # step planner: margins above this cost nothing (m); the base state's is 0.121
step_height: 0.12          # crawl swing apex above the chord (m): robosimian's, the same height
vertical_range: 0.25       # crawl torso rotation: a foot's vertical range (m): robosimian's
support_margin: 0.02       # crawl: support triangle shrunk by this (m): 0.05 x 0.121/0.30
limbs:
  - number: 1
    joints: [lf_haa_joint, lf_hfe_joint, lf_kfe_joint]
    foot_link: lf_foot
    base_state: [0.373, 0.207]
    seed: [0.0, 0.6, -1.2]
  - number: 2
    joints: [rf_haa_joint, rf_hfe_joint, rf_kfe_joint]
    foot_link: rf_foot
    base_state: [0.373, -0.207]
    seed: [0.0, 0.6, -1.2]
  - number: 3
    joints: [rh_haa_joint, rh_hfe_joint, rh_kfe_joint]
    foot_link: rh_foot
    base_state: [-0.373, -0.207]
    seed: [0.0, -0.6, 1.2]
  - number: 4
    joints: [lh_haa_joint, lh_hfe_joint, lh_kfe_joint]
    foot_link: lh_foot
    base_state: [-0.373, 0.207]
    seed: [0.0, -0.6, 1.2]
# the trunk's collision hull (trunk.dae, made convex) is wider than the hips (0.30 m
# against 0.21 m): the upper legs always lie partly inside it, so those pairs are not
# self-collisions (the lower legs stay checked)
allowed_collisions:
  - [trunk, lf_upperleg]
  - [trunk, rf_upperleg]
  - [trunk, lh_upperleg]
  - [trunk, rh_upperleg]
