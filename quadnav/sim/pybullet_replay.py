"""``sim=pybullet``: replay a planned Motion under physics and measure how well it holds up.

The robot's URDF and the World's meshes go into a pybullet DIRECT client. The robot starts
in the motion's first configuration, a little above its planned pose, and settles on the
ground holding it; then its joints track the motion (linearly interpolated between the
motion's ticks) with position control at every physics step. The torso is free: only the
joints are commanded, so whether the robot stands, walks and arrives is up to physics.

``replay`` returns result columns:

- ``sim_fell`` (and ``sim_fall_reason``): the torso tilted more than ``fall_tilt_deg`` from
  its planned orientation (``tilt``), sank below ``fall_height_frac`` of its nominal height
  above the planned ground (``low``), or rested on swing feet and shins (``unplanned_support``:
  they carried ``fall_unplanned_load_frac`` of the weight for ``fall_unplanned_load_s``); a
  wide robot that tips over is caught by its lifted leg long before it tilts far.
  ``stop_on_fall`` ends the replay there;
- ``sim_torso_err_m`` / ``sim_torso_rms_m``: max and RMS distance of the torso from its
  planned position at the same time;
- ``sim_foot_slip_m``: max horizontal travel of a foot during a planned stance phase
  (from ``slip_grace_s`` after touch-down);
- ``sim_goal_err_m``: final torso (x, y) to the world's goal; ``sim_max_tilt_deg``,
  ``sim_unplanned_load`` (peak 0.1 s mean load on unplanned supports / weight),
  ``sim_joint_err_rad`` (max tracking error), ``sim_duration_s`` and ``sim_wall_s``;

and ``"trace"``: a dict of arrays at the physics rate for the MCAP writer — ``t`` (n,)
motion seconds (0 = the motion's first tick; the settling before it is not recorded),
``torso`` (n, 7) simulated poses, ``joints`` (n, n_joints) measured positions, ``feet``
(n, 4, 3) foot link origins, ``contacts`` (n, 4) bool (foot touches the world),
``contact_force`` (n, 4) and ``body_contact_force`` (n,) normal forces in newtons (feet;
every other link), ``joints_cmd`` (n, n_joints) the targets, ``dt`` and ``weight_n``.

Stance feet carry pybullet's friction anchor (``friction_anchor``): static friction that
holds a contact point instead of letting the solver's per-step error creep. Without it the
feet of robosimian crept ~1 cm per stance on flat ground, and the torso's yaw drifted by
0.2 rad over a 140-step walk (final torso 0.97 m off the plan); with it, 1.6 mm.

The tracking loop, the fall checks and the measures are shared with ``sim=mujoco``
(``quadnav.sim.replay``); this module loads the world and the robot into pybullet and steps it.
"""

from __future__ import annotations

import numpy as np

from quadnav.bullet import connect_direct
from quadnav.bullet import pybullet as p
from quadnav.errors import InputError
from quadnav.sim.pybullet_world import load_world
from quadnav.sim.replay import (  # noqa: F401  (re-exported: the measures' maths lived here)
    PhysicsReplay,
    foot_slip,
    interpolate_joints,
    planned_torso,
    require_non_negative,
    require_positive,
    stance_at,
    tilt_deg,
)
from quadnav.world.world import World


class PybulletSimulator(PhysicsReplay):
    """Physics replay of a Motion in pybullet (``sim=pybullet``); see the module docstring."""

    option = "pybullet"

    def __init__(
        self,
        time_step: float = 1.0 / 240.0,
        gravity: float = -9.81,
        lateral_friction: float = 1.0,
        spinning_friction: float = 0.0,
        friction_anchor: bool = True,
        settle_s: float = 0.5,
        hold_s: float = 0.5,
        drop_m: float = 0.005,
        position_gain: float = 0.3,
        velocity_gain: float = 1.0,
        max_force: float | None = None,
        solver_iterations: int = 50,
        fall_tilt_deg: float = 20.0,
        fall_height_frac: float = 0.5,
        fall_unplanned_load_frac: float | None = 0.25,
        fall_unplanned_load_s: float = 0.2,
        stop_on_fall: bool = True,
        slip_grace_s: float = 0.05,
    ) -> None:
        require_positive(position_gain=position_gain)
        require_non_negative(velocity_gain=velocity_gain, spinning_friction=spinning_friction)
        super().__init__(
            time_step=time_step,
            gravity=gravity,
            lateral_friction=lateral_friction,
            settle_s=settle_s,
            hold_s=hold_s,
            drop_m=drop_m,
            fall_tilt_deg=fall_tilt_deg,
            fall_height_frac=fall_height_frac,
            fall_unplanned_load_frac=fall_unplanned_load_frac,
            fall_unplanned_load_s=fall_unplanned_load_s,
            stop_on_fall=stop_on_fall,
            slip_grace_s=slip_grace_s,
            max_force=max_force,
            solver_iterations=solver_iterations,
        )
        self.spinning_friction = float(spinning_friction)
        self.friction_anchor = bool(friction_anchor)
        self.position_gain, self.velocity_gain = float(position_gain), float(velocity_gain)

    # ---- the stage ----------------------------------------------------------------------------
    def _simulate(self, motion, world: World, robot) -> dict:
        client = connect_direct()
        try:
            body, joints, feet = self._load(client, motion, world, robot)
            self._settle(client, body, joints, motion.joints[0])
            return self._track(client, body, joints, feet, motion, robot)
        finally:
            p.disconnect(physicsClientId=client)

    def _load(self, client: int, motion, world: World, robot) -> tuple[int, np.ndarray, np.ndarray]:
        """World and robot into ``client``; return the body, its joint indices and foot links."""
        p.setGravity(0.0, 0.0, self.gravity, physicsClientId=client)
        p.setPhysicsEngineParameter(
            fixedTimeStep=self.time_step,
            numSolverIterations=self.solver_iterations,
            physicsClientId=client,
        )
        load_world(client, world, self.lateral_friction)
        start = np.asarray(motion.torso[0], dtype=np.float64)
        urdf = str(robot.spec.urdf)
        try:
            body = p.loadURDF(
                urdf,
                basePosition=(start[:3] + [0.0, 0.0, self.drop_m]).tolist(),
                baseOrientation=start[3:7].tolist(),
                useFixedBase=False,
                flags=p.URDF_USE_INERTIA_FROM_FILE,
                physicsClientId=client,
            )
        except p.error as exc:
            raise InputError(f"robot URDF {urdf}: pybullet cannot load it ({exc})") from exc
        by_joint, by_link = {}, {}
        for j in range(p.getNumJoints(body, physicsClientId=client)):
            info = p.getJointInfo(body, j, physicsClientId=client)
            by_joint[info[1].decode()] = j
            by_link[info[12].decode()] = j
        missing = [n for n in robot.joint_names if n not in by_joint]
        missing += [n for n in robot.spec.foot_links if n not in by_link]
        if missing:
            raise InputError(f"robot URDF {urdf}: has no joint or link named {', '.join(missing)}")
        joints = np.array([by_joint[n] for n in robot.joint_names])
        feet = np.array([by_link[n] for n in robot.spec.foot_links])
        for link in feet:
            # the friction anchor holds a contact where it started instead of letting the solver's
            # small per-step errors add up: without it a stance foot creeps a little every step
            p.changeDynamics(
                body,
                int(link),
                lateralFriction=self.lateral_friction,
                spinningFriction=self.spinning_friction,
                frictionAnchor=int(self.friction_anchor),
                physicsClientId=client,
            )
        for j, q in zip(joints, motion.joints[0], strict=True):
            p.resetJointState(body, int(j), float(q), physicsClientId=client)
        self._forces = self._joint_forces(client, body, joints)
        return body, joints, feet

    def _joint_forces(self, client: int, body: int, joints: np.ndarray) -> list[float]:
        if self.max_force is not None:
            return [self.max_force] * len(joints)
        forces = [float(p.getJointInfo(body, int(j), physicsClientId=client)[10]) for j in joints]
        if min(forces) <= 0:
            raise InputError("robot URDF: a joint has no effort limit; set sim.max_force")
        return forces

    def _command(
        self, client: int, body: int, joints: np.ndarray, q: np.ndarray, qd: np.ndarray
    ) -> None:
        n = len(joints)
        p.setJointMotorControlArray(
            body,
            joints.tolist(),
            p.POSITION_CONTROL,
            targetPositions=q.tolist(),
            targetVelocities=qd.tolist(),
            forces=self._forces,
            positionGains=[self.position_gain] * n,
            velocityGains=[self.velocity_gain] * n,
            physicsClientId=client,
        )

    def _settle(self, client: int, body: int, joints: np.ndarray, q0: np.ndarray) -> None:
        """Drop the robot the last few millimetres and let it come to rest in ``q0``."""
        zero = np.zeros_like(q0)
        for _ in range(int(round(self.settle_s / self.time_step))):
            self._command(client, body, joints, q0, zero)
            p.stepSimulation(physicsClientId=client)

    def _track(self, client: int, body: int, joints, feet, motion, robot) -> dict:
        """Track the motion's joints at every physics step (:meth:`PhysicsReplay.track`)."""
        weight = abs(self.gravity) * robot_mass(client, body)
        foot_slot = {int(link): i for i, link in enumerate(feet)}
        joint_list, foot_list = joints.tolist(), feet.tolist()

        def step(q: np.ndarray, qd: np.ndarray):
            self._command(client, body, joints, q, qd)
            p.stepSimulation(physicsClientId=client)
            pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=client)
            states = p.getJointStates(body, joint_list, physicsClientId=client)
            links = p.getLinkStates(body, foot_list, physicsClientId=client)
            force, body_force = np.zeros(4), 0.0
            for c in p.getContactPoints(bodyA=body, physicsClientId=client):
                if c[2] == body:
                    continue
                slot = foot_slot.get(c[3])
                if slot is None:
                    body_force += c[9]
                else:
                    force[slot] += c[9]
            return (
                (*pos, *quat),
                [s[0] for s in states],
                [s[4] for s in links],
                force,
                body_force,
            )

        return self.track(motion, robot, weight, step, check_every=12)  # 50 ms at 240 Hz


def robot_mass(client: int, body: int) -> float:
    links = range(-1, p.getNumJoints(body, physicsClientId=client))
    return float(sum(p.getDynamicsInfo(body, j, physicsClientId=client)[0] for j in links))
