"""Ray-cast height maps: embree (trimesh) and pybullet agree on every built-in world."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh
from omegaconf import OmegaConf

from quadnav.app.config import build
from quadnav.errors import ConfigError
from quadnav.maps.cost import CostModel
from quadnav.maps.height import HeightMapper
from quadnav.maps.pybullet_heightmap import PybulletHeightMapper
from quadnav.maps.report_cost import ReportCostModel
from quadnav.maps.trimesh_heightmap import TrimeshHeightMapper
from quadnav.paths import CONF_DIR
from quadnav.world.primitives import ground_quad
from quadnav.world.world import World
from tests.world.worlds_from_conf import WORLD_NAMES, make_world, world_generator

RES = 0.05


@pytest.fixture(scope="module")
def maps_by_world():
    out = {}
    for name in WORLD_NAMES:
        world = make_world(name)
        out[name] = (
            world,
            TrimeshHeightMapper(RES).build(world),
            PybulletHeightMapper(RES).build(world),
        )
    return out


@pytest.mark.parametrize("name", WORLD_NAMES)
def test_backends_agree_on_every_built_in_world(maps_by_world, name):
    world, embree, bullet = maps_by_world[name]
    assert embree.name == bullet.name == "height"
    assert embree.shape == bullet.shape and embree.origin == bullet.origin
    assert embree.bounds == pytest.approx(world.region, abs=RES)
    assert np.array_equal(np.isnan(embree.data), np.isnan(bullet.data))
    assert np.isfinite(embree.data).all()  # terrain covers every built-in region
    assert np.nanmax(np.abs(embree.data - bullet.data)) < 1e-3


def test_trimesh_backend_uses_embree():
    mapper = TrimeshHeightMapper(RES)
    mapper.build(make_world("flat"))
    assert mapper.backend == "trimesh.ray.ray_pyembree"
    assert trimesh.ray.has_embree


def test_heights_are_the_highest_surface(maps_by_world):
    world, embree, bullet = maps_by_world["obstacle"]
    x0, y0, x1, y1 = world_generator("obstacle").footprints()["box_a"]
    for h in (embree, bullet):
        assert float(h.value_at((x0 + x1) / 2, (y0 + y1) / 2)) == pytest.approx(0.8, abs=1e-9)
        assert float(h.value_at(1.5, 3.0)) == pytest.approx(0.0, abs=1e-9)
    world, embree, _ = maps_by_world["ramp"]
    gx, _ = embree.mesh_xy()
    t = np.tan(np.radians(10.0))
    assert np.allclose(embree.data, t * (gx - 2.0), atol=1e-9)


def test_cells_no_ray_hits_are_nan_in_both_backends():
    region = (0.0, 0.0, 2.0, 1.0)
    patch = ground_quad((0.0, 0.0, 0.9737, 1.0), 0.0, z=0.2)  # covers x <= 0.9737 only
    world = World("patch", [patch], region, (0.5, 0.5, 0.0), (0.6, 0.5, 0.0))
    for mapper in (TrimeshHeightMapper(RES), PybulletHeightMapper(RES)):
        h = mapper.build(world)
        gx, _ = h.mesh_xy()
        assert np.all(np.isnan(h.data[gx > 1.0]))
        assert np.allclose(h.data[gx < 0.95], 0.2)


@pytest.mark.parametrize("cls", [TrimeshHeightMapper, PybulletHeightMapper])
@pytest.mark.parametrize("res", [0.0, -0.02, float("nan")])
def test_resolution_must_be_positive(cls, res):
    with pytest.raises(ConfigError, match=r"heightmap\.resolution"):
        cls(res)


@pytest.mark.parametrize("name", ["trimesh", "pybullet"])
def test_heightmap_option_files_build(name):
    cfg = OmegaConf.load(CONF_DIR / "heightmap" / f"{name}.yaml")
    mapper = build(cfg, HeightMapper, "heightmap")
    assert mapper.resolution == 0.02
    cfg.resolution = 0
    with pytest.raises(ConfigError, match=r"heightmap\.resolution=0"):
        build(cfg, HeightMapper, "heightmap")


def test_costmap_option_file_builds_with_the_report_defaults():
    model = build(OmegaConf.load(CONF_DIR / "costmap" / "report.yaml"), CostModel, "costmap")
    assert isinstance(model, ReportCostModel)
    assert (model.a, model.b, model.step_weight) == (57.352, 99.36, 0.0)
