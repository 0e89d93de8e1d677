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
"""

from __future__ import annotations

import time

import numpy as np

from quadnav.bullet import connect_direct
from quadnav.bullet import pybullet as p
from quadnav.errors import ConfigError, InputError
from quadnav.sim.base import Simulator
from quadnav.sim.pybullet_world import load_world
from quadnav.world.world import World


class PybulletSimulator(Simulator):
    """Physics replay of a Motion in pybullet (``sim=pybullet``); see the module docstring."""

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
        positive = {
            "time_step": time_step,
            "lateral_friction": lateral_friction,
            "position_gain": position_gain,
            "fall_tilt_deg": fall_tilt_deg,
        }
        for key, value in positive.items():
            if not (np.isfinite(value) and value > 0):
                raise ConfigError(f"sim.{key}={value}: must be > 0")
        non_negative = {
            "settle_s": settle_s,
            "hold_s": hold_s,
            "drop_m": drop_m,
            "velocity_gain": velocity_gain,
            "slip_grace_s": slip_grace_s,
            "fall_height_frac": fall_height_frac,
            "fall_unplanned_load_s": fall_unplanned_load_s,
            "spinning_friction": spinning_friction,
        }
        for key, value in non_negative.items():
            if not (np.isfinite(value) and value >= 0):
                raise ConfigError(f"sim.{key}={value}: must be >= 0")
        if time_step > 0.02:
            raise ConfigError(
                f"sim.time_step={time_step}: too coarse for contact (use <= 0.02 s; 1/240 default)"
            )
        if max_force is not None and not max_force > 0:
            raise ConfigError(
                f"sim.max_force={max_force}: must be > 0 (N or N m) or null for the URDF effort"
            )
        if fall_unplanned_load_frac is not None and not 0 < fall_unplanned_load_frac <= 1:
            raise ConfigError(
                f"sim.fall_unplanned_load_frac={fall_unplanned_load_frac}: "
                "must be in (0, 1] or null (off)"
            )
        if int(solver_iterations) < 1:
            raise ConfigError(f"sim.solver_iterations={solver_iterations}: must be >= 1")
        self.time_step, self.gravity = float(time_step), float(gravity)
        self.lateral_friction, self.spinning_friction = (
            float(lateral_friction),
            float(spinning_friction),
        )
        self.friction_anchor = bool(friction_anchor)
        self.settle_s, self.hold_s, self.drop_m = float(settle_s), float(hold_s), float(drop_m)
        self.position_gain, self.velocity_gain = float(position_gain), float(velocity_gain)
        self.max_force = None if max_force is None else float(max_force)
        self.solver_iterations = int(solver_iterations)
        self.fall_tilt_deg, self.fall_height_frac = float(fall_tilt_deg), float(fall_height_frac)
        self.fall_unplanned_load_frac = (
            None if fall_unplanned_load_frac is None else float(fall_unplanned_load_frac)
        )
        self.fall_unplanned_load_s = float(fall_unplanned_load_s)
        self.stop_on_fall, self.slip_grace_s = bool(stop_on_fall), float(slip_grace_s)

    # ---- the stage ----------------------------------------------------------------------------
    def replay(self, motion, world: World, robot) -> dict:
        """Replay ``motion`` on ``world`` with ``robot``; return the sim_* columns and ``trace``.

        Raises InputError when the motion is empty or does not match the robot's joints.
        """
        _check_motion(motion, robot)
        wall0 = time.perf_counter()
        client = connect_direct()
        try:
            body, joints, feet = self._load(client, motion, world, robot)
            self._settle(client, body, joints, motion.joints[0])
            trace = self._track(client, body, joints, feet, motion, robot)
        finally:
            p.disconnect(physicsClientId=client)
        result = self.measure(trace, motion, world, robot)
        result["sim_wall_s"] = time.perf_counter() - wall0
        result["trace"] = trace
        return result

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
        """Track the motion's joints at every physics step; record the trace.

        With ``stop_on_fall`` the replay ends at the first step the fall checks fire.
        """
        dt = self.time_step
        n = int(np.floor((motion.duration_s + self.hold_s) / dt + 1e-9)) + 1
        t = dt * np.arange(n)
        q_cmd, qd_cmd = interpolate_joints(motion, t)
        plan = planned_torso(motion, t)
        stance = stance_at(motion, t)
        weight = abs(self.gravity) * robot_mass(client, body)
        torso = np.zeros((n, 7))
        q_meas = np.zeros((n, len(joints)))
        foot_pos = np.zeros((n, 4, 3))
        contact_force = np.zeros((n, 4))
        body_force = np.zeros(n)  # normal force on every other link: knees, shins, torso
        foot_slot = {int(link): i for i, link in enumerate(feet)}
        last = n
        for k in range(n):
            self._command(client, body, joints, q_cmd[k], qd_cmd[k])
            p.stepSimulation(physicsClientId=client)
            pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=client)
            torso[k, :3], torso[k, 3:] = pos, quat
            states = p.getJointStates(body, joints.tolist(), physicsClientId=client)
            q_meas[k] = [s[0] for s in states]
            links = p.getLinkStates(body, feet.tolist(), physicsClientId=client)
            foot_pos[k] = [s[4] for s in links]
            for c in p.getContactPoints(bodyA=body, physicsClientId=client):
                if c[2] == body:
                    continue
                slot = foot_slot.get(c[3])
                if slot is None:
                    body_force[k] += c[9]
                else:
                    contact_force[k, slot] += c[9]
            if self.stop_on_fall and k % 12 == 0:  # checking every 50 ms is plenty to stop early
                span = slice(max(0, k - int(self.fall_unplanned_load_s / dt) - 1), k + 1)
                checks = self.fall_checks(
                    torso[span],
                    plan[span],
                    stance[span],
                    contact_force[span],
                    body_force[span],
                    weight,
                    robot,
                )
                if any(v.any() for v in checks.values()):
                    last = k + 1
                    break
        return {
            "dt": dt,
            "t": t[:last],
            "torso": torso[:last],
            "joints": q_meas[:last],
            "joints_cmd": q_cmd[:last],
            "feet": foot_pos[:last],
            "contacts": contact_force[:last] > 0.0,
            "contact_force": contact_force[:last],
            "body_contact_force": body_force[:last],
            "weight_n": weight,
        }

    # ---- the measures -------------------------------------------------------------------------
    def fall_checks(
        self, torso, plan, stance, contact_force, body_force, weight: float, robot
    ) -> dict[str, np.ndarray]:
        """Per-sample fall flags: ``tilt`` (torso turned more than ``fall_tilt_deg`` away from
        its planned orientation), ``low`` (torso closer than ``fall_height_frac`` of the nominal
        height to the planned ground) and ``unplanned_support`` (feet that should be in the air
        and links that are not feet have together carried ``fall_unplanned_load_frac`` of the
        weight for ``fall_unplanned_load_s``: the robot tipped over and came to rest on its
        swing leg or its shins, which a wide robot does long before it tilts far)."""
        tilt = tilt_deg(torso[:, 3:7], plan[:, 3:7])
        nominal = float(robot.spec.nominal_height)
        clearance = torso[:, 2] - (plan[:, 2] - nominal)
        checks = {
            "tilt": tilt > self.fall_tilt_deg,
            "low": clearance < self.fall_height_frac * nominal,
        }
        if self.fall_unplanned_load_frac is not None and weight > 0:
            unplanned = np.where(stance, 0.0, contact_force).sum(axis=1) + body_force
            loaded = unplanned > self.fall_unplanned_load_frac * weight
            need = max(1, int(round(self.fall_unplanned_load_s / self.time_step)))
            checks["unplanned_support"] = _run_length(loaded) >= need
        return checks

    def measure(self, trace: dict, motion, world: World, robot) -> dict:
        """The sim_* columns of a recorded ``trace`` against the planned ``motion``."""
        t, torso = trace["t"], trace["torso"]
        plan = planned_torso(motion, t)
        err = np.linalg.norm(torso[:, :3] - plan[:, :3], axis=1)
        stance = stance_at(motion, t)
        weight = float(trace["weight_n"])
        force, body_force = trace["contact_force"], trace["body_contact_force"]
        checks = self.fall_checks(torso, plan, stance, force, body_force, weight, robot)
        fell_by = [name for name, flags in checks.items() if flags.any()]
        unplanned = np.where(stance, 0.0, force).sum(axis=1) + body_force
        # load on unplanned supports (fraction of the weight) over 0.1 s: impacts are spikes
        window = max(1, int(round(0.1 / self.time_step)))
        smooth = (
            np.convolve(unplanned, np.ones(window) / window, mode="valid")
            if len(unplanned) >= window
            else unplanned
        )
        goal = np.asarray(world.goal[:2], dtype=np.float64)
        return {
            "sim_fell": bool(fell_by),
            "sim_fall_reason": ",".join(fell_by) or None,
            "sim_torso_err_m": float(err.max()),
            "sim_torso_rms_m": float(np.sqrt(np.mean(err**2))),
            "sim_foot_slip_m": foot_slip(trace["feet"], stance, t, self.slip_grace_s),
            "sim_goal_err_m": float(np.linalg.norm(torso[-1, :2] - goal)),
            "sim_max_tilt_deg": float(tilt_deg(torso[:, 3:7], plan[:, 3:7]).max()),
            "sim_unplanned_load": float(smooth.max() / weight) if weight > 0 else 0.0,
            "sim_joint_err_rad": float(np.max(np.abs(trace["joints"] - trace["joints_cmd"]))),
            "sim_duration_s": float(t[-1]),
        }


def robot_mass(client: int, body: int) -> float:
    links = range(-1, p.getNumJoints(body, physicsClientId=client))
    return float(sum(p.getDynamicsInfo(body, j, physicsClientId=client)[0] for j in links))


def planned_torso(motion, t: np.ndarray) -> np.ndarray:
    """``(n, 7)`` planned torso at ``t``: positions interpolated, orientation of the tick before."""
    i = np.clip(np.floor(t / motion.dt + 1e-9).astype(np.int64), 0, motion.n_ticks - 1)
    out = np.asarray(motion.torso, dtype=np.float64)[i].copy()
    for axis in range(3):
        out[:, axis] = np.interp(t, motion.times, motion.torso[:, axis])
    return out


def tilt_deg(quats: np.ndarray, plan_quats: np.ndarray) -> np.ndarray:
    """Angle (degrees) between the torso's z axis and its planned z axis, per row (xyzw)."""
    a, b = _z_axis(quats), _z_axis(plan_quats)
    return np.degrees(np.arccos(np.clip(np.sum(a * b, axis=1), -1.0, 1.0)))


def _z_axis(q: np.ndarray) -> np.ndarray:
    x, y, z, w = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    return np.column_stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])


def _run_length(flags: np.ndarray) -> np.ndarray:
    """For a boolean series, how many consecutive samples up to and including each one are True."""
    idx = np.arange(len(flags))
    last_false = np.maximum.accumulate(np.where(flags, -1, idx))
    return idx - last_false


def _check_motion(motion, robot) -> None:
    if motion is None or motion.n_ticks < 1:
        raise InputError("sim=pybullet: the motion is empty; nothing to replay")
    if motion.joints.shape[1] != len(robot.joint_names):
        raise InputError(
            f"sim=pybullet: the motion has {motion.joints.shape[1]} joints per tick, "
            f"robot {robot.spec.name} has {len(robot.joint_names)}"
        )
    if not (np.all(np.isfinite(motion.joints)) and np.all(np.isfinite(motion.torso))):
        raise InputError("sim=pybullet: the motion has NaN or inf joint positions or torso poses")


def interpolate_joints(motion, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joint targets and their velocities at times ``t``: linear between the motion's ticks.

    Past the motion's end the last configuration is held (zero velocity).
    """
    q = np.asarray(motion.joints, dtype=np.float64)
    if len(q) == 1:
        return np.repeat(q, len(t), axis=0), np.zeros((len(t), q.shape[1]))
    f = np.clip(t / motion.dt, 0.0, len(q) - 1.0)
    i = np.minimum(np.floor(f).astype(np.int64), len(q) - 2)
    w = (f - i)[:, None]
    targets = (1.0 - w) * q[i] + w * q[i + 1]
    velocity = (q[i + 1] - q[i]) / motion.dt
    velocity[t >= motion.duration_s] = 0.0
    return targets, velocity


def stance_at(motion, t: np.ndarray) -> np.ndarray:
    """``(n, 4)`` planned stance at ``t``: the tick at or before each time."""
    i = np.clip(np.floor(t / motion.dt + 1e-9).astype(np.int64), 0, motion.n_ticks - 1)
    return np.asarray(motion.stance, dtype=bool)[i]


def foot_slip(feet: np.ndarray, stance: np.ndarray, t: np.ndarray, grace_s: float = 0.0) -> float:
    """Max horizontal travel of a foot within one stance phase, from ``grace_s`` after it starts.

    ``feet`` (n, 4, 3) positions, ``stance`` (n, 4) planned stance, ``t`` (n,) times. Each
    stance phase's reference is the foot's position at its first measured sample.
    """
    worst = 0.0
    for leg in range(stance.shape[1]):
        on = stance[:, leg]
        starts = np.flatnonzero(on & ~np.r_[False, on[:-1]])
        phase = np.cumsum(on & ~np.r_[False, on[:-1]]) - 1  # index of the phase each sample is in
        since = t - t[starts[np.clip(phase, 0, None)]] if len(starts) else np.zeros_like(t)
        measured = on & (since >= grace_s - 1e-9)
        if not measured.any():
            continue
        first = np.flatnonzero(measured & ~np.r_[False, measured[:-1]])
        ref_of = np.cumsum(measured & ~np.r_[False, measured[:-1]]) - 1
        ref = feet[first, leg, :2]
        xy = feet[measured, leg, :2]
        worst = max(worst, float(np.max(np.linalg.norm(xy - ref[ref_of[measured]], axis=1))))
    return worst
