"""The BodyPlanner interface (``planner/body`` group) and its BodyPath result."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field

import numpy as np

from quadnav.maps.terrain import TerrainMaps
from quadnav.world.world import Pose2, Region

# Why a body planner turned candidates down (``BodyPath.rejections``, the row's
# ``body_rejections``): each candidate counted once, under the first rule that refused it.
BODY_REJECTIONS = (
    "region",  # beyond the world: the A* lattice's border, or a foot or torso point off the map
    "unknown",  # a foot over unknown (NaN) cost or height, or a torso point over unknown height
    "cost",  # a foot's cost above cost_threshold
    "height_spread",  # the feet's heights spread more than max_height_spread_m
    "reach",  # a limb off its nominal height by more than max_leg_offset_m (the reach test)
    "body_clearance",  # the ground under the torso above body_clearance_m: torso collision
    "dead_end",  # A*: the heuristic's bound proves it cut off from the goal (the start: 1)
    "budget",  # 1 when the search ran out of expansions or time (the end of the search)
)


@dataclass(frozen=True, eq=False)
class BodyPath:
    """The torso route: ``poses`` is ``(n, 3)`` of (x, y, yaw), start first, goal last."""

    poses: np.ndarray
    cost: float
    expansions: int
    search_s: float
    # candidates the planner turned down, per rule (BODY_REJECTIONS)
    rejections: dict = field(default_factory=dict)

    @property
    def length_m(self) -> float:
        """Horizontal length of the route (metres)."""
        return float(np.linalg.norm(np.diff(self.poses[:, :2], axis=0), axis=1).sum())


class BodyPlanner(ABC):
    """Plans the torso's (x, y, yaw) route over the foothold cost map.

    ``plan`` receives the TerrainMaps (it reads the ``cost`` map, and the ``height`` map for
    what the cost map cannot see, such as feet spread over heights no leg spans), the world
    ``region``, the robot's ``base_state`` ``(4, 2)`` (nominal feet in the torso frame) and
    the ``start`` and ``goal`` poses, and returns a BodyPath. Raises ``StageFailure`` with
    status ``invalid_start`` or ``invalid_goal`` when a pose's feet are untraversable, and
    ``no_body_path`` when the search ends without reaching the goal (budget spent or space
    exhausted), with ``hl_search_s``, ``hl_expansions`` and ``body_rejections`` (the
    BodyPath's ``rejections`` so far) in its metrics.
    """

    @abstractmethod
    def plan(
        self, maps: TerrainMaps, region: Region, base_state: np.ndarray, start: Pose2, goal: Pose2
    ) -> BodyPath: ...
