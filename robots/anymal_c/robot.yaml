# ANYbotics ANYmal C from example-robot-data (anymal_c_simple_description; python -m pip
# install "quadnav[robots]"): primitive collision geometry. 3-DOF legs (HAA, HFE, KFE),
# position-only feet. Base state and nominal height are the FK of a crouched standing pose:
# HAA 0, HFE 0.6, KFE -1.2 rad at the front, HFE -0.6, KFE 1.2 at the back (knees pointing
# in), feet on the ground. ANYmal's usual stand (HFE 0.4, KFE -0.8) leaves the legs so
# nearly stretched that a foot reaches only 0.08 m (sampled over the torso's heights); this
# one reaches 0.20 m.
name: anymal_c
urdf: example_robot_data://anymal_c_simple_description/urdf/anymal.urdf
torso_link: base
# the foot link's origin is not its sphere's centre: the 0.03 m sphere sits 0.0225 m up
# the shank, so in the standing pose (shank 0.6 rad off vertical) the sole is 0.011 m
# below the foot origin (0.009-0.012 m as the shank tilts)
foot_radius: 0.03          # foot sphere radius (m): cost-map window and foot sphere
sole_offset: 0.011         # foot link origin above the sole point (m)
nominal_height: 0.475      # base origin above the ground when standing (m): 0.464 + 0.011
foot_orientation: false
step_order: [3, 2, 4, 1]   # back right, front right, back left, front left
# robot-scaled defaults of the planner/gait configs' nulls (robosimian's, scaled to this size)
step_length: 0.12          # step planner dL (m): 60% of the 0.20 m foot reach (robosimian's share)
stability_target: 0.14     # step planner: margins above this cost nothing (m); the base state's is 0.168
step_height: 0.09          # crawl swing apex above the chord (m): ~0.12 x 0.475/0.65
vertical_range: 0.18       # crawl torso rotation: a foot's vertical range (m): ~0.25 x 0.475/0.65
support_margin: 0.028      # crawl: support triangle shrunk by this (m): 0.05 x 0.168/0.30
limbs:
  - number: 1
    joints: [LF_HAA, LF_HFE, LF_KFE]
    foot_link: LF_FOOT
    base_state: [0.462, 0.301]
    seed: [0.0, 0.6, -1.2]
  - number: 2
    joints: [RF_HAA, RF_HFE, RF_KFE]
    foot_link: RF_FOOT
    base_state: [0.462, -0.301]
    seed: [0.0, 0.6, -1.2]
  - number: 3
    joints: [RH_HAA, RH_HFE, RH_KFE]
    foot_link: RH_FOOT
    base_state: [-0.462, -0.301]
    seed: [0.0, -0.6, 1.2]
  - number: 4
    joints: [LH_HAA, LH_HFE, LH_KFE]
    foot_link: LH_FOOT
    base_state: [-0.462, 0.301]
    seed: [0.0, -0.6, 1.2]
allowed_collisions: []
# the URDF's HFE and KFE limits are +-3 pi (the drives turn freely): these keep each knee
# bending the way it stands (front knees back, hind knees forward) so IK cannot flip a leg
joint_limits:
  LF_HFE: [-0.9, 1.6]
  RF_HFE: [-0.9, 1.6]
  LH_HFE: [-1.6, 0.9]
  RH_HFE: [-1.6, 0.9]
  LF_KFE: [-2.6, -0.1]
  RF_KFE: [-2.6, -0.1]
  LH_KFE: [0.1, 2.6]
  RH_KFE: [0.1, 2.6]
