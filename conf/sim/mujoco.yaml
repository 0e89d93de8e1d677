# Physics replay of the planned motion in MuJoCo (quadnav.sim.mujoco_replay.MujocoSimulator): the
# replay of sim=pybullet in another engine, the same sim_* columns in result.json and the same
# /sim/... trace topics. Terrain as a height field (a plane where level), convex obstacles as mesh
# geoms (quadnav.sim.mujoco_world); joints tracked by PD servos, torso free. Needs `mujoco`
# (python -m pip install "quadnav[mujoco]").
_target_: quadnav.sim.mujoco_replay.MujocoSimulator
time_step: 0.002                 # physics and control step (s): MuJoCo's 500 Hz; the motion is interpolated
gravity: -9.81                   # along world z (m/s^2)
lateral_friction: 1.0            # Coulomb friction of the ground and the robot (MuJoCo takes the larger of two)
torsional_friction: 0.0          # torsional friction (m); > 0 gives the contacts a 4th dimension (condim 4)
settle_s: 0.5                    # before the motion: hold its first configuration and settle on the ground (s)
hold_s: 0.5                      # after the motion: hold its last configuration (s)
drop_m: 0.005                    # start this far above the planned pose, so nothing starts in penetration (m)
kp: 60000.0                      # servo stiffness (N m/rad): force = kp (q_target - q) + kv (qd_target - qd) ...
kv: 300.0                        # ... servo damping (N m s/rad), integrated implicitly
armature: 0.3                    # rotor inertia added to each joint (kg m^2): keeps the stiff servos of light links stable
max_force: null                  # servo force/torque limit (N m); null = each joint's URDF effort
integrator: implicitfast         # implicitfast, implicit, euler or rk4 (MuJoCo's integrators)
cone: elliptic                   # friction cone: elliptic or pyramidal
impratio: 10.0                   # friction-to-normal impedance ratio (> 1: stiffer friction, less creep)
solver_iterations: 100           # constraint solver iterations per step (at most)
noslip_iterations: 0             # MuJoCo's no-slip post-solver iterations (0 = off)
contact_timeconst: 0.01          # contact stiffness: the soft contact's time constant (s), >= 2 time_step
hfield_resolution: 0.02          # the terrain's height-field spacing (m), sampled by ray casting the meshes
fall_tilt_deg: 20.0              # fell: torso z axis this far from its planned direction (degrees)
fall_height_frac: 0.5            # fell: torso below this fraction of the nominal height above the planned ground
fall_unplanned_load_frac: 0.25   # fell: swing feet and non-foot links carry this fraction of the weight ... (null = off)
fall_unplanned_load_s: 0.2       # ... for this long (s)
stop_on_fall: true               # end the replay when it falls (the metrics cover the part replayed)
slip_grace_s: 0.05               # foot slip is measured from this long after each planned touch-down (s)
