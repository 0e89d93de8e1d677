"""The obstacle world (``world=obstacle``): a floor with tall boxes and a low platform.

Like the report's obstacle world: boxes too big for the robot to straddle (1.5 m square,
wider than robosimian's 1.22 m foot spacing) and too tall to step onto (0.8 m), one of them
across the straight line from start to goal, with passages of at least 2.5 m around them;
and a low platform (0.08 m) that the robot can walk onto. Obstacles are given in the config
as ``{name: {centre: [x, y], size: [sx, sy, sz]}}``; their vertical faces are nudged off the
usual cell lattice (see ``primitives.OFF_LATTICE``).

``layout=fixed`` (default) puts them at the configured centres. ``layout=random`` keeps
their sizes and places them from ``seed`` (and the start and goal), by rejection sampling,
under the fixed layout's constraints (``random_layout``):

- the first tall box (taller than ``walkable_height``) stands across the straight
  start -> goal segment (the segment passes through it at least 0.25 m inside its sides),
  and at least ``gap`` from the region's edge on one side, so there is a way around it;
- tall boxes are at least ``gap`` apart (footprint to footprint);
- walkable ones (platforms) overlap nothing (0.2 m from every other footprint);
- every footprint lies inside the region and at least ``pose_clearance`` from the start
  and goal positions (the robot's footprint: robosimian's feet lie 0.91 m from its centre).

The same seed, region, start and goal always give the same layout.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import trimesh

from quadnav.errors import ConfigError
from quadnav.world.generator import (
    TERRAIN_MARGIN,
    RegionWorldGenerator,
    finite_number,
    number_list,
)
from quadnav.world.primitives import OFF_LATTICE, box, ground_quad
from quadnav.world.world import Pose2, Region

DEFAULT_BOXES: dict[str, dict[str, list[float]]] = {
    # across the start -> goal line y = 3; 2.65 m free above it (to y = 6)
    "box_a": {"centre": [4.0, 2.6], "size": [1.5, 1.5, 0.8]},
    # near the goal's right-hand side; >= 2.5 m from box_a
    "box_b": {"centre": [8.0, 0.9], "size": [1.5, 1.5, 0.8]},
    # low and walkable, on the way around box_a
    "platform": {"centre": [6.0, 4.3], "size": [2.0, 1.4, 0.08]},
}
LAYOUTS = ("fixed", "random")
Footprint = tuple[float, float, float, float]  # (xmin, ymin, xmax, ymax)

_INSIDE = 0.25  # the start -> goal segment passes this far inside the crossing box's sides (m)
_WALKABLE_GAP = 0.2  # a walkable obstacle stays this far from every other footprint (m)
_BOX_TRIES = 200  # random centres tried per obstacle before the layout starts again
_LAYOUT_TRIES = 100  # layouts started before giving up


class ObstacleWorld(RegionWorldGenerator):
    """A floor over the region plus the named boxes of ``boxes`` standing on it."""

    def __init__(
        self,
        name: str,
        region: Sequence[float],
        start: Sequence[float] | None,
        goal: Sequence[float] | None,
        boxes: Mapping[str, Mapping[str, Sequence[float]]] | None = None,
        seed: int = 0,
        layout: str = "fixed",
        gap: float = 2.5,
        pose_clearance: float = 1.0,
        walkable_height: float = 0.3,
        random_poses: Mapping[str, Any] | None = None,
    ) -> None:
        super().__init__(name, region, start, goal, seed, random_poses)
        if layout not in LAYOUTS:
            raise ConfigError(f"world.layout={layout!r}: must be one of {', '.join(LAYOUTS)}")
        self.layout = str(layout)
        for key, value in (
            ("gap", gap),
            ("pose_clearance", pose_clearance),
            ("walkable_height", walkable_height),
        ):
            if not finite_number(value, f"world.{key}") >= 0:
                raise ConfigError(f"world.{key}={value}: must be >= 0 (metres)")
        self.gap, self.pose_clearance = float(gap), float(pose_clearance)
        self.walkable_height = float(walkable_height)
        self.boxes: dict[str, tuple[tuple[float, float], tuple[float, float, float]]] = {}
        for key, spec in (DEFAULT_BOXES if boxes is None else boxes).items():
            if not isinstance(spec, Mapping) or set(spec) != {"centre", "size"}:
                raise ConfigError(
                    f"world.boxes.{key}={spec!r}: must be {{centre: [x, y], size: [sx, sy, sz]}}"
                )
            centre = number_list(spec["centre"], 2, f"world.boxes.{key}.centre", "[x, y]")
            size = number_list(spec["size"], 3, f"world.boxes.{key}.size", "[sx, sy, sz]")
            if min(size) <= 0:
                raise ConfigError(
                    f"world.boxes.{key}.size={list(size)}: every side must be > 0 (metres)"
                )
            self.boxes[str(key)] = (centre, size)  # type: ignore[assignment]
        self._placed: dict[tuple, dict[str, tuple[float, float]]] = {}
        if self.layout == "fixed" and self.region is not None and self.random_poses is None:
            self._check_poses_clear(*self._poses(self.region))

    def _check_poses_clear(self, start: Pose2, goal: Pose2) -> None:
        """ConfigError when the start or goal stands inside a tall box (before any search)."""
        for which, pose in (("start", start), ("goal", goal)):
            for key, (centre, size) in self.boxes.items():
                if size[2] <= self.walkable_height:
                    continue  # a platform: the robot may stand on it
                lo = np.subtract(centre, np.divide(size[:2], 2))
                hi = np.add(centre, np.divide(size[:2], 2))
                if np.all(lo <= pose[:2]) and np.all(pose[:2] <= hi):
                    raise ConfigError(
                        f"world.{which}={list(pose)} lies inside the obstacle {key} "
                        f"(x {lo[0]:g}..{hi[0]:g}, y {lo[1]:g}..{hi[1]:g}, {size[2]:g} m tall); "
                        f"move world.{which} out of it"
                    )

    # ---- where the boxes stand ---------------------------------------------------------------
    def centres(self) -> dict[str, tuple[float, float]]:
        """Each box's centre (x, y) before the off-lattice nudge, for the configured layout.

        Raises ConfigError when ``layout=random`` finds no layout meeting the constraints.
        """
        if self.layout == "fixed":
            return {key: centre for key, (centre, _) in self.boxes.items()}
        region = self._region()
        start, goal = self._poses(region)
        key = (region, tuple(start), tuple(goal))
        if key not in self._placed:
            placed = self.random_layout(start, goal)
            if placed is None:
                raise ConfigError(
                    f"world.layout=random: no layout of {', '.join(self.boxes)} in "
                    f"world.region={list(region)} with seed {self.seed} meets the constraints "
                    f"(start {list(start[:2])}, goal {list(goal[:2])}: too close together or "
                    f"to the edge? world.gap={self.gap}, world.pose_clearance="
                    f"{self.pose_clearance})"
                )
            self._placed[key] = placed
        return self._placed[key]

    def random_layout(self, start: Pose2, goal: Pose2) -> dict[str, tuple[float, float]] | None:
        """Box centres drawn from ``seed`` meeting the module's constraints, or None if none found.

        A pure function of (seed, region, boxes, start, goal): the same inputs give the same
        layout, and different start/goal give a different (but again reproducible) one.
        """
        region = self._region()
        rng = np.random.default_rng([self.seed, 7411])  # its own stream: not the poses' one
        a, b = np.asarray(start[:2], float), np.asarray(goal[:2], float)
        tall = [k for k, (_, size) in self.boxes.items() if size[2] > self.walkable_height]
        crossing = tall[0] if tall else None
        # the crossing box first: it depends on the poses only, so if it finds no place the
        # poses admit no layout, and trying again is pointless
        order = sorted(self.boxes, key=lambda k: k != crossing)
        for _ in range(_LAYOUT_TRIES):
            placed: dict[str, Footprint] = {}
            for key in order:
                size = self.boxes[key][1]
                for _ in range(_BOX_TRIES):
                    centre = self._draw_centre(rng, region, size, a, b, key == crossing)
                    rect = _rect(centre, size)
                    if self._fits(key, rect, size, placed, region, a, b, key == crossing):
                        placed[key] = rect
                        break
                else:
                    if key == crossing:
                        return None
                    break  # this box found no place: start the layout again
            if len(placed) == len(self.boxes):
                return {
                    k: ((r[0] + r[2]) / 2 - OFF_LATTICE, (r[1] + r[3]) / 2 - OFF_LATTICE)
                    for k, r in placed.items()
                }
        return None

    def _draw_centre(self, rng, region: Region, size, a, b, crossing: bool) -> np.ndarray:
        sx, sy = size[0] / 2, size[1] / 2
        if crossing:  # a point of the segment's middle, inside the box by _INSIDE
            on_line = a + rng.uniform(0.25, 0.75) * (b - a)
            wiggle = np.maximum([sx - _INSIDE, sy - _INSIDE], 0.0)
            return on_line + rng.uniform(-wiggle, wiggle)
        xmin, ymin, xmax, ymax = region
        return rng.uniform(
            [xmin + sx, ymin + sy], [max(xmax - sx, xmin + sx), max(ymax - sy, ymin + sy)]
        )

    def _fits(self, key, rect, size, placed, region: Region, a, b, crossing: bool) -> bool:
        xmin, ymin, xmax, ymax = region
        if rect[0] < xmin or rect[1] < ymin or rect[2] > xmax or rect[3] > ymax:
            return False
        if min(_point_rect_distance(a, rect), _point_rect_distance(b, rect)) < self.pose_clearance:
            return False
        is_tall = size[2] > self.walkable_height
        for other, orect in placed.items():
            other_tall = self.boxes[other][1][2] > self.walkable_height
            need = self.gap if (is_tall and other_tall) else _WALKABLE_GAP
            if _rect_distance(rect, orect) < need:
                return False
        if crossing:
            room = (rect[0] - xmin, rect[1] - ymin, xmax - rect[2], ymax - rect[3])
            if max(room) < self.gap:
                return False
        return True

    def footprints(self) -> dict[str, Footprint]:
        """Each box's (xmin, ymin, xmax, ymax) as built (off-lattice nudge included)."""
        out = {}
        for key, (cx, cy) in self.centres().items():
            sx, sy, _ = self.boxes[key][1]
            cx, cy = cx + OFF_LATTICE, cy + OFF_LATTICE
            out[key] = (cx - sx / 2, cy - sy / 2, cx + sx / 2, cy + sy / 2)
        return out

    # ---- random poses: clear of the fixed boxes, or with a random layout placed around them ----
    def pose_footprints(self, region: Region) -> list[Footprint]:
        return [] if self.layout == "random" else list(self.footprints().values())

    def accept_poses(self, start: list[float], goal: list[float]) -> bool:
        return self.layout == "fixed" or self.random_layout(start, goal) is not None

    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        return [ground_quad(region, TERRAIN_MARGIN)]

    def obstacles(self, region: Region) -> dict[str, trimesh.Trimesh]:
        feet = self.footprints()
        return {
            key: box((x0, y0, 0.0), (x1, y1, self.boxes[key][1][2]))
            for key, (x0, y0, x1, y1) in feet.items()
        }


def _rect(centre, size) -> Footprint:
    # the nudge is applied here too, so the constraints hold for the footprints as built
    cx, cy = float(centre[0]) + OFF_LATTICE, float(centre[1]) + OFF_LATTICE
    return (cx - size[0] / 2, cy - size[1] / 2, cx + size[0] / 2, cy + size[1] / 2)


def _point_rect_distance(p, rect: Footprint) -> float:
    """Distance from point ``p`` (x, y) to an axis-aligned rectangle (0 inside)."""
    dx = max(rect[0] - p[0], 0.0, p[0] - rect[2])
    dy = max(rect[1] - p[1], 0.0, p[1] - rect[3])
    return float(np.hypot(dx, dy))


def _rect_distance(r: Footprint, s: Footprint) -> float:
    """Distance between two axis-aligned rectangles (0 when they overlap)."""
    dx = max(s[0] - r[2], 0.0, r[0] - s[2])
    dy = max(s[1] - r[3], 0.0, r[1] - s[3])
    return float(np.hypot(dx, dy))


def segment_crosses(a, b, rect: Footprint, inside: float = 0.0) -> bool:
    """Whether segment a -> b passes through ``rect`` shrunk by ``inside`` (Liang-Barsky)."""
    x0, y0, x1, y1 = rect[0] + inside, rect[1] + inside, rect[2] - inside, rect[3] - inside
    a, b = np.asarray(a[:2], float), np.asarray(b[:2], float)
    d = b - a
    lo, hi = 0.0, 1.0
    for p, q in ((-d[0], a[0] - x0), (d[0], x1 - a[0]), (-d[1], a[1] - y0), (d[1], y1 - a[1])):
        if p == 0:
            if q < 0:
                return False
            continue
        r = q / p
        if p < 0:
            lo = max(lo, r)
        else:
            hi = min(hi, r)
        if lo > hi:
            return False
    return True
