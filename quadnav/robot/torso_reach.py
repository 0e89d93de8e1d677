"""What a torso pose must satisfy to serve a stance: the limbs' bands and the body's clearance.

The crawl gait chooses each waypoint's height and attitude (``gait.torso_rotation.TorsoPose``)
so that every limb it serves is inside its reach band (``reach_model.ReachBand``) and the
torso and shoulders stay above the terrain near them. The step planner asks the same of
each step it keeps (``planning.steps.pose_check``): on terraces a stance spanning three
treads passed the range circles at nominal height, and the gait then found no height at
which both the stretched and the folded limb, and the torso over the higher tread, fit
(issue 15). Both read the robot's geometry from here, sampled once per robot:

- ``band``: each limb's hip-to-wrist band, per direction;
- ``uprights``: each foot's rotation relative to the torso on flat ground (the report's U);
- ``body``: points of the torso and the shoulders (torso frame) that must not sink onto the
  terrain, only the undersides.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial.transform import Rotation

from quadnav.robot.reach_model import ReachBand, reach_band

if TYPE_CHECKING:
    from quadnav.robot.model import RobotModel

# robosimian's (0.65 m nominal height) margins, scaled to other robots by their nominal
# height: the torso and shoulders stay BODY_CLEARANCE above the highest terrain within
# BODY_GROUND_RADIUS of each body point; a limb folds no closer than FOLD_MARGIN to the band's
# low end (where its thigh may touch the torso: the band knows only the IK)
BODY_CLEARANCE, FOLD_MARGIN, BODY_GROUND_RADIUS = 0.05, 0.05, 0.1


@dataclass(frozen=True, eq=False)
class TorsoReach:
    band: ReachBand
    uprights: np.ndarray  # (4, 3, 3): foot rotation relative to the torso on flat ground
    body: np.ndarray  # (p, 3): torso-frame points that must stay above the terrain


def torso_reach(model: RobotModel) -> TorsoReach:
    """The model's ``TorsoReach`` (the band from its cache, ~10 s to sample the first time)."""
    return TorsoReach(reach_band(model), upright_rotations(model), body_points(model))


def upright_rotations(model: RobotModel) -> np.ndarray:
    """``(4, 3, 3)``: each foot's rotation relative to the torso on flat ground, nominal posture."""
    torso = np.asarray(model.nominal_torso(0.0, 0.0, 0.0), dtype=np.float64)
    q = np.asarray(model.nominal_q(), dtype=np.float64)
    quats = np.asarray(model.foot_orientations(torso, q), dtype=np.float64)
    return Rotation.from_quat(quats).as_matrix()


def body_points(model: RobotModel) -> np.ndarray:
    """``(p, 3)`` points on the collision shapes of the torso and the links fixed to the first
    joint of each limb (the shoulders), torso frame, nominal posture: what must not sink onto
    the terrain. Boxes give their corners, cylinders their rims, spheres their six poles."""
    torso = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0])
    poses = model.link_matrices(torso, model.nominal_q())
    angles = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
    out = []
    for pose, shapes, k in zip(poses, model.link_shapes(), model._link_k, strict=True):
        if k > 1:
            continue
        for shape in shapes:
            if shape.kind == "box":
                half = np.asarray(shape.size) / 2.0
                local = np.array(np.meshgrid(*[[-h, h] for h in half])).reshape(3, -1).T
            elif shape.kind == "cylinder":
                r, length = shape.size
                rim = np.column_stack([r * np.cos(angles), r * np.sin(angles)])
                local = np.vstack(
                    [np.column_stack([rim, np.full(8, z)]) for z in (-length / 2, length / 2)]
                )
            elif shape.kind == "sphere":
                local = shape.size[0] * np.vstack([np.eye(3), -np.eye(3)])
            else:
                local = (
                    np.asarray(shape.mesh.vertices) if shape.mesh is not None else np.zeros((0, 3))
                )
            homo = np.column_stack([local, np.ones(len(local))])
            out.append((pose @ shape.origin @ homo.T).T[:, :3])
    if not out:
        return np.zeros((0, 3))
    pts = np.vstack(out)
    # a point with another straight below it (within 1 cm) never touches the terrain first
    # at the tilts allowed: only the undersides are kept (robosimian: 104 -> 52 points)
    dxy = np.hypot(*(pts[:, None, :2] - pts[None, :, :2]).transpose(2, 0, 1))
    below = (dxy < 0.01) & (pts[None, :, 2] < pts[:, None, 2] - 1e-6)
    return pts[~below.any(axis=1)]
