"""``sim=mujoco``: the physics replay of ``sim=pybullet``, in MuJoCo.

The same replay (``quadnav.sim.replay``: the robot starts in the motion's first
configuration a little above its planned pose, settles, then its joints track the motion,
torso free), the same ``sim_*`` columns and the same ``"trace"`` for the MCAP writer's
``/sim/...`` topics; only the engine differs:

- the robot is the URDF its spec points to, read by MuJoCo's own URDF importer (fixed
  joints kept, so the foot links are bodies; a free joint added under the torso; collision
  geometry only). Inertia, joint limits, damping and friction are the URDF's;
- the world is ``quadnav.sim.mujoco_world``: the terrain as one height field, the convex
  obstacles as mesh geoms. The robot collides with the world, not with itself (pybullet's
  replay loads the URDF without self-collision too);
- each joint has a position actuator, ``kp (q_target - q) + kv (qd_target - qd)``, clamped
  to the URDF's effort (``max_force`` overrides it). pybullet's position control is a
  velocity constraint, stiff up to the force limit; a PD servo as stiff needs the implicit
  integrator (``implicitfast``: the ``kv`` term is integrated implicitly) and some rotor
  ``armature`` on each joint, without which the light wrist and foot links of robosimian
  (0.5 kg) ring at ``kp`` = 20,000 N m/rad;
- contacts are MuJoCo's soft contacts with elliptic friction cones; ``impratio`` > 1
  stiffens friction against normal force, which keeps a loaded stance foot from creeping
  (MuJoCo's answer to pybullet's friction anchor).

Foot contact forces are the normal components of the contacts between a foot's geoms and
the world (``mj_contactForce``), summed per foot; every other robot link's go into
``body_contact_force``.
"""

from __future__ import annotations

import mujoco
import numpy as np

from quadnav.errors import ConfigError, InputError
from quadnav.sim.mujoco_world import WORLD_CONAFFINITY, WORLD_CONTYPE, add_world
from quadnav.sim.replay import PhysicsReplay, require_non_negative, require_positive
from quadnav.world.world import World

CONES = {"elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC, "pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL}
INTEGRATORS = {
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
}


class MujocoSimulator(PhysicsReplay):
    """Physics replay of a Motion in MuJoCo (``sim=mujoco``); see the module docstring."""

    option = "mujoco"
    default_time_step = "0.002"

    def __init__(
        self,
        time_step: float = 0.002,
        gravity: float = -9.81,
        lateral_friction: float = 1.0,
        torsional_friction: float = 0.0,
        settle_s: float = 0.5,
        hold_s: float = 0.5,
        drop_m: float = 0.005,
        kp: float = 60000.0,
        kv: float = 300.0,
        armature: float = 0.3,
        max_force: float | None = None,
        integrator: str = "implicitfast",
        cone: str = "elliptic",
        impratio: float = 10.0,
        solver_iterations: int = 100,
        noslip_iterations: int = 0,
        contact_timeconst: float = 0.01,
        hfield_resolution: float = 0.02,
        fall_tilt_deg: float = 20.0,
        fall_height_frac: float = 0.5,
        fall_unplanned_load_frac: float | None = 0.25,
        fall_unplanned_load_s: float = 0.2,
        stop_on_fall: bool = True,
        slip_grace_s: float = 0.05,
    ) -> None:
        require_positive(
            kp=kp, impratio=impratio, contact_timeconst=contact_timeconst,
            hfield_resolution=hfield_resolution,
        )  # fmt: skip
        require_non_negative(kv=kv, armature=armature, torsional_friction=torsional_friction)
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
        if int(noslip_iterations) < 0:
            raise ConfigError(f"sim.noslip_iterations={noslip_iterations}: must be >= 0")
        if integrator not in INTEGRATORS:
            raise ConfigError(f"sim.integrator={integrator!r}: one of {', '.join(INTEGRATORS)}")
        if cone not in CONES:
            raise ConfigError(f"sim.cone={cone!r}: one of {', '.join(CONES)}")
        if contact_timeconst < 2 * time_step:
            raise ConfigError(
                f"sim.contact_timeconst={contact_timeconst}: must be at least twice "
                f"sim.time_step={time_step} (MuJoCo would stiffen it to that anyway)"
            )
        self.torsional_friction = float(torsional_friction)
        self.kp, self.kv, self.armature = float(kp), float(kv), float(armature)
        self.integrator, self.cone = integrator, cone
        self.impratio = float(impratio)
        self.noslip_iterations = int(noslip_iterations)
        self.contact_timeconst = float(contact_timeconst)
        self.hfield_resolution = float(hfield_resolution)

    # ---- the model ----------------------------------------------------------------------------
    def build_model(self, world: World, robot) -> mujoco.MjModel:
        """The MuJoCo model of ``world`` with ``robot`` on a free joint, one actuator a joint."""
        urdf = str(robot.spec.urdf)
        try:
            spec = mujoco.MjSpec.from_file(urdf)
        except Exception as exc:  # MuJoCo raises ValueError for what its importer refuses
            raise InputError(f"robot URDF {urdf}: MuJoCo cannot load it ({exc})") from exc
        spec.compiler.fusestatic = False  # keep the foot links (fixed joints) as bodies
        spec.compiler.discardvisual = True
        torso = spec.worldbody.first_body()
        if torso is None:
            raise InputError(f"robot URDF {urdf}: MuJoCo found no link in it")
        torso.add_freejoint(name="quadnav_free")
        robot_bodies = _subtree(torso)
        for body in robot_bodies:
            for geom in body.geoms:
                geom.contype, geom.conaffinity = WORLD_CONAFFINITY, WORLD_CONTYPE
                geom.friction = [self.lateral_friction, self.torsional_friction, 0.0]
                geom.condim = 4 if self.torsional_friction > 0 else 3
        joints = {j.name: j for body in robot_bodies for j in body.joints}
        links = {b.name for b in robot_bodies}
        missing = [n for n in robot.joint_names if n not in joints]
        missing += [n for n in robot.spec.foot_links if n not in links]
        if missing:
            raise InputError(f"robot URDF {urdf}: has no joint or link named {', '.join(missing)}")
        for name in robot.joint_names:
            joint = joints[name]
            joint.armature = self.armature
            if self.max_force is not None:
                limit = self.max_force
            elif joint.actfrclimited != mujoco.mjtLimited.mjLIMITED_FALSE:  # the URDF's effort
                limit = float(max(abs(joint.actfrcrange[0]), abs(joint.actfrcrange[1])))
            else:
                limit = 0.0
            if not limit > 0:
                raise InputError(
                    f"robot URDF {urdf}: joint {name} has no effort limit; set sim.max_force"
                )
            # ctrl = q_target + kv / kp * qd_target: force = kp (q_t - q) + kv (qd_t - qd)
            spec.add_actuator(
                name=f"servo/{name}",
                target=name,
                trntype=mujoco.mjtTrn.mjTRN_JOINT,
                gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                gainprm=[self.kp] + [0.0] * 9,
                biasprm=[0.0, -self.kp, -self.kv] + [0.0] * 7,
                forcelimited=mujoco.mjtLimited.mjLIMITED_TRUE,
                forcerange=[-limit, limit],
            )
        friction = (self.lateral_friction, self.torsional_friction, 0.0)
        add_world(spec, world, self.hfield_resolution, friction=friction)
        opt = spec.option
        opt.timestep = self.time_step
        opt.gravity = [0.0, 0.0, self.gravity]
        opt.integrator = INTEGRATORS[self.integrator]
        opt.cone = CONES[self.cone]
        opt.impratio = self.impratio
        opt.iterations = self.solver_iterations
        opt.noslip_iterations = self.noslip_iterations
        for geom in spec.geoms:
            geom.solref = [self.contact_timeconst, 1.0]
        try:
            return spec.compile()
        except Exception as exc:
            raise InputError(f"robot URDF {urdf}: MuJoCo cannot compile it ({exc})") from exc

    # ---- the stage ----------------------------------------------------------------------------
    def _simulate(self, motion, world: World, robot) -> dict:
        model = self.build_model(world, robot)
        data = mujoco.MjData(model)
        qadr = np.array([model.joint(n).qposadr[0] for n in robot.joint_names])
        actuators = np.array([model.actuator(f"servo/{n}").id for n in robot.joint_names])
        feet = np.array([model.body(n).id for n in robot.spec.foot_links])
        free = model.joint("quadnav_free")
        torso_body = int(free.bodyid[0])
        robot_body = model.body_rootid == torso_body  # per body: is it the robot's
        # per geom: 0..3 a foot's, 4 another robot link's, -1 the world's
        slot = np.where(robot_body[model.geom_bodyid], 4, -1)
        for i, b in enumerate(feet):
            slot[model.geom_bodyid == b] = i
        weight = abs(self.gravity) * float(model.body_mass[robot_body].sum())

        start = np.asarray(motion.torso[0], dtype=np.float64)
        p0 = int(free.qposadr[0])
        data.qpos[p0 : p0 + 3] = start[:3] + [0.0, 0.0, self.drop_m]
        data.qpos[p0 + 3 : p0 + 7] = _wxyz(start[3:7])
        data.qpos[qadr] = motion.joints[0]
        mujoco.mj_forward(model, data)
        ratio = self.kv / self.kp
        # settle: hold the first configuration and come to rest on the ground
        data.ctrl[actuators] = motion.joints[0]
        for _ in range(int(round(self.settle_s / self.time_step))):
            mujoco.mj_step(model, data)

        pyramidal = self.cone == "pyramidal"

        def step(q: np.ndarray, qd: np.ndarray):
            data.ctrl[actuators] = q + ratio * qd
            mujoco.mj_step(model, data)
            pose = data.qpos[p0 : p0 + 7]
            force = np.zeros(5)  # the four feet, then every other robot link
            ncon = data.ncon
            if ncon:
                slots = slot[data.contact.geom[:ncon]]
                mine = ((slots[:, 0] >= 0) != (slots[:, 1] >= 0)) & (
                    data.contact.efc_address[:ncon] >= 0
                )
                if mine.any():
                    normal = _normal_forces(data, np.flatnonzero(mine), pyramidal)
                    np.add.at(force, slots[mine].max(axis=1), normal)
            return (
                (*pose[:3], *pose[4:7], pose[3]),
                data.qpos[qadr],
                data.xpos[feet],
                force[:4],
                force[4],
            )

        return self.track(motion, robot, weight, step)


def _normal_forces(data: mujoco.MjData, contacts: np.ndarray, pyramidal: bool) -> np.ndarray:
    """The normal forces (N) of ``contacts`` (indices into ``data.contact``), as
    ``mj_contactForce`` gives them: an elliptic cone's first constraint row is the normal
    force; a pyramid's edges each carry a part of it."""
    adr = data.contact.efc_address[contacts]
    if not pyramidal:
        return data.efc_force[adr]
    dim = data.contact.dim[contacts]
    edges = np.maximum(2 * (dim - 1), 1)
    return np.array([data.efc_force[a : a + e].sum() for a, e in zip(adr, edges, strict=True)])


def _wxyz(xyzw: np.ndarray) -> np.ndarray:
    return np.array([xyzw[3], xyzw[0], xyzw[1], xyzw[2]])


def _subtree(body) -> list:
    """``body`` and every body below it (an MjsBody's tree)."""
    out, stack = [], [body]
    while stack:
        b = stack.pop()
        out.append(b)
        stack.extend(b.bodies)
    return out
