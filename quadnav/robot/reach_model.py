"""The limbs' reach in 3-D: range circles shrunk by a foot's height, and hip-to-wrist bands.

``Reach.range_radius`` is sampled with the torso at its nominal height over flat ground,
so on rough terrain a foot that sits well above or below its nominal place is still said
to be in range. Two models fix that, both used by the gait and the step planner:

- ``effective_range_radius``: the range circle of a foot ``dz`` above (+) or below (-) its
  nominal place (the torso's height minus the nominal height). By default it reads the
  profile sampled from the model (``VerticalReach``, ``Reach.vertical``): on robosimian
  0.34 m at +0.1 m, 0.20 m at +0.25 m, 0.14 m at -0.25 m (0.30 m at nominal). Given only a
  number, the robot's ``vertical_range``, it is the ellipse
  ``r * sqrt(1 - (dz / vertical_range)^2)``, 0 beyond, the torso rotation's range model,
  which says 0 at 0.25 m either way: a step down 0.35 m from a terrace, lift-off and
  landing served from one torso pose, was refused where the limbs can take it.
- ``ReachBand`` / ``reach_band(model)``: each limb's band of distance, per direction,
  from its hip (the first joint's origin) to its wrist (the point the foot's orientation
  fixes: the foot link origin for a position-only limb), sampled once per robot with batched IK and
  cached. A torso pose serves a foot when every limb's hip-to-wrist distance lies inside
  its band: ``band_slack`` says by how much, for any batch of candidate poses.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from quadnav.robot.npz_cache import read_npz, write_npz

if TYPE_CHECKING:
    from quadnav.robot.model import RobotModel


VERSION = 2  # bump when the sampling changes, to invalidate cached files
N_AZIMUTH = 24  # directions around the hip (torso frame): every 15 degrees
N_ELEVATION = 9  # elevations from straight down to ELEVATION_SPAN[1]
ELEVATION_SPAN = (-np.pi / 2, np.pi / 12)  # rad: feet are below their hips
DISTANCE_SPAN = (0.3, 1.6)  # sampled distances, as fractions of the base state's
DISTANCE_STEP = 0.04  # ... in steps of this fraction (robosimian: 2.5 cm)
_MEMORY: dict[str, ReachBand] = {}


@dataclass(frozen=True, eq=False)
class VerticalReach:
    """The range circles' radius against a foot's vertical offset, sampled from the model
    (``Reach.vertical``): ``ratio[i]`` is the radius at a foot ``dz[i]`` above (+) or below
    its nominal place, as a fraction of the flat-ground radius, the least over limbs and
    directions. Robosimian: 1.13 at +0.1 m (a bent leg reaches further out), 0.67 at
    +0.25 m and 0.47 at -0.25 m, where the ellipse of a 0.25 m vertical range says 0."""

    dz: np.ndarray  # (k,) increasing, metres
    ratio: np.ndarray  # (k,)

    def radius(self, range_radius: np.ndarray, vertical_offset: np.ndarray) -> np.ndarray:
        r = np.interp(vertical_offset, self.dz, self.ratio, left=0.0, right=0.0)
        return np.asarray(range_radius, dtype=np.float64) * r


def effective_range_radius(
    range_radius: np.ndarray,
    vertical_offset: np.ndarray,
    vertical_range: float | VerticalReach,
) -> np.ndarray:
    """Horizontal radius of each range circle given its foot's vertical offset.

    ``range_radius`` ``(..., k)`` (or ``(k,)``): the flat-ground radii (``Reach.range_radius``
    of each circle's limb); ``vertical_offset`` ``(..., k)``: each foot's height minus its
    nominal height (torso z - nominal height), metres, + above; ``vertical_range``: the
    sampled profile (``Reach.vertical``), or the offset at which the limb is out of range
    (``RobotSpec.vertical_range``: the ellipse). Broadcasts; returns radii >= 0 (0: that
    foot cannot be served at that torso height at all).
    """
    if isinstance(vertical_range, VerticalReach):
        return vertical_range.radius(range_radius, vertical_offset)
    if not vertical_range > 0:
        raise ValueError(f"vertical_range={vertical_range}: must be > 0")
    u = np.asarray(vertical_offset, dtype=np.float64) / float(vertical_range)
    return np.asarray(range_radius, dtype=np.float64) * np.sqrt(np.clip(1.0 - u * u, 0.0, 1.0))


@dataclass(frozen=True, eq=False)
class ReachBand:
    """Each limb's reachable band of hip-to-wrist distance, per direction (limb order 1..4).

    ``hip`` ``(4, 3)``: the first joint's origin in the torso frame; ``wrist`` ``(3,)``: the
    wrist in the foot link's frame (zeros for a limb that cannot orient its foot: the foot
    link origin); ``sole_offset``: the foot link origin above the sole point (m);
    ``azimuth`` ``(a,)`` and ``elevation`` ``(e,)`` (rad, torso frame) span the direction
    grid of ``low``/``high`` ``(4, a, e)``: the band of distance (m) along each direction
    (``low > high`` where no distance is reachable); ``nominal`` ``(4,)``: the base state's.
    """

    hip: np.ndarray
    wrist: np.ndarray
    sole_offset: float
    azimuth: np.ndarray
    elevation: np.ndarray
    low: np.ndarray
    high: np.ndarray
    nominal: np.ndarray


def hip_wrist_vectors(
    torso_pos: np.ndarray,
    torso_rot: np.ndarray,
    feet: np.ndarray,
    foot_rot: np.ndarray,
    band: ReachBand,
    limbs: np.ndarray | None = None,
) -> np.ndarray:
    """``(..., k, 3)`` hip-to-wrist vectors in the torso frame, for torsos at ``torso_pos``
    ``(..., 3)`` turned by ``torso_rot`` ``(..., 3, 3)``, sole points ``feet`` ``(..., k, 3)``
    with foot link rotations ``foot_rot`` ``(..., k, 3, 3)`` (world; broadcast), served by
    ``limbs`` ``(k,)`` (1..4; default 1, 2, 3, 4)."""
    limbs = np.arange(1, 5) if limbs is None else np.asarray(limbs)
    wrist = feet + band.sole_offset * np.array([0.0, 0.0, 1.0]) + foot_rot @ band.wrist
    rel = wrist - np.asarray(torso_pos)[..., None, :]  # world, from the torso centre
    local = np.einsum("...ji,...kj->...ki", torso_rot, rel)  # R^T rel
    return local - band.hip[limbs - 1]


def band_bounds(
    vectors: np.ndarray, band: ReachBand, limbs: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(distance, low, high)``, each ``(..., k)``: the length of each hip-to-wrist vector
    ``(..., k, 3)`` (torso frame, limb ``limbs[j]``, default 1..4) and its limb's band along
    that direction, read bilinearly (``low > high`` towards a direction the limb cannot
    reach at all)."""
    v = np.asarray(vectors, dtype=np.float64)
    d = np.linalg.norm(v, axis=-1)
    limbs = np.arange(1, 5) if limbs is None else np.asarray(limbs)
    az = np.arctan2(v[..., 1], v[..., 0])
    el = np.arcsin(np.clip(v[..., 2] / np.maximum(d, 1e-12), -1.0, 1.0))
    a, e = band.azimuth, band.elevation
    da, de = a[1] - a[0], e[1] - e[0]
    # azimuth wraps; elevation is clamped to the sampled span (outside it: the edge's band)
    fa = ((az - a[0]) / da) % len(a)
    fe = np.clip((el - e[0]) / de, 0.0, len(e) - 1.0 - 1e-9)
    ia, ie = np.floor(fa).astype(int), np.floor(fe).astype(int)
    wa, we = fa - ia, fe - ie
    ia1 = (ia + 1) % len(a)
    limb = np.broadcast_to(limbs - 1, d.shape)

    def lookup(table: np.ndarray) -> np.ndarray:
        t00, t10 = table[limb, ia, ie], table[limb, ia1, ie]
        t01, t11 = table[limb, ia, ie + 1], table[limb, ia1, ie + 1]
        return (1 - wa) * ((1 - we) * t00 + we * t01) + wa * ((1 - we) * t10 + we * t11)

    return d, lookup(band.low), lookup(band.high)


def band_slack(
    vectors: np.ndarray,
    band: ReachBand,
    limbs: np.ndarray | None = None,
    fold_margin: float = 0.0,
) -> np.ndarray:
    """``(..., k)``: how far inside its band each hip-to-wrist vector ``(..., k, 3)`` (torso
    frame, limb ``limbs[j]``, default 1..4) is, min(d - low, high - d) in metres
    (``band_bounds``); negative outside the band or towards a direction the limb cannot
    reach at all. ``fold_margin`` (m) raises the band's lower end: the IK reaches a folded
    limb whose thigh already touches the torso."""
    d, low, high = band_bounds(vectors, band, limbs)
    return np.minimum(d - low - fold_margin, high - d)


def reach_band(model: RobotModel) -> ReachBand:
    """The model's ReachBand: from memory, the disk cache or a fresh sampling (~10 s)."""
    key = f"{model.spec.name}-{model.file.digest}-band-v{VERSION}"
    if key in _MEMORY:
        return _MEMORY[key]
    cache = model.reach_cache_dir
    path = Path(cache).expanduser() / f"{key}.npz" if cache else None

    def parse(data) -> ReachBand:
        values = {k: data[k] for k in ReachBand.__dataclass_fields__}
        values["sole_offset"] = float(values["sole_offset"])
        return ReachBand(**values)

    band = read_npz(path, parse, "reach band")
    if band is None:
        band = sample_band(model)
        write_npz(path, {k: getattr(band, k) for k in band.__dataclass_fields__}, "reach band")
    _MEMORY[key] = band
    return band


def _wrist_in_foot(model: RobotModel) -> np.ndarray:
    """The wrist in the foot frame: the origin of the trailing joints whose axes meet at one
    point (they only turn the foot), found at the nominal posture. A limb that cannot orient
    its foot has no such wrist: its foot's position is all the IK is given."""
    if not model.spec.foot_orientation:
        return np.zeros(3)
    chains = model.chains
    k = chains.n - 1
    # walk back while a joint sits where the one after it does (zero translation between them)
    while k > 0 and np.allclose(chains.origins[0, k, :3, 3], 0.0, atol=1e-9):
        k -= 1
    frames = chains.frames(model.nominal_q().reshape(4, -1))
    foot = chains.feet(frames)[0]
    return (np.linalg.inv(foot) @ frames[0, k + 1, :, 3])[:3]


def sample_band(model: RobotModel) -> ReachBand:
    """Sample the band: torso level at its nominal pose, feet level, and each limb's wrist
    moved along ``N_AZIMUTH`` x ``N_ELEVATION`` directions from its hip in steps of
    ``DISTANCE_STEP``, all directions and distances in one batched IK solve (all four limbs
    at once). Along each direction the band is the longest run of solved distances."""
    spec = model.spec
    hip = model.chains.origins[:, 0, :3, 3].copy()
    wrist = _wrist_in_foot(model)
    foot_rot = model._nominal_foot_rot  # (4, 3, 3), level feet with the torso at yaw 0
    up = np.array([0.0, 0.0, 1.0])
    feet0 = np.column_stack([spec.base_state, np.zeros(4)])
    nominal_v = feet0 + model.sole_offset * up - spec.nominal_height * up + foot_rot @ wrist - hip
    nominal = np.linalg.norm(nominal_v, axis=-1)
    az = np.linspace(-np.pi, np.pi, N_AZIMUTH, endpoint=False)
    el = np.linspace(ELEVATION_SPAN[0], ELEVATION_SPAN[1], N_ELEVATION)
    dist = np.arange(DISTANCE_SPAN[0], DISTANCE_SPAN[1] + 1e-9, DISTANCE_STEP) * nominal.max()
    A, E, D = np.meshgrid(az, el, dist, indexing="ij")
    dirs = np.stack([np.cos(E) * np.cos(A), np.cos(E) * np.sin(A), np.sin(E)], -1)
    v = (dirs * D[..., None]).reshape(-1, 1, 3)  # (m, 1, 3), the same for every limb
    m = len(v)
    # the wrist at hip + v: the foot link origin below it by the level foot's wrist offset
    targets = hip[None] + v - (foot_rot @ wrist)[None]  # (m, 4, 3) torso frame
    rot = np.broadcast_to(foot_rot, (m, 4, 3, 3)) if spec.foot_orientation else None
    q0 = np.broadcast_to(model.nominal_q().reshape(4, -1), (m, 4, model.n_limb_joints))
    s = replace(model.settings, max_iterations=min(model.settings.max_iterations, 30))
    _, perr, rerr, _ = model.chains.solve(
        targets, rot, q0, model._lower4, model._upper4, model.nominal_q().reshape(4, -1), s
    )
    ok = ((perr < s.tolerance) & (rerr < s.angle_tolerance)).reshape(
        N_AZIMUTH, N_ELEVATION, len(dist), 4
    )
    low = np.full((4, N_AZIMUTH, N_ELEVATION), 10.0)  # unreachable: low > high
    high = np.full((4, N_AZIMUTH, N_ELEVATION), -10.0)
    for i in range(4):
        for a_i in range(N_AZIMUTH):
            for e_i in range(N_ELEVATION):
                run = ok[a_i, e_i, :, i]
                if not run.any():
                    continue
                # the longest run of solved samples along this direction
                edges = np.flatnonzero(np.diff(np.concatenate([[0], run.astype(int), [0]])))
                starts, ends = edges[::2], edges[1::2]
                j = int(np.argmax(ends - starts))
                low[i, a_i, e_i] = dist[starts[j]]
                high[i, a_i, e_i] = dist[ends[j] - 1]
    return ReachBand(hip, wrist, float(model.sole_offset), az, el, low, high, nominal)
