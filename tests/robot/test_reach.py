"""The sampled reach: shapes, sanity against the gait's envelope, and the cache."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.robot import reach as reach_module
from quadnav.robot.model import RobotModel


def test_reach_values_make_sense(models, tmp_path):
    m = models("a1")
    r = m.reach
    assert r.pair_distance.shape == (4, 4, 2)
    assert np.all(r.foot_radius > 0.05) and np.all(r.range_radius >= r.foot_radius)
    d = np.linalg.norm(m.spec.base_state[:, None] - m.spec.base_state[None], axis=-1)
    off = ~np.eye(4, dtype=bool)
    # the base state itself is a feasible stance
    assert np.all(r.pair_distance[..., 0][off] <= d[off]) and np.all(
        d[off] <= r.pair_distance[..., 1][off]
    )
    np.testing.assert_allclose(r.pair_distance, np.swapaxes(r.pair_distance, 0, 1))


def test_robosimian_reach_covers_a_step(models):
    r = models("robosimian").reach
    assert np.all(r.foot_radius >= 0.175)  # the report's step dL


def test_a_truncated_reach_file_is_sampled_again(tmp_path):
    reach_module._MEMORY.clear()  # not from memory: from the file written here
    first = RobotModel("a1", reach_cache_dir=str(tmp_path)).reach
    (cached,) = [p for p in tmp_path.glob("a1-*.npz") if "underside" not in p.name]
    cached.write_bytes(cached.read_bytes()[:100])
    reach_module._MEMORY.clear()
    again = RobotModel("a1", reach_cache_dir=str(tmp_path)).reach
    np.testing.assert_array_equal(again.pair_distance, first.pair_distance)


def test_reach_is_cached_on_disk(tmp_path, monkeypatch):
    m = RobotModel("a1", reach_cache_dir=str(tmp_path))
    reach_module._MEMORY.clear()
    first = m.reach
    assert list(tmp_path.glob("a1-*.npz"))
    reach_module._MEMORY.clear()
    monkeypatch.setattr(
        reach_module, "sample_reach", lambda model: (_ for _ in ()).throw(AssertionError)
    )
    second = RobotModel("a1", reach_cache_dir=str(tmp_path)).reach
    np.testing.assert_array_equal(first.pair_distance, second.pair_distance)
    np.testing.assert_array_equal(first.foot_radius, second.foot_radius)


def test_the_vertical_profile_is_what_the_limbs_reach(models):
    """robosimian's profile against its IK: at a foot 0.26 m above its nominal place (the
    torso that much lower) the ellipse of its 0.25 m vertical range says 0, the profile
    says about two thirds of the flat radius, and every limb reaches that far in every
    direction, while a little further some direction fails; at nominal it is the flat one."""
    m = models("robosimian")
    r = m.reach
    prof = r.vertical
    assert prof is not None and np.all(np.diff(prof.dz) > 0)
    assert np.interp(0.0, prof.dz, prof.ratio) == 1.0
    flat = float(r.range_radius.min())
    k = int(np.argmin(np.abs(prof.dz - 0.4 * m.spec.nominal_height)))
    dz = float(prof.dz[k])
    radius = flat * float(prof.ratio[k])
    assert 0.5 * flat < radius < 0.9 * flat
    angles = np.linspace(0, 2 * np.pi, reach_module.VERTICAL_DIRECTIONS, endpoint=False)
    dirs = np.column_stack([np.cos(angles), np.sin(angles)])
    height = m.spec.nominal_height - dz
    ok, _ = reach_module._solve_grid(m, height, dirs * radius)
    assert ok.all()
    ok, _ = reach_module._solve_grid(m, height, dirs * (radius + 2 * reach_module.STEP))
    assert not ok.all()
    # and the circles read it: effective_range_radius with the profile, not the ellipse
    from quadnav.robot.reach_model import effective_range_radius

    out = effective_range_radius(r.range_radius, np.full(4, dz), prof)
    np.testing.assert_allclose(out, r.range_radius * prof.ratio[k])
    assert np.all(effective_range_radius(r.range_radius, np.full(4, dz), 0.25) == 0)


def test_the_underside_is_cached_on_disk_and_a_corrupt_file_is_sampled_again(tmp_path, monkeypatch):
    reach_module._MEMORY.clear()  # not from memory: from the file written here
    first = RobotModel("a1", reach_cache_dir=str(tmp_path)).reach.underside
    (cached,) = tmp_path.glob("a1-*-underside-v*.npz")
    reach_module._MEMORY.clear()
    monkeypatch.setattr(
        reach_module, "limb_underside", lambda model: (_ for _ in ()).throw(AssertionError)
    )
    second = RobotModel("a1", reach_cache_dir=str(tmp_path)).reach.underside
    np.testing.assert_array_equal(second.levels, first.levels)
    np.testing.assert_array_equal(second.pitches, first.pitches)
    for i, l, p in np.ndindex(4, len(first.levels), len(first.pitches)):
        np.testing.assert_array_equal(second.xy[i][l][p], first.xy[i][l][p])
        np.testing.assert_array_equal(second.z[i][l][p], first.z[i][l][p])
    assert second.min_height == first.min_height
    # a truncated file is not trusted: the underside is sampled again (here: refused)
    cached.write_bytes(cached.read_bytes()[:100])
    reach_module._MEMORY.clear()
    with pytest.raises(AssertionError):
        _ = RobotModel("a1", reach_cache_dir=str(tmp_path)).reach
    monkeypatch.undo()
    reach_module._MEMORY.clear()
    third = RobotModel("a1", reach_cache_dir=str(tmp_path)).reach.underside
    np.testing.assert_array_equal(third.z[0][2][2], first.z[0][2][2])
