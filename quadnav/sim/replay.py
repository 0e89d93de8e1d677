"""What the physics replays (``sim=pybullet``, ``sim=mujoco``) share: all but the engine.

A replay starts the robot in the motion's first configuration, lets it settle, then has its
joints track the motion (linearly interpolated between the motion's ticks) at every physics
step, torso free. :class:`PhysicsReplay` holds what does not depend on the engine:

- the parameters every engine takes (time step, gravity, friction, settling and holding
  times, the fall checks, foot-slip grace) and their validation;
- the tracking loop (:meth:`PhysicsReplay.track`): joint targets per step, the early stop on a
  fall, and the recorded ``trace`` — an engine supplies one function that commands the
  joints, steps once and reads the torso, joints, feet and contact forces back;
- the measures (:meth:`PhysicsReplay.fall_checks`, :meth:`PhysicsReplay.measure`): the
  ``sim_*`` result columns from a recorded trace against the plan, so that every engine's
  columns mean the same thing and ``quadnav.verdict`` and the tables read them unchanged.

``replay`` returns those columns plus ``sim_wall_s`` and ``"trace"``, a dict of arrays at the
physics rate for the MCAP writer: ``t`` (n,) motion seconds (0 = the motion's first tick; the
settling before it is not recorded), ``torso`` (n, 7) simulated poses (xyzw), ``joints`` (n,
n_joints) measured positions, ``feet`` (n, 4, 3) foot link origins, ``contacts`` (n, 4) bool
(foot touches the world), ``contact_force`` (n, 4) and ``body_contact_force`` (n,) normal
forces in newtons (feet; every other link), ``joints_cmd`` (n, n_joints) the targets, ``dt``
and ``weight_n``.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from quadnav.errors import ConfigError, InputError
from quadnav.sim.base import Simulator
from quadnav.world.world import World

# one physics step: (joint targets, joint velocities) -> torso (7,), joints (n_joints,),
# feet (4, 3), foot normal forces (4,), normal force on every other link (a float)
StepFn = Callable[[np.ndarray, np.ndarray], tuple[Any, Any, Any, Any, float]]


def require_positive(**values: float) -> None:
    """ConfigError ``sim.<key>=<value>: must be > 0`` for the first value that is not."""
    for key, value in values.items():
        if not (np.isfinite(value) and value > 0):
            raise ConfigError(f"sim.{key}={value}: must be > 0")


def require_non_negative(**values: float) -> None:
    """ConfigError ``sim.<key>=<value>: must be >= 0`` for the first value that is not."""
    for key, value in values.items():
        if not (np.isfinite(value) and value >= 0):
            raise ConfigError(f"sim.{key}={value}: must be >= 0")


class PhysicsReplay(Simulator):
    """A Simulator that replays the motion in a physics engine; see the module docstring.

    A subclass sets ``option`` (its ``sim=`` name, for messages), validates its own
    parameters and implements :meth:`_simulate`, which loads the world and the robot, settles
    and calls :meth:`track`.
    """

    option = "physics"
    default_time_step = "1/240"  # for the time_step message

    def __init__(
        self,
        time_step: float,
        gravity: float,
        lateral_friction: float,
        settle_s: float,
        hold_s: float,
        drop_m: float,
        fall_tilt_deg: float,
        fall_height_frac: float,
        fall_unplanned_load_frac: float | None,
        fall_unplanned_load_s: float,
        stop_on_fall: bool,
        slip_grace_s: float,
        max_force: float | None,
        solver_iterations: int,
    ) -> None:
        require_positive(
            time_step=time_step, lateral_friction=lateral_friction, fall_tilt_deg=fall_tilt_deg
        )
        require_non_negative(
            settle_s=settle_s,
            hold_s=hold_s,
            drop_m=drop_m,
            slip_grace_s=slip_grace_s,
            fall_height_frac=fall_height_frac,
            fall_unplanned_load_s=fall_unplanned_load_s,
        )
        if time_step > 0.02:
            raise ConfigError(
                f"sim.time_step={time_step}: too coarse for contact "
                f"(use <= 0.02 s; {self.default_time_step} default)"
            )
        if fall_unplanned_load_frac is not None and not 0 < fall_unplanned_load_frac <= 1:
            raise ConfigError(
                f"sim.fall_unplanned_load_frac={fall_unplanned_load_frac}: "
                "must be in (0, 1] or null (off)"
            )
        if max_force is not None and not max_force > 0:
            raise ConfigError(
                f"sim.max_force={max_force}: must be > 0 (N or N m) or null for the URDF effort"
            )
        if int(solver_iterations) < 1:
            raise ConfigError(f"sim.solver_iterations={solver_iterations}: must be >= 1")
        self.max_force = None if max_force is None else float(max_force)
        self.solver_iterations = int(solver_iterations)
        self.time_step, self.gravity = float(time_step), float(gravity)
        self.lateral_friction = float(lateral_friction)
        self.settle_s, self.hold_s, self.drop_m = float(settle_s), float(hold_s), float(drop_m)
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
        check_motion(motion, robot, self.option)
        wall0 = time.perf_counter()
        trace = self._simulate(motion, world, robot)
        result = self.measure(trace, motion, world, robot)
        result["sim_wall_s"] = time.perf_counter() - wall0
        result["trace"] = trace
        return result

    def _simulate(self, motion, world: World, robot) -> dict:
        """Load, settle, :meth:`track`; return the trace. The engine's part."""
        raise NotImplementedError

    def track(
        self, motion, robot, weight: float, step: StepFn, check_every: int | None = None
    ) -> dict:
        """Track the motion's joints at every physics step with ``step``; record the trace.

        ``weight`` is the robot's weight (N). With ``stop_on_fall`` the replay ends at the
        first step the fall checks fire, checked every ``check_every`` steps (default: every
        50 ms, plenty to stop early).
        """
        dt = self.time_step
        n = int(np.floor((motion.duration_s + self.hold_s) / dt + 1e-9)) + 1
        t = dt * np.arange(n)
        q_cmd, qd_cmd = interpolate_joints(motion, t)
        plan = planned_torso(motion, t)
        stance = stance_at(motion, t)
        n_joints = q_cmd.shape[1]
        torso = np.zeros((n, 7))
        q_meas = np.zeros((n, n_joints))
        foot_pos = np.zeros((n, 4, 3))
        contact_force = np.zeros((n, 4))
        body_force = np.zeros(n)  # normal force on every other link: knees, shins, torso
        every = check_every or max(1, int(round(0.05 / dt)))
        window = int(self.fall_unplanned_load_s / dt) + 1
        last = n
        for k in range(n):
            torso[k], q_meas[k], foot_pos[k], contact_force[k], body_force[k] = step(
                q_cmd[k], qd_cmd[k]
            )
            if self.stop_on_fall and k % every == 0:
                span = slice(max(0, k - window), k + 1)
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
            checks["unplanned_support"] = run_length(loaded) >= need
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


def check_motion(motion, robot, option: str = "physics") -> None:
    """InputError for a motion a replay cannot track: empty, the wrong joints, NaN or inf."""
    if motion is None or motion.n_ticks < 1:
        raise InputError(f"sim={option}: the motion is empty; nothing to replay")
    if motion.joints.shape[1] != len(robot.joint_names):
        raise InputError(
            f"sim={option}: the motion has {motion.joints.shape[1]} joints per tick, "
            f"robot {robot.spec.name} has {len(robot.joint_names)}"
        )
    if not (np.all(np.isfinite(motion.joints)) and np.all(np.isfinite(motion.torso))):
        raise InputError(f"sim={option}: the motion has NaN or inf joint positions or torso poses")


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


def run_length(flags: np.ndarray) -> np.ndarray:
    """For a boolean series, how many consecutive samples up to and including each one are True."""
    idx = np.arange(len(flags))
    last_false = np.maximum.accumulate(np.where(flags, -1, idx))
    return idx - last_false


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
