"""The sampled reach: shapes, sanity against the gait's envelope, and the cache."""

from __future__ import annotations

import numpy as np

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
