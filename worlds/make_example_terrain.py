"""Regenerate ``example_terrain.obj``, the mesh of the ``mesh`` world.

A 6 m x 4 m height field at 0.2 m vertex spacing: flat ends (where the default start and
goal stand), a 0.12 m smooth hill in the middle and a gentle 5 degree rise on the right.
Run ``python worlds/make_example_terrain.py`` to rewrite it on purpose.
"""

from pathlib import Path

import numpy as np

from quadnav.world.primitives import height_field


def example_heights(gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
    hill = 0.12 * np.exp(-((gx - 3.0) ** 2 + (gy - 2.6) ** 2) / (2 * 0.5**2))
    rise = np.tan(np.radians(5.0)) * np.clip(gx - 4.0, 0.0, 1.0)
    return hill + rise


def main() -> None:
    xs, ys = np.linspace(0.0, 6.0, 31), np.linspace(0.0, 4.0, 21)
    gx, gy = np.meshgrid(xs, ys)
    mesh = height_field(xs, ys, example_heights(gx, gy))
    out = Path(__file__).resolve().parent / "example_terrain.obj"
    mesh.export(out)
    print(f"wrote {out}: {len(mesh.vertices)} vertices, {len(mesh.faces)} faces")


if __name__ == "__main__":
    main()
