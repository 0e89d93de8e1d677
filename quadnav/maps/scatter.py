"""The scatter list: candidate footholds (X, Y, Z, C) with a KD-tree over (X, Y)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

from quadnav.errors import ConfigError
from quadnav.maps.grid_map import GridMap


@dataclass(frozen=True, eq=False)
class ScatterList:
    """``points`` is ``(n, 4)``: X, Y, Z (height) and C (foothold cost) of each candidate."""

    points: np.ndarray
    granularity: float
    tree: cKDTree = field(init=False, repr=False)

    def __post_init__(self) -> None:
        pts = np.asarray(self.points, dtype=np.float64).reshape(-1, 4)
        object.__setattr__(self, "points", pts)
        object.__setattr__(
            self, "tree", cKDTree(pts[:, :2]) if len(pts) else cKDTree(np.zeros((0, 2)))
        )

    def __len__(self) -> int:
        return len(self.points)

    @property
    def xy(self) -> np.ndarray:
        return self.points[:, :2]

    @property
    def xyz(self) -> np.ndarray:
        return self.points[:, :3]

    @property
    def cost(self) -> np.ndarray:
        return self.points[:, 3]

    def within(self, xy: np.ndarray, radius: float) -> np.ndarray:
        """Indices of the footholds within ``radius`` of the point ``xy`` (sorted)."""
        return np.asarray(
            sorted(self.tree.query_ball_point(np.asarray(xy, float), radius)), dtype=np.int64
        )

    def nearest(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(distance, index) of the foothold nearest to each point of ``xy`` (2,) or (n, 2)."""
        return self.tree.query(np.asarray(xy, float))

    # pickling: the KD-tree is derived state, rebuilt on load
    def __getstate__(self) -> dict:
        return {"points": self.points, "granularity": self.granularity}

    def __setstate__(self, state: dict) -> None:
        object.__setattr__(self, "granularity", state["granularity"])
        pts = np.asarray(state["points"], dtype=np.float64).reshape(-1, 4)
        object.__setattr__(self, "points", pts)
        object.__setattr__(self, "tree", cKDTree(pts[:, :2]))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ScatterList):
            return NotImplemented
        return self.granularity == other.granularity and np.array_equal(self.points, other.points)

    __hash__ = None  # type: ignore[assignment]


def foothold_spacing(granularity: float | None, spec) -> float:
    """The scatter list's granularity (m): ``scatter.granularity``, or with its null the
    robot's ``foothold_spacing`` (``RobotSpec``: robosimian's 0.1 m scaled by nominal height)."""
    return float(spec.foothold_spacing if granularity is None else granularity)


def build_scatter(
    height: GridMap, cost: GridMap, granularity: float = 0.1, max_cost: float = 0.9
) -> ScatterList:
    """Footholds on a ``granularity`` grid, leaving out unknown height and cost above ``max_cost``.

    The grid starts at the map's origin, so footholds sit on cell centres when the
    granularity is a multiple of the resolution.
    """
    # (None is the config's null, which the pipeline resolves to the robot's spacing first)
    if not (
        isinstance(granularity, int | float)
        and not isinstance(granularity, bool)
        and np.isfinite(granularity)
        and granularity > 0
    ):
        raise ConfigError(
            f"scatter.granularity={granularity}: must be > 0 (metres); null is the robot's "
            "foothold_spacing, resolved by RunSettings.scatter_spacing"
        )
    xmin, ymin, xmax, ymax = height.bounds
    xs = xmin + granularity * np.arange(int(np.floor((xmax - xmin) / granularity + 1e-9)) + 1)
    ys = ymin + granularity * np.arange(int(np.floor((ymax - ymin) / granularity + 1e-9)) + 1)
    gx, gy = np.meshgrid(xs, ys)
    gx, gy = gx.ravel(), gy.ravel()
    # nearest cell, not bilinear: a foothold next to an obstacle edge must not borrow its height
    ix, iy = height.world_to_cell(gx, gy)
    z = height.data[iy, ix]
    cix, ciy = cost.world_to_cell(gx, gy)
    c = cost.data[ciy, cix]
    keep = np.isfinite(z) & np.isfinite(c) & (c <= max_cost)
    return ScatterList(np.column_stack([gx[keep], gy[keep], z[keep], c[keep]]), float(granularity))
