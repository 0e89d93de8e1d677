# Unitree Go1 from example-robot-data (python -m pip install "quadnav[robots]"): primitive
# collision geometry (boxes, cylinders, toe spheres), URDF joint limits. 3-DOF legs,
# position-only feet. Base state and nominal height are the FK of Unitree's standing pose
# hip 0, thigh 0.9, calf -1.8 rad (toes under the hips: 0.265 m below the trunk origin),
# toes on the ground. The URDF's root is the massless `base`, fixed to `trunk` at its origin.
name: go1
urdf: example_robot_data://go1_description/urdf/go1.urdf
torso_link: base
foot_radius: 0.02          # toe sphere radius (m): cost-map window and foot sphere
nominal_height: 0.285      # trunk origin above the ground when standing (m): 0.265 + 0.02
foot_orientation: false
step_order: [3, 2, 4, 1]   # back right, front right, back left, front left
# robot-scaled defaults of the planner/gait configs' nulls (a1's: the same leg lengths)
step_length: 0.08          # step planner dL (m): about half the foot reach
stability_target: 0.058    # step planner: margins above this cost nothing (m); the base state's is 0.070
step_height: 0.05          # crawl swing apex above the chord (m): ~0.12 x 0.285/0.65
vertical_range: 0.10       # crawl torso rotation: a foot's vertical range (m): ~0.25 x 0.285/0.65
support_margin: 0.012      # crawl: support triangle shrunk by this (m): 0.05 x 0.070/0.30
limbs:
  - number: 1
    joints: [FL_hip_joint, FL_thigh_joint, FL_calf_joint]
    foot_link: FL_foot
    base_state: [0.188, 0.127]
    seed: [0.0, 0.9, -1.8]
  - number: 2
    joints: [FR_hip_joint, FR_thigh_joint, FR_calf_joint]
    foot_link: FR_foot
    base_state: [0.188, -0.127]
    seed: [0.0, 0.9, -1.8]
  - number: 3
    joints: [RR_hip_joint, RR_thigh_joint, RR_calf_joint]
    foot_link: RR_foot
    base_state: [-0.188, -0.127]
    seed: [0.0, 0.9, -1.8]
  - number: 4
    joints: [RL_hip_joint, RL_thigh_joint, RL_calf_joint]
    foot_link: RL_foot
    base_state: [-0.188, 0.127]
    seed: [0.0, 0.9, -1.8]
allowed_collisions: []
