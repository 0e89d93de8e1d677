# ODRI Solo 12 from example-robot-data (python -m pip install "quadnav[robots]"): STL
# collision meshes found through package://example-robot-data/... 3-DOF legs (HAA, HFE,
# KFE), position-only feet. Base state and nominal height are the FK of the usual standing
# pose HAA 0, HFE 0.8, KFE -1.6 rad on every leg (knees back, toes under the hips: the foot
# origin 0.223 m below the base), feet on the ground.
name: solo12
urdf: example_robot_data://solo_description/robots/solo12.urdf
torso_link: base_link
# the foot is a 0.016 m ball mesh (solo_foot.stl) centred on the foot link's origin
foot_radius: 0.016         # cost-map window and foot sphere (m)
sole_offset: 0.016         # foot link origin above the sole point (m)
nominal_height: 0.239      # base origin above the ground when standing (m): 0.223 + 0.016
foot_orientation: false
step_order: [3, 2, 4, 1]   # back right, front right, back left, front left
# robot-scaled defaults of the planner/gait configs' nulls (go1's, scaled to this size)
step_length: 0.07          # step planner dL (m): ~0.08 x 0.239/0.285
stability_target: 0.065    # step planner: margins above this cost nothing (m); the base state's is 0.078
step_height: 0.045         # crawl swing apex above the chord (m): ~0.12 x 0.239/0.65
vertical_range: 0.09       # crawl torso rotation: a foot's vertical range (m): ~0.25 x 0.239/0.65
support_margin: 0.013      # crawl: support triangle shrunk by this (m): 0.05 x 0.078/0.30
limbs:
  - number: 1
    joints: [FL_HAA, FL_HFE, FL_KFE]
    foot_link: FL_FOOT
    base_state: [0.195, 0.147]
    seed: [0.0, 0.8, -1.6]
  - number: 2
    joints: [FR_HAA, FR_HFE, FR_KFE]
    foot_link: FR_FOOT
    base_state: [0.195, -0.147]
    seed: [0.0, 0.8, -1.6]
  - number: 3
    joints: [HR_HAA, HR_HFE, HR_KFE]
    foot_link: HR_FOOT
    base_state: [-0.195, -0.147]
    seed: [0.0, 0.8, -1.6]
  - number: 4
    joints: [HL_HAA, HL_HFE, HL_KFE]
    foot_link: HL_FOOT
    base_state: [-0.195, 0.147]
    seed: [0.0, 0.8, -1.6]
# the base's collision hull (solo_12_base.stl, convex) takes in the shoulder drives the
# upper legs turn on, so those pairs always overlap: they are not self-collisions
allowed_collisions:
  - [base_link, FL_UPPER_LEG]
  - [base_link, FR_UPPER_LEG]
  - [base_link, HL_UPPER_LEG]
  - [base_link, HR_UPPER_LEG]
# the URDF's limits are +-10 rad (placeholders): these keep the knees bending back, as the
# standing pose does, so IK cannot flip a leg
joint_limits:
  FL_HAA: [-0.9, 0.9]
  FR_HAA: [-0.9, 0.9]
  HL_HAA: [-0.9, 0.9]
  HR_HAA: [-0.9, 0.9]
  FL_HFE: [-0.6, 2.2]
  FR_HFE: [-0.6, 2.2]
  HL_HFE: [-0.6, 2.2]
  HR_HFE: [-0.6, 2.2]
  FL_KFE: [-2.8, -0.2]
  FR_KFE: [-2.8, -0.2]
  HL_KFE: [-2.8, -0.2]
  HR_KFE: [-2.8, -0.2]
