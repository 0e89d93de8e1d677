# Physics replay of the planned motion in pybullet (quadnav.sim.pybullet_replay.PybulletSimulator):
# joints tracked with position control, torso free. Writes sim_fell, sim_torso_err_m, sim_torso_rms_m,
# sim_foot_slip_m, sim_goal_err_m, sim_wall_s (and a few more) into result.json.
_target_: quadnav.sim.pybullet_replay.PybulletSimulator
time_step: 0.004166666666666667  # physics and control step (s): pybullet's 240 Hz; the motion is interpolated
gravity: -9.81                   # along world z (m/s^2)
lateral_friction: 1.0            # Coulomb friction of the ground and the feet
spinning_friction: 0.0           # torsional friction of the feet (N m per N)
friction_anchor: true            # static friction holds a stance foot's contact point (no creep)
settle_s: 0.5                    # before the motion: hold its first configuration and settle on the ground (s)
hold_s: 0.5                      # after the motion: hold its last configuration (s)
drop_m: 0.005                    # start this far above the planned pose, so nothing starts in penetration (m)
position_gain: 0.3               # pybullet position-control gain (0..1]
velocity_gain: 1.0               # pybullet velocity gain on the motion's joint velocities
max_force: null                  # joint force/torque limit (N m); null = each joint's URDF effort
solver_iterations: 50            # constraint solver iterations per step
fall_tilt_deg: 20.0              # fell: torso z axis this far from its planned direction (degrees)
fall_height_frac: 0.5            # fell: torso below this fraction of the nominal height above the planned ground
fall_unplanned_load_frac: 0.25   # fell: swing feet and non-foot links carry this fraction of the weight ... (null = off)
fall_unplanned_load_s: 0.2       # ... for this long (s)
stop_on_fall: true               # end the replay when it falls (the metrics cover the part replayed)
slip_grace_s: 0.05               # foot slip is measured from this long after each planned touch-down (s)
