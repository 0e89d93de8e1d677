# Unitree Laikago from pybullet_data (laikago_toes_zup: z-up chassis, sphere toes).
# 3-DOF legs, position-only feet. Base state and nominal height are the FK of the
# standing pose hip 0, upper 0.8, lower -1.5 rad, rounded to millimetres: a little more
# crouched than pybullet's demo pose (0.67, -1.25), which leaves the legs nearly stretched
# (0.16 m of reach); this one reaches 0.2 m, more than the report's 0.175 m step. The
# chassis origin is nearer the front hips, so the base state is not symmetric in x.
name: laikago
urdf: pybullet_data://laikago/laikago_toes_zup.urdf
torso_link: chassis
foot_radius: 0.03          # toe sphere radius (m): cost-map window and foot sphere
nominal_height: 0.309      # chassis origin above the ground when standing (m)
foot_orientation: false
step_order: [3, 2, 4, 1]   # back right, front right, back left, front left
# robot-scaled defaults of the planner/gait configs' nulls (robosimian's, scaled to this size)
step_length: 0.08          # step planner dL (m): ~0.175 x 0.309/0.65, 40% of the 0.2 m foot reach
stability_target: 0.055    # step planner: margins above this cost nothing (m); the base state's is 0.068
step_height: 0.06          # crawl swing apex above the chord (m): ~0.12 x 0.309/0.65
vertical_range: 0.12       # crawl torso rotation: a foot's vertical range (m): ~0.25 x 0.309/0.65
support_margin: 0.011     # crawl: support triangle shrunk by this (m): 0.05 x 0.068/0.30 (robosimian's share)
limbs:
  - number: 1
    joints: [FL_hip_motor_2_chassis_joint, FL_upper_leg_2_hip_motor_joint, FL_lower_leg_2_upper_leg_joint]
    foot_link: toeFL
    base_state: [0.095, 0.117]
    seed: [0.0, 0.8, -1.5]
  - number: 2
    joints: [FR_hip_motor_2_chassis_joint, FR_upper_leg_2_hip_motor_joint, FR_lower_leg_2_upper_leg_joint]
    foot_link: toeFR
    base_state: [0.095, -0.115]
    seed: [0.0, 0.8, -1.5]
  - number: 3
    joints: [RR_hip_motor_2_chassis_joint, RR_upper_leg_2_hip_motor_joint, RR_lower_leg_2_upper_leg_joint]
    foot_link: toeRR
    base_state: [-0.342, -0.115]
    seed: [0.0, 0.8, -1.5]
  - number: 4
    joints: [RL_hip_motor_2_chassis_joint, RL_upper_leg_2_hip_motor_joint, RL_lower_leg_2_upper_leg_joint]
    foot_link: toeRL
    base_state: [-0.342, 0.117]
    seed: [0.0, 0.8, -1.5]
# the chassis collision hull (chassis_vhacd_mod_zup.obj) spans the space the upper and
# lower legs move in, so those pairs always overlap: they are not self-collisions
allowed_collisions:
  - [chassis, FL_upper_leg]
  - [chassis, FR_upper_leg]
  - [chassis, RR_upper_leg]
  - [chassis, RL_upper_leg]
  - [chassis, FL_lower_leg]
  - [chassis, FR_lower_leg]
  - [chassis, RR_lower_leg]
  - [chassis, RL_lower_leg]
# the URDF's joints are "continuous": these are the ranges the real robot allows
joint_limits:
  FL_hip_motor_2_chassis_joint: [-0.8, 0.8]
  FR_hip_motor_2_chassis_joint: [-0.8, 0.8]
  RR_hip_motor_2_chassis_joint: [-0.8, 0.8]
  RL_hip_motor_2_chassis_joint: [-0.8, 0.8]
  FL_upper_leg_2_hip_motor_joint: [-0.6, 2.0]
  FR_upper_leg_2_hip_motor_joint: [-0.6, 2.0]
  RR_upper_leg_2_hip_motor_joint: [-0.6, 2.0]
  RL_upper_leg_2_hip_motor_joint: [-0.6, 2.0]
  FL_lower_leg_2_upper_leg_joint: [-2.6, -0.5]
  FR_lower_leg_2_upper_leg_joint: [-2.6, -0.5]
  RR_lower_leg_2_upper_leg_joint: [-2.6, -0.5]
  RL_lower_leg_2_upper_leg_joint: [-2.6, -0.5]
