"""Stage caching: maps and body paths reused when only later stages change, never trusted
when corrupt, and keyed by everything that made them."""

from __future__ import annotations

import numpy as np
import pytest

from quadnav.app.runner import run
from quadnav.io.stage_cache import StageCache, content_key, source_digest

FAST = ["world=step", "heightmap.resolution=0.05", "stop_after=steps"]


def _run(cfg_factory, tmp_path, name, *overrides):
    return run(cfg_factory(*FAST, *overrides), tmp_path / name)


def test_a_later_stage_change_reuses_the_maps_and_the_body_path(cfg_factory, tmp_path):
    cache = tmp_path / "shared"
    first = _run(cfg_factory, tmp_path, "a", f"cache={cache}", "planner.steps.w_y=5.0")
    second = _run(cfg_factory, tmp_path, "b", f"cache={cache}", "planner.steps.w_y=2.0")
    assert first["cache_hits"] == [] and second["cache_hits"] == ["maps", "body"]
    assert second["hl_expansions"] == first["hl_expansions"]  # the same path, not a new search
    assert second["path_length_m"] == first["path_length_m"]
    assert len(list((cache / "maps").glob("*.pkl"))) == 1
    assert len(list((cache / "body").glob("*.pkl"))) == 1
    # the maps a hit writes into the run directory are the ones built the first time
    from quadnav.io import pickles

    a = pickles.load(tmp_path / "a" / "maps" / "cost.pkl")
    b = pickles.load(tmp_path / "b" / "maps" / "cost.pkl")
    np.testing.assert_array_equal(a.data, b.data)


def test_an_earlier_stage_change_misses(cfg_factory, tmp_path):
    cache = tmp_path / "shared"
    _run(cfg_factory, tmp_path, "a", f"cache={cache}")
    resolution = _run(cfg_factory, tmp_path, "b", f"cache={cache}", "heightmap.resolution=0.04")
    assert resolution["cache_hits"] == []
    body = _run(cfg_factory, tmp_path, "c", f"cache={cache}", "planner.body.w_turn=0.0")
    assert body["cache_hits"] == ["maps"]  # the maps are the same; the body planner is not


def test_the_robots_foothold_spacing_is_part_of_the_maps_key(cfg_factory, tmp_path):
    """With ``scatter.granularity: null`` the scatter list's spacing is the robot's: a1's maps
    (0.041 m) are not robosimian's (0.1 m), though the config's maps keys are the same; an
    explicit spacing is the same for both robots, and a1 then reuses robosimian's maps."""
    from quadnav.io import pickles

    cache = tmp_path / "shared"
    stop = "stop_after=maps"
    big = _run(cfg_factory, tmp_path, "big", f"cache={cache}", stop)
    small = _run(cfg_factory, tmp_path, "small", f"cache={cache}", stop, "robot=a1")
    assert big["cache_hits"] == [] and small["cache_hits"] == []

    def spacing(name: str) -> float:
        return pickles.load(tmp_path / name / "maps" / "scatter.pkl").granularity

    assert spacing("big") == 0.1 and spacing("small") == pytest.approx(0.1 / 0.65 * 0.269)
    fixed = [f"cache={cache}", stop, "scatter.granularity=0.1"]
    _run(cfg_factory, tmp_path, "big2", *fixed)
    again = _run(cfg_factory, tmp_path, "small2", *fixed, "robot=a1")
    assert again["cache_hits"] == ["maps"]


def test_a_corrupt_entry_is_rebuilt_not_trusted(cfg_factory, tmp_path, caplog):
    cache = tmp_path / "shared"
    _run(cfg_factory, tmp_path, "a", f"cache={cache}")
    (entry,) = (cache / "maps").glob("*.pkl")
    entry.write_bytes(b"\x80\x04not a pickle at all")
    again = _run(cfg_factory, tmp_path, "b", f"cache={cache}")
    assert again["status"] == "stopped" and "maps" not in again["cache_hits"]
    assert "unusable, rebuilding" in caplog.text
    assert StageCache(cache).get("maps", entry.stem) is not None  # stored afresh


def test_a_hostile_entry_is_refused_by_the_safe_unpickler(tmp_path, caplog):
    import os
    import pickle

    class Evil:
        def __reduce__(self):
            return (os.system, ("echo pwned > " + str(tmp_path / "pwned"),))

    cache = StageCache(tmp_path)
    (tmp_path / "maps").mkdir()
    (tmp_path / "maps" / "k.pkl").write_bytes(pickle.dumps(Evil()))
    assert cache.get("maps", "k") is None
    assert not (tmp_path / "pwned").exists() and not (tmp_path / "maps" / "k.pkl").exists()


def test_cache_off_writes_nothing(cfg_factory, tmp_path):
    row = _run(cfg_factory, tmp_path, "a", "cache=off")
    assert row["cache_hits"] == [] and not (tmp_path / "stage_cache").exists()


def test_keys_follow_their_inputs_and_quadnav_source():
    assert content_key("maps", {"a": 1}) == content_key("maps", {"a": 1})
    assert content_key("maps", {"a": 1}) != content_key("maps", {"a": 2})
    assert content_key("maps", {"a": 1}) != content_key("body", {"a": 1})
    assert len(source_digest()) == 64


def test_the_cache_keeps_under_its_size_evicting_the_least_recently_used(tmp_path):
    import os
    import time

    cache = StageCache(tmp_path, max_bytes=3000)
    payload = np.zeros(100)  # ~1 kB pickled
    for i, key in enumerate(("a", "b", "c")):
        cache.put("maps", key, payload)
        past = time.time() - 100 + i  # a, b, c stored in that order, a while ago
        os.utime(tmp_path / "maps" / f"{key}.pkl", (past, past))
    assert cache.get("maps", "a") is not None  # a is now the most recent
    cache.put("maps", "d", payload)
    kept = sorted(p.stem for p in (tmp_path / "maps").glob("*.pkl"))
    assert kept == ["a", "c", "d"]  # b, the least recently used, went
