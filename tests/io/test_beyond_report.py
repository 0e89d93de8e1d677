"""The paper table's list of what quadnav adds to the report (``tables.BEYOND_REPORT``) says,
per addition, the default that turns it on and the ``preset=report_like`` value that turns it
off: both must be what the configs compose to, or the table tells its reader wrong."""

from __future__ import annotations

import math

import yaml
from omegaconf import OmegaConf

from quadnav.io.tables import BEYOND_REPORT


def _value(text: str):
    v = yaml.safe_load(text)
    return math.inf if v == ".inf" else v


def _same(got, want) -> bool:
    if isinstance(want, float) and isinstance(got, int | float):
        return math.isclose(float(got), want)
    return got == want


def test_each_addition_is_on_by_default_and_off_in_report_like(cfg_factory):
    defaults, report_like = cfg_factory(), cfg_factory("preset=report_like")
    assert len(BEYOND_REPORT) >= 10
    for what, on, off in BEYOND_REPORT:
        key, on_value = on.split("=", 1)
        assert _same(OmegaConf.select(defaults, key), _value(on_value)), what
        first, *more = off.split(", ")
        assert _same(OmegaConf.select(report_like, key), _value(first)), what
        parent = key.rsplit(".", 1)[0]
        for extra in more:  # "report, h_step_cost=false": another key of the same group
            k, v = extra.split("=", 1)
            assert _same(OmegaConf.select(report_like, f"{parent}.{k}"), _value(v)), what
