# Unitree Go2 from example-robot-data (python -m pip install "quadnav[robots]"): convex
# collision meshes found through package://example-robot-data/..., URDF joint limits. 3-DOF
# legs, position-only feet. Base state and nominal height are the FK of Unitree's standing
# pose hip 0, thigh 0.9, calf -1.8 rad (toes under the hips: the foot origin 0.265 m below
# the base origin), toes on the ground.
name: go2
urdf: example_robot_data://go2_description/urdf/go2.urdf
torso_link: base
# the foot is a convex mesh, not a sphere: its lowest point is 0.024 m below the foot
# origin in the standing pose (0.023-0.025 m as the calf tilts), a ~0.022 m ball
foot_radius: 0.022         # cost-map window and foot sphere (m)
sole_offset: 0.024         # foot link origin above the sole point (m)
nominal_height: 0.289      # base origin above the ground when standing (m): 0.265 + 0.024
foot_orientation: false
step_order: [3, 2, 4, 1]   # back right, front right, back left, front left
# robot-scaled defaults of the planner/gait configs' nulls (go1's: the same leg lengths)
step_length: 0.08          # step planner dL (m): about half the foot reach
stability_target: 0.064    # step planner: margins above this cost nothing (m); the base state's is 0.076
step_height: 0.05          # crawl swing apex above the chord (m): ~0.12 x 0.289/0.65
vertical_range: 0.11       # crawl torso rotation: a foot's vertical range (m): ~0.25 x 0.289/0.65
support_margin: 0.013      # crawl: support triangle shrunk by this (m): 0.05 x 0.076/0.30
limbs:
  - number: 1
    joints: [FL_hip_joint, FL_thigh_joint, FL_calf_joint]
    foot_link: FL_foot
    base_state: [0.193, 0.142]
    seed: [0.0, 0.9, -1.8]
  - number: 2
    joints: [FR_hip_joint, FR_thigh_joint, FR_calf_joint]
    foot_link: FR_foot
    base_state: [0.193, -0.142]
    seed: [0.0, 0.9, -1.8]
  - number: 3
    joints: [RR_hip_joint, RR_thigh_joint, RR_calf_joint]
    foot_link: RR_foot
    base_state: [-0.193, -0.142]
    seed: [0.0, 0.9, -1.8]
  - number: 4
    joints: [RL_hip_joint, RL_thigh_joint, RL_calf_joint]
    foot_link: RL_foot
    base_state: [-0.193, 0.142]
    seed: [0.0, 0.9, -1.8]
allowed_collisions: []
