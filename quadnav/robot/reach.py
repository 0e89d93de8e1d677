"""The limbs' reach, sampled from the kinematic model and cached per robot.

Sampling: with the torso at its nominal pose (origin, yaw 0) over flat ground, each foot
is moved from its base-state position along ``N_DIRECTIONS`` horizontal directions in
steps of ``STEP`` metres, all four limbs at once in one batched IK solve (foot level
where feet can be oriented). A limb *reaches* radius r in a direction when every sample
up to r solves. Then:

- ``range_radius[i]``: the smallest such radius over directions at nominal height (the
  disc the gait's torso may wander in relative to the planted foot);
- ``foot_radius[i]``: the same, but over torso heights nominal × (1 ± ``HEIGHT_SPREAD``) too
  (a successor foothold stays reachable while the gait moves the torso up and down);
- ``pair_distance[i, j]``: min and max horizontal distance between any reachable sample
  of foot i and of foot j at nominal height (the min never below two foot radii).

``underside`` (``limb_underside.py``): each limb's lowest points in stance, for the step
planner's limb clearance.

The result is cached in memory and on disk (``reach_cache_dir``, keyed by a hash of the
spec and URDF text and ``VERSION``), so a sweep samples each robot once.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.distance import cdist

from quadnav.robot.limb_underside import LimbUnderside, limb_underside
from quadnav.robot.npz_cache import read_npz, write_npz
from quadnav.robot.reach_model import VerticalReach
from quadnav.robot.spec import Reach
from quadnav.robot.torso_reach import torso_reach

if TYPE_CHECKING:
    from quadnav.robot.model import RobotModel


VERSION = 4  # bump when the sampling changes, to invalidate cached files
UNDERSIDE_VERSION = 1  # the same, for the limbs' undersides (limb_underside.py)
N_DIRECTIONS = 24
STEP = 0.02  # metres between samples along a direction
CHUNK = 5  # samples per direction solved in one batch
HEIGHT_SPREAD = 0.075  # fraction of the nominal torso height above and below it (5 cm: robosimian)
# the vertical profile's foot offsets, as fractions of the nominal height (+: foot above its
# nominal place, i.e. the torso that much lower): robosimian -0.39 .. +0.46 m every 6.5 cm,
# sampled coarser than the flat-ground reach (fewer directions, longer steps): it is 14
# heights, and a fresh machine samples each robot once (robosimian: 3 s)
VERTICAL = np.arange(-6, 8) / 10.0
VERTICAL_DIRECTIONS = 8
VERTICAL_STEP = 0.06
_MEMORY: dict[str, Reach] = {}


def compute_reach(model: RobotModel) -> Reach:
    """The model's Reach, from memory, the disk cache or a fresh sampling (a second or so)."""
    key = f"{model.spec.name}-{model.file.digest}-v{VERSION}"
    if key in _MEMORY:
        return _MEMORY[key]
    path = (
        Path(model.reach_cache_dir).expanduser() / f"{key}.npz" if model.reach_cache_dir else None
    )
    reach = read_npz(path, lambda data: _parse(data, path), "reach")
    if reach is None:
        reach = sample_reach(model)
        arrays = {
            "pair_distance": reach.pair_distance,
            "foot_radius": reach.foot_radius,
            "range_radius": reach.range_radius,
            "directional": reach.extras["directional"],
            "vertical_dz": reach.vertical.dz,
            "vertical_ratio": reach.vertical.ratio,
        }
        write_npz(path, arrays, "reach")
    # the underside is a file of its own (its sampling changes more often than the reach's);
    # the torso band has its own disk cache
    underside = _underside(
        model, path.with_name(f"{key}-underside-v{UNDERSIDE_VERSION}.npz") if path else None
    )
    reach = replace(reach, underside=underside, torso=torso_reach(model))
    _MEMORY[key] = reach
    return reach


def _underside(model: RobotModel, path: Path | None) -> LimbUnderside:
    """The model's LimbUnderside from ``path``, or sampled (25 fields of 18 postures: 2-3 s
    for robosimian, once per process without the file: every worker of a sweep) and
    written there. An unreadable file is sampled again, never trusted."""
    underside = read_npz(path, LimbUnderside.from_arrays, "underside")
    if underside is None:
        underside = limb_underside(model)
        write_npz(path, underside.to_arrays(), "underside")
    return underside


def _parse(data, path: Path) -> Reach:
    return Reach(
        data["pair_distance"],
        data["foot_radius"],
        data["range_radius"],
        {"directional": data["directional"], "cached": str(path)},
        vertical=VerticalReach(data["vertical_dz"], data["vertical_ratio"]),
    )


def _solve_grid(
    model: RobotModel, height: float, offsets: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """IK for every offset ``(m, 2)`` applied to all four base-state feet; ok ``(m, 4)`` and
    the sample points ``(m, 4, 2)`` in the torso frame."""
    base = model.spec.base_state
    points = base[None, :, :] + offsets[:, None, :]
    m = len(offsets)
    # torso frame, torso at `height` over flat ground at z = 0, yaw 0: targets are foot origins
    targets = np.concatenate([points, np.full((m, 4, 1), model.sole_offset - height)], axis=-1)
    rotations = None
    if model.spec.foot_orientation:
        rotations = np.broadcast_to(
            model.level_foot_rotations(model.nominal_torso(0, 0, 0)), (m, 4, 3, 3)
        )
    q0 = np.broadcast_to(model.nominal_q().reshape(4, -1), (m, 4, model.n_limb_joints))
    # fewer iterations than a run's IK: samples beyond the reach would otherwise use them all
    s = replace(model.settings, max_iterations=min(model.settings.max_iterations, 30))
    _, perr, rerr, _ = model.chains.solve(
        targets, rotations, q0, model._lower4, model._upper4, model.nominal_q().reshape(4, -1), s
    )
    return (perr < s.tolerance) & (rerr < s.angle_tolerance), points


def sample_reach(model: RobotModel) -> Reach:
    """Sample the reach (see the module docstring)."""
    angles = np.linspace(0, 2 * np.pi, N_DIRECTIONS, endpoint=False)
    dirs = np.column_stack([np.cos(angles), np.sin(angles)])
    h0 = model.spec.nominal_height
    heights = (h0, h0 * (1 - HEIGHT_SPREAD), h0 * (1 + HEIGHT_SPREAD))
    directional = np.zeros((len(heights), N_DIRECTIONS, 4))
    alive = np.ones((len(heights), N_DIRECTIONS, 4), dtype=bool)
    samples: list[np.ndarray] = [model.spec.base_state[None].copy()]  # reachable points at h0
    r0 = 0.0
    # grow the radius a chunk at a time until every direction of every limb has failed
    while alive.any() and r0 < 3.0:
        radii = r0 + np.arange(1, CHUNK + 1) * STEP
        offsets = (dirs[:, None, :] * radii[None, :, None]).reshape(-1, 2)  # direction-major
        for h_i, h in enumerate(heights):
            if not alive[h_i].any():
                continue
            ok, points = _solve_grid(model, h, offsets)
            ok = ok.reshape(N_DIRECTIONS, CHUNK, 4) & alive[h_i][:, None, :]
            run = np.cumprod(ok, axis=1).astype(bool)  # reachable without a gap from the base state
            n_ok = run.sum(axis=1)
            directional[h_i] = np.where(n_ok > 0, radii[np.maximum(n_ok - 1, 0)], directional[h_i])
            alive[h_i] &= n_ok == CHUNK
            if h_i == 0:
                samples.append(np.where(ok.reshape(-1, 4)[..., None], points, np.nan))
        r0 = radii[-1]
    range_radius = directional[0].min(axis=0)
    foot_radius = directional.min(axis=(0, 1))
    vertical = _vertical_profile(model, float(range_radius.min()))
    allpts = np.concatenate(samples)  # (m, 4, 2), NaN where unreachable
    pair = np.zeros((4, 4, 2))
    floor = 2 * model.spec.foot_radius
    for i in range(4):
        pi = allpts[~np.isnan(allpts[:, i, 0]), i]
        for j in range(4):
            if i != j:
                d = cdist(pi, allpts[~np.isnan(allpts[:, j, 0]), j])
                pair[i, j] = (max(float(d.min()), floor), float(d.max()))
    return Reach(pair, foot_radius, range_radius, {"directional": directional}, vertical=vertical)


def _vertical_profile(model: RobotModel, flat_radius: float) -> VerticalReach:
    """``Reach.vertical``: at each foot offset ``VERTICAL * nominal_height``, how far the
    torso may wander from the feet's nominal places (the least radius over limbs and
    directions, every sample up to it solved), over ``flat_radius``."""
    h0 = model.spec.nominal_height
    dz = VERTICAL * h0
    angles = np.linspace(0, 2 * np.pi, VERTICAL_DIRECTIONS, endpoint=False)
    dirs = np.column_stack([np.cos(angles), np.sin(angles)])
    ratio = np.zeros(len(dz))
    for k, offset in enumerate(dz):
        height = h0 - offset  # a foot dz above its nominal place: the torso dz lower
        ok, _ = _solve_grid(model, height, np.zeros((1, 2)))
        if not ok.all():  # the base state itself is out of reach at this height
            continue
        radius, alive = 0.0, True
        while alive and radius < 3.0:
            step = radius + VERTICAL_STEP
            ok, _ = _solve_grid(model, height, dirs * step)
            alive = bool(ok.all())
            radius = step if alive else radius
        # then the last coarse step in STEP's: the flat radius is known to STEP, and a ratio
        # off by a coarse step shrank every circle of a foot a few cm below the others
        for fine in radius + np.arange(1, round(VERTICAL_STEP / STEP)) * STEP:
            ok, _ = _solve_grid(model, height, dirs * fine)
            if not ok.all():
                break
            radius = float(fine)
        ratio[k] = radius / max(flat_radius, 1e-9)
    # never below the ellipse of the robot's vertical_range: the samples move all four feet
    # at once, while the crawl sets the torso's height and tilt for the stance, so a foot a
    # few centimetres off the others loses less than the samples say (every world walked
    # cleanly with the ellipse there); far off, the samples are the truth and the ellipse,
    # 0 beyond vertical_range, refused steps the limbs can take
    vr = float(model.spec.vertical_range)
    ellipse = np.sqrt(np.clip(1.0 - (dz / vr) ** 2, 0.0, 1.0))
    return VerticalReach(dz, np.maximum(ratio, ellipse))
