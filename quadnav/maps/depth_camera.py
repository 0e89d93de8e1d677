"""A simulated depth camera: pybullet depth images of a World, back-projected to world points.

The maths, for a pinhole camera with vertical field of view ``fov`` and aspect ``a = W / H``:

- pybullet's depth buffer holds OpenGL window depth ``d`` in [0, 1]; the distance along the
  camera's viewing axis is ``z = far * near / (far - (far - near) * d)`` (``d = 1`` is the
  far plane: nothing was hit).
- pixel column ``u`` and row ``v`` (row 0 at the top) map to normalised device coordinates
  ``x_n = 2 u / W - 1`` and ``y_n = 1 - 2 (v + 1) / H``. pybullet's TinyRenderer (the only
  renderer in DIRECT mode) samples each pixel at its lower-left corner in OpenGL window
  coordinates, not at its centre; with centre sampling the measured heights of a box and
  its floor came out ~2.5 mm high (tests/maps/test_pointcloud.py checks this).
- the eye-frame point is ``(x_n tan(fov/2) a z, y_n tan(fov/2) z, -z)`` (OpenGL cameras look
  along -z) and the world point is the inverse view matrix applied to it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from quadnav.bullet import pybullet as p
from quadnav.errors import ConfigError

View = tuple[np.ndarray, np.ndarray, np.ndarray]  # eye, target, up (world frame)


@dataclass(frozen=True)
class CameraIntrinsics:
    width: int = 320  # pixels
    height: int = 240  # pixels
    fov_deg: float = 60.0  # vertical field of view
    near: float = 0.05  # clip planes (m)
    far: float = 12.0

    def __post_init__(self) -> None:
        for key in ("width", "height"):
            if int(getattr(self, key)) < 2:
                raise ConfigError(
                    f"heightmap.camera.{key}={getattr(self, key)}: must be >= 2 pixels"
                )
        if not 1.0 <= self.fov_deg <= 170.0:
            raise ConfigError(
                f"heightmap.camera.fov_deg={self.fov_deg}: must be in [1, 170] degrees"
            )
        if not 0.0 < self.near < self.far:
            raise ConfigError(
                f"heightmap.camera.near={self.near}, far={self.far}: need 0 < near < far (metres)"
            )

    @property
    def aspect(self) -> float:
        return self.width / self.height

    @property
    def tan_half_fov(self) -> float:
        return float(np.tan(np.radians(self.fov_deg) / 2.0))


def look_at(eye, target, up=(0.0, 0.0, 1.0)) -> View:
    """A view from ``eye`` towards ``target`` (``up`` becomes +y when looking straight down)."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    forward = target - eye
    if np.linalg.norm(forward) < 1e-9:
        raise ConfigError(f"heightmap.views: eye {eye.tolist()} equals target")
    if np.linalg.norm(np.cross(forward, up)) < 1e-6 * np.linalg.norm(forward):
        up = np.array([0.0, 1.0, 0.0])
    return eye, target, up


def render_depth(
    client: int, view: View, intr: CameraIntrinsics
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The depth buffer ``(H, W)`` in [0, 1], the body id per pixel (-1: background) and the
    4x4 world-to-eye matrix pybullet rendered with (row-major)."""
    eye, target, up = view
    view_m = p.computeViewMatrix(eye.tolist(), target.tolist(), up.tolist(), physicsClientId=client)
    proj_m = p.computeProjectionMatrixFOV(
        intr.fov_deg, intr.aspect, intr.near, intr.far, physicsClientId=client
    )
    _, _, _, depth, seg = p.getCameraImage(
        intr.width,
        intr.height,
        view_m,
        proj_m,
        renderer=p.ER_TINY_RENDERER,
        physicsClientId=client,
    )
    shape = (intr.height, intr.width)
    world_to_eye = np.asarray(view_m, dtype=np.float64).reshape(4, 4).T  # pybullet is column-major
    return (
        np.asarray(depth, dtype=np.float64).reshape(shape),
        np.asarray(seg).reshape(shape),
        world_to_eye,
    )


def back_project(
    depth: np.ndarray,
    hit: np.ndarray,
    world_to_eye: np.ndarray,
    intr: CameraIntrinsics,
    noise_sigma: float = 0.0,
    dropout: float = 0.0,
    rng: np.random.Generator | None = None,
    max_surface_slope_deg: float = 90.0,
    normal_baseline_px: int = 1,
) -> np.ndarray:
    """World points ``(n, 3)`` of the pixels where ``hit``; noise is along each pixel's ray.

    ``noise_sigma`` (metres, Gaussian on the range) and ``dropout`` (fraction of pixels lost)
    need ``rng`` when non-zero. Points on surfaces steeper than ``max_surface_slope_deg``
    (normals from neighbouring pixels) are dropped: box walls and the mixed pixels at depth
    edges, which would otherwise put a wall's mid-height into the cell beside it.
    """
    h, w = depth.shape
    v, u = np.mgrid[0:h, 0:w]
    seen = hit & (depth < 1.0)
    z = intr.far * intr.near / (intr.far - (intr.far - intr.near) * depth)
    x_n = 2.0 * u / w - 1.0
    y_n = 1.0 - 2.0 * (v + 1.0) / h
    rays = np.stack(
        [x_n * intr.tan_half_fov * intr.aspect, y_n * intr.tan_half_fov, -np.ones_like(z)], axis=-1
    )  # eye-frame rays scaled so that the eye-frame depth is 1
    eye_to_world = np.linalg.inv(world_to_eye)
    rays_world = rays @ eye_to_world[:3, :3].T
    if noise_sigma > 0.0 or dropout > 0.0:
        if rng is None:
            raise ValueError("back_project: noise or dropout needs an rng")
        # range noise of sigma metres, converted to eye-axis depth
        z = z + noise_sigma * rng.standard_normal(z.shape) / np.linalg.norm(rays_world, axis=-1)
        seen &= rng.random(z.shape) >= dropout
    points = eye_to_world[:3, 3] + rays_world * z[..., None]
    points[~seen] = np.nan
    if max_surface_slope_deg < 90.0:
        seen &= ~_steep(points, max_surface_slope_deg, normal_baseline_px)
    return points[seen]


def _steep(points: np.ndarray, max_slope_deg: float, baseline_px: int = 1) -> np.ndarray:
    """True where the surface at a pixel is steeper than ``max_slope_deg``.

    The normal is taken twice, from the right and lower neighbours and from the left and
    upper ones, and the pixel is steep if either is: a wall pixel just below a box's top
    edge has one neighbour on the top, which alone would make it look half flat. Pixels at
    the image border or next to an unseen one have a NaN neighbour and count as steep
    (they are edges).
    """
    cos_max = np.cos(np.radians(max_slope_deg))
    steep = np.zeros(points.shape[:2], dtype=bool)
    k = int(baseline_px)
    for step in (k, -k):
        du = np.roll(points, -step, axis=1) - points
        dv = np.roll(points, -step, axis=0) - points
        edge = (slice(-k, None), slice(0, k))[step < 0]
        du[:, edge] = np.nan  # no wrap-around at the image border
        dv[edge] = np.nan
        normal = np.cross(du, dv)
        with np.errstate(invalid="ignore", divide="ignore"):
            cos_tilt = np.abs(normal[..., 2]) / np.linalg.norm(normal, axis=-1)
            steep |= ~(cos_tilt >= cos_max)
    return steep


def overhead_views(
    region, ground_z: float, height_m: float, intr: CameraIntrinsics, overlap: float
) -> list[View]:
    """A grid of cameras ``height_m`` above ``ground_z`` looking straight down over ``region``.

    Footprints overlap by the fraction ``overlap`` so that every cell is seen at least once.
    """
    xmin, ymin, xmax, ymax = region
    half_y = height_m * intr.tan_half_fov
    half_x = half_y * intr.aspect
    views = []
    xs = _centres(xmin, xmax, 2 * half_x * (1.0 - overlap), half_x)
    ys = _centres(ymin, ymax, 2 * half_y * (1.0 - overlap), half_y)
    for y in ys:
        for x in xs:
            eye = (x, y, ground_z + height_m)
            views.append(look_at(eye, (x, y, ground_z), up=(0.0, 1.0, 0.0)))
    return views


def path_views(
    start, goal, ground_z: float, height_m: float, pitch_deg: float, spacing_m: float
) -> list[View]:
    """Cameras on a mast ``height_m`` high every ``spacing_m`` along the start-to-goal line.

    Each looks along the line towards the goal, ``pitch_deg`` below the horizon: the views a
    robot carrying a mast camera would take on the way (the first at the start pose).
    """
    a = np.asarray(start[:2], dtype=np.float64)
    b = np.asarray(goal[:2], dtype=np.float64)
    length = float(np.linalg.norm(b - a))
    heading = (b - a) / length if length > 1e-9 else np.array([np.cos(start[2]), np.sin(start[2])])
    n = max(1, int(np.ceil(length / spacing_m)))
    pitch = np.radians(pitch_deg)
    views = []
    for s in np.linspace(0.0, length, n, endpoint=False) if n > 1 else [0.0]:
        eye = np.array([*(a + s * heading), ground_z + height_m])
        look = np.array([*(heading * np.cos(pitch)), -np.sin(pitch)])
        views.append(look_at(eye, eye + look))
    return views


def _centres(lo: float, hi: float, spacing: float, half: float) -> np.ndarray:
    extent = hi - lo
    if extent <= 2 * half:
        return np.array([(lo + hi) / 2.0])
    n = int(np.ceil((extent - 2 * half) / spacing)) + 1
    return np.linspace(lo + half, hi - half, n)
