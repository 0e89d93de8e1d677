"""Robot layer timings: IK solves per second and collision checks per second per backend.

    PYTHONPATH=. python benchmarks/bench_robot.py [--robot robosimian] [--n 300]

IK: (a) "cold" solves of random reachable stances (feet within 0.15 m of the base state,
torso jiggled) seeded from the nominal posture; (b) "tracking" solves, seeded with the
previous tick's answer, as the gait calls it. Collision: a full self + environment
check of the same stances on flat ground with one obstacle, every backend.
Targets (issue 3): full 4-foot IK < 1 ms on average; full check < 1 ms (fastest backend).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
import trimesh

from quadnav.collision.fcl_backend import FclChecker
from quadnav.collision.pybullet_backend import PybulletChecker
from quadnav.collision.trimesh_backend import TrimeshChecker
from quadnav.robot.model import RobotModel
from quadnav.robot.transforms import yaw_quat
from quadnav.world.world import World


def stances(model: RobotModel, n: int, rng: np.random.Generator):
    out = []
    for _ in range(n):
        torso = model.nominal_torso(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), 0.0)
        torso[2] += rng.uniform(-0.03, 0.03)
        torso[3:] = yaw_quat(rng.uniform(-0.3, 0.3))
        feet = model.foot_positions(model.nominal_torso(0, 0, 0), model.nominal_q())
        feet[:, :2] += rng.uniform(-0.15, 0.15, (4, 2)) * float(
            np.max(np.abs(model.spec.base_state))
        )
        out.append((torso, feet))
    return out


class Clock:
    """Wall and CPU time of a block: on a shared machine the CPU time is the fair number."""

    def __enter__(self):
        self.wall, self.cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc):
        self.wall, self.cpu = time.perf_counter() - self.wall, time.process_time() - self.cpu


def bench_ik(model: RobotModel, cases) -> dict[str, float]:
    with Clock() as cold:
        results = [model.ik(torso, feet) for torso, feet in cases]
    # tracking: the torso creeps 5 mm per tick, seeded with the previous answer
    torso, feet = cases[0][0].copy(), cases[0][1]
    q = model.ik(torso, feet).q
    iters = 0
    with Clock() as track:
        for k in range(len(cases)):
            torso[0] += 0.005 * (1 if (k // 20) % 2 == 0 else -1)
            res = model.ik(torso, feet, seed=q)
            q, iters = res.q, iters + res.iterations
    # the same tracking targets, every tick in one ik_batch call (the gait's phases)
    torso = cases[0][0].copy()
    torsos = []
    for k in range(len(cases)):
        torso[0] += 0.005 * (1 if (k // 20) % 2 == 0 else -1)
        torsos.append(torso.copy())
    torsos = np.array(torsos)
    q0 = model.ik(cases[0][0], feet).q
    with Clock() as batch:
        _, ok, _ = model.ik_batch(torsos, np.broadcast_to(feet, (len(cases), 4, 3)), seed=q0)
    return {
        "batch_ms": 1e3 * batch.wall / len(cases),
        "batch_cpu_ms": 1e3 * batch.cpu / len(cases),
        "batch_ok": float(np.mean(ok)),
        "cold_ms": 1e3 * cold.wall / len(cases),
        "cold_cpu_ms": 1e3 * cold.cpu / len(cases),
        "track_cpu_ms": 1e3 * track.cpu / len(cases),
        "cold_ok": float(np.mean([r.ok for r in results])),
        "cold_iters": float(np.mean([r.iterations for r in results])),
        "track_ms": 1e3 * track.wall / len(cases),
        "track_iters": iters / len(cases),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", default="robosimian")
    parser.add_argument("--n", type=int, default=300)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    model = RobotModel(args.robot)
    print(
        f"robot={args.robot}  joints={len(model.joint_names)}  "
        f"load average={os.getloadavg()[0]:.2f} on {os.cpu_count()} cpus"
    )
    cases = stances(model, args.n, rng)
    ik = bench_ik(model, cases)
    print(
        f"IK cold (seed nominal): {ik['cold_ms']:.3f} ms/solve wall "
        f"({ik['cold_cpu_ms']:.3f} cpu) = "
        f"{1e3 / ik['cold_cpu_ms']:.0f} solves/s cpu, "
        f"ok {100 * ik['cold_ok']:.0f}%, {ik['cold_iters']:.1f} iterations"
    )
    print(
        f"IK tracking (seed previous): {ik['track_ms']:.3f} ms/solve wall "
        f"({ik['track_cpu_ms']:.3f} cpu) = "
        f"{1e3 / ik['track_cpu_ms']:.0f} solves/s cpu, "
        f"{ik['track_iters']:.1f} iterations"
    )
    print(
        f"IK tracking, one ik_batch call: {ik['batch_ms']:.3f} ms/tick wall "
        f"({ik['batch_cpu_ms']:.3f} cpu), ok {100 * ik['batch_ok']:.0f}%"
    )
    ground = trimesh.creation.box(extents=(10.0, 10.0, 1.0))
    ground.apply_translation((0, 0, -0.5))
    block = trimesh.creation.box(extents=(0.3, 0.3, 0.3))
    block.apply_translation((1.2, 0.0, 0.15))
    world = World("bench", [ground], (-5, -5, 5, 5), (0, 0, 0), (1, 0, 0), {"block": block})
    postures = [(torso, model.ik(torso, feet).q) for torso, feet in cases]
    stance = np.array([True, True, False, True])
    for cls in (FclChecker, PybulletChecker, TrimeshChecker):
        checker = cls(model, world)
        checker.check(*postures[0], stance)  # warm up
        with Clock() as c:
            hits = sum(bool(checker.check(torso, q, stance).env_links) for torso, q in postures)
        wall, cpu = c.wall / len(postures), c.cpu / len(postures)
        print(
            f"collision {cls.name:8s}: {1e3 * wall:.3f} ms/check wall ({1e3 * cpu:.3f} cpu) = "
            f"{1 / cpu:.0f} checks/s cpu  ({hits} with env contact)"
        )
        torsos = np.array([t for t, _ in postures])
        qs = np.array([q for _, q in postures])
        with Clock() as c:
            _, env = checker.check_batch(torsos, qs, np.broadcast_to(stance, (len(postures), 4)))
        print(
            f"  check_batch {cls.name:8s}: {1e3 * c.wall / len(postures):.3f} ms/config wall "
            f"({1e3 * c.cpu / len(postures):.3f} cpu)  ({int(env.sum())} with env contact)"
        )
        checker.close()
    with Clock() as c:
        for torso, q in postures:
            model.link_matrices(torso, q)
    print(
        f"FK of all links: {1e6 * c.wall / len(postures):.0f} us wall "
        f"({1e6 * c.cpu / len(postures):.0f} cpu)"
    )


if __name__ == "__main__":
    main()
