# Unitree A1 from pybullet_data (primitive collision geometry, URDF joint limits).
# 3-DOF legs, position-only feet. Base state and nominal height are the FK of the
# standing pose hip 0, thigh 0.9, calf -1.8 rad (Unitree's usual stand: toes under the
# hips), toes on the ground.
name: a1
urdf: pybullet_data://a1/a1.urdf
torso_link: trunk
foot_radius: 0.02          # toe sphere radius (m): cost-map window and foot sphere
nominal_height: 0.269      # trunk origin above the ground when standing (m)
foot_orientation: false
step_order: [3, 2, 4, 1]   # back right, front right, back left, front left
# robot-scaled defaults of the planner/gait configs' nulls (robosimian's, scaled to this size)
step_length: 0.08          # step planner dL (m): half the 0.16 m foot reach
stability_target: 0.06     # step planner: margins above this cost nothing (m); the base state's is 0.071
step_height: 0.05          # crawl swing apex above the chord (m): ~0.12 x 0.269/0.65
vertical_range: 0.10       # crawl torso rotation: a foot's vertical range (m): ~0.25 x 0.269/0.65
support_margin: 0.012     # crawl: support triangle shrunk by this (m): 0.05 x 0.071/0.30 (robosimian's share)
limbs:
  - number: 1
    joints: [FL_hip_joint, FL_upper_joint, FL_lower_joint]
    foot_link: FL_toe
    base_state: [0.183, 0.132]
    seed: [0.0, 0.9, -1.8]
  - number: 2
    joints: [FR_hip_joint, FR_upper_joint, FR_lower_joint]
    foot_link: FR_toe
    base_state: [0.183, -0.132]
    seed: [0.0, 0.9, -1.8]
  - number: 3
    joints: [RR_hip_joint, RR_upper_joint, RR_lower_joint]
    foot_link: RR_toe
    base_state: [-0.183, -0.132]
    seed: [0.0, 0.9, -1.8]
  - number: 4
    joints: [RL_hip_joint, RL_upper_joint, RL_lower_joint]
    foot_link: RL_toe
    base_state: [-0.183, 0.132]
    seed: [0.0, 0.9, -1.8]
allowed_collisions: []
