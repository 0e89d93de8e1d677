"""The obstacle world (``world=obstacle``): a floor with tall boxes and a low platform.

Like the report's obstacle world: boxes too big for the robot to straddle (1.5 m square,
wider than robosimian's 1.22 m foot spacing) and too tall to step onto (0.8 m), one of them
across the straight line from start to goal, with passages of at least 2.5 m around them;
and a low platform (0.08 m) that the robot can walk onto. Obstacles are given in the config
as ``{name: {centre: [x, y], size: [sx, sy, sz]}}``; their vertical faces are nudged off the
usual cell lattice (see ``primitives.OFF_LATTICE``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import trimesh

from quadnav.errors import ConfigError
from quadnav.world.generator import TERRAIN_MARGIN, RegionWorldGenerator, number_list
from quadnav.world.primitives import OFF_LATTICE, box, ground_quad
from quadnav.world.world import Region

DEFAULT_BOXES: dict[str, dict[str, list[float]]] = {
    # across the start -> goal line y = 3; 2.65 m free above it (to y = 6)
    "box_a": {"centre": [4.0, 2.6], "size": [1.5, 1.5, 0.8]},
    # near the goal's right-hand side; >= 2.5 m from box_a
    "box_b": {"centre": [8.0, 0.9], "size": [1.5, 1.5, 0.8]},
    # low and walkable, on the way around box_a
    "platform": {"centre": [6.0, 4.3], "size": [2.0, 1.4, 0.08]},
}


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
    ) -> None:
        super().__init__(name, region, start, goal, seed)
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

    def footprints(self) -> dict[str, tuple[float, float, float, float]]:
        """Each box's (xmin, ymin, xmax, ymax) as built (off-lattice nudge included)."""
        out = {}
        for key, ((cx, cy), (sx, sy, _)) in self.boxes.items():
            cx, cy = cx + OFF_LATTICE, cy + OFF_LATTICE
            out[key] = (cx - sx / 2, cy - sy / 2, cx + sx / 2, cy + sy / 2)
        return out

    def terrain(self, region: Region) -> list[trimesh.Trimesh]:
        return [ground_quad(region, TERRAIN_MARGIN)]

    def obstacles(self, region: Region) -> dict[str, trimesh.Trimesh]:
        feet = self.footprints()
        return {
            key: box((x0, y0, 0.0), (x1, y1, self.boxes[key][1][2]))
            for key, (x0, y0, x1, y1) in feet.items()
        }
