# RoboSimian-like robot: written by generate.py (edit that, not this); see README.md
name: robosimian
urdf: robosimian.urdf          # relative to this file
torso_link: torso
foot_radius: 0.05   # end-effector radius (m): cost window, foot sphere
nominal_height: 0.65   # torso centre above the ground, base state (m)
foot_orientation: true         # 7-DOF limbs: foot position and orientation commanded
step_order: [3, 2, 4, 1]       # back right, front right, back left, front left
# robot-scaled defaults of the planner/gait configs' nulls: the report's numbers
step_length: 0.175             # step planner dL (m)
stability_target: 0.25         # step planner: margins above this cost nothing (m)
step_height: 0.12              # crawl swing apex above the chord (m)
vertical_range: 0.25           # crawl torso rotation: a foot's vertical range (m)
support_margin: 0.05           # crawl: the support triangle is shrunk by this (m)
limbs:
  - number: 1
    joints: [limb1_shoulder_yaw, limb1_shoulder_pitch, limb1_upper_roll, limb1_elbow, limb1_lower_roll, limb1_wrist_pitch, limb1_wrist_yaw]
    foot_link: limb1_foot
    base_state: [0.67, 0.61]
    seed: [0.0000, -0.2178, 0.0000, 1.7260, 0.0000, 0.0626, 0.0000]   # nominal posture guess
  - number: 2
    joints: [limb2_shoulder_yaw, limb2_shoulder_pitch, limb2_upper_roll, limb2_elbow, limb2_lower_roll, limb2_wrist_pitch, limb2_wrist_yaw]
    foot_link: limb2_foot
    base_state: [0.67, -0.61]
    seed: [0.0000, -0.2178, 0.0000, 1.7260, 0.0000, 0.0626, 0.0000]   # nominal posture guess
  - number: 3
    joints: [limb3_shoulder_yaw, limb3_shoulder_pitch, limb3_upper_roll, limb3_elbow, limb3_lower_roll, limb3_wrist_pitch, limb3_wrist_yaw]
    foot_link: limb3_foot
    base_state: [-0.67, -0.61]
    seed: [0.0000, -0.2178, 0.0000, 1.7260, 0.0000, 0.0626, 0.0000]   # nominal posture guess
  - number: 4
    joints: [limb4_shoulder_yaw, limb4_shoulder_pitch, limb4_upper_roll, limb4_elbow, limb4_lower_roll, limb4_wrist_pitch, limb4_wrist_yaw]
    foot_link: limb4_foot
    base_state: [-0.67, 0.61]
    seed: [0.0000, -0.2178, 0.0000, 1.7260, 0.0000, 0.0626, 0.0000]   # nominal posture guess
allowed_collisions: []
