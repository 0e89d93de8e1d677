"""The body planners' keys: each bad value's whole message, and the edge values that are
accepted (issue 19's body-config survivors)."""

from __future__ import annotations

import re

import pytest

from quadnav.errors import ConfigError
from quadnav.planning.body.astar import AStarBodyPlannerConfig
from quadnav.planning.body.ompl_planner import OmplBodyPlannerConfig
from quadnav.planning.body.traversability import StateCostConfig, check_number

# key, a refused value, the bound and unit its message states
REFUSED = [
    ("w_g", -1.0, ">= 0", "weight"),
    ("step_weight", -0.5, ">= 0", "weight"),
    ("w_x", -1.0, ">= 0", "metric weight"),
    ("w_y", -1.0, ">= 0", "metric weight"),
    ("w_yaw", -1.0, ">= 0", "metric weight"),
    ("cost_threshold", -0.1, ">= 0", "normalised cost"),
    ("foot_slack_m", -0.1, ">= 0", "metres"),
    ("max_height_spread_m", 0.0, "> 0", "metres"),
    ("body_clearance_m", 0.0, "> 0", "metres"),
    ("max_leg_offset_m", 0.0, "> 0", "metres"),
    ("torso_tilt_deg", -1.0, ">= 0", "degrees"),
    ("w_side_slope", -1.0, ">= 0", "weight"),
    ("w_roughness", -1.0, ">= 0", "weight"),
]
ASTAR_REFUSED = [
    ("dx", 0.0, "> 0", "metres"),
    ("dy", -0.1, "> 0", "metres"),
    ("dyaw_deg", 0.0, "> 0", "degrees"),
    ("w_h", -1.0, ">= 0", "weight"),
    ("w_crab", -1.0, ">= 0", "weight"),
    ("w_turn", -1.0, ">= 0", "weight"),
    ("goal_threshold", 0.0, "> 0", "metric units"),
    ("max_expansions", 0, ">= 1", "expansions"),
    ("time_budget_s", 0.0, "> 0", "seconds"),
    ("auto_expansions", -1, ">= 0", "expansions"),
    ("lattice_bound_max_states", 0, "> 0", "states"),
    ("max_lattice_states", 0, ">= 1", "states"),
]


def _message(key, value, bound, unit):
    return (
        "^"
        + re.escape(f"planner.body.{key}={value}: must be a finite number {bound} ({unit})")
        + "$"
    )


@pytest.mark.parametrize(("key", "value", "bound", "unit"), REFUSED)
def test_a_bad_state_cost_key_is_refused_with_its_bound_and_unit(key, value, bound, unit):
    with pytest.raises(ConfigError, match=_message(key, value, bound, unit)):
        StateCostConfig(**{key: value})
    with pytest.raises(ConfigError, match=_message(key, value, bound, unit)):
        AStarBodyPlannerConfig(**{key: value})


@pytest.mark.parametrize(("key", "value", "bound", "unit"), ASTAR_REFUSED)
def test_a_bad_astar_key_is_refused_with_its_bound_and_unit(key, value, bound, unit):
    with pytest.raises(ConfigError, match=_message(key, value, bound, unit)):
        AStarBodyPlannerConfig(**{key: value})


def test_a_bad_ompl_key_is_refused_with_its_bound_and_unit():
    with pytest.raises(ConfigError, match=_message("check_resolution_m", 0.0, "> 0", "metres")):
        OmplBodyPlannerConfig(check_resolution_m=0.0)
    with pytest.raises(ConfigError, match=_message("time_limit_s", -1.0, "> 0", "seconds")):
        OmplBodyPlannerConfig(time_limit_s=-1.0)


def test_the_edge_values_are_accepted():
    """Zero where a weight may be zero, one expansion, one state, no optional limit."""
    zeros = {
        k: 0.0 for k in ("w_g", "step_weight", "w_x", "w_y", "w_yaw", "w_side_slope", "w_roughness")
    }
    cfg = StateCostConfig(**zeros, cost_threshold=0.0, foot_slack_m=0.0, torso_tilt_deg=0.0)
    assert cfg.metric == (0.0, 0.0, 0.0)
    cfg = StateCostConfig(max_height_spread_m=0.3, body_clearance_m=None, max_leg_offset_m=0.2)
    assert (cfg.max_height_spread_m, cfg.body_clearance_m) == (0.3, None)
    cfg = AStarBodyPlannerConfig(
        w_crab=0.0,
        w_turn=0.0,
        w_h=0.0,
        max_expansions=1,
        auto_expansions=0,
        max_lattice_states=1,
        dyaw_deg=360.0,
    )
    assert (cfg.max_expansions, cfg.max_lattice_states, cfg.n_yaw) == (1, 1, 1)


def test_a_yaw_step_must_divide_the_turn():
    message = (
        "^"
        + re.escape(
            "planner.body.dyaw_deg=25.0: 360 / dyaw_deg must be a whole number of yaw bins "
            "(e.g. 22.5, 30, 45, 90)"
        )
        + "$"
    )
    with pytest.raises(ConfigError, match=message):
        AStarBodyPlannerConfig(dyaw_deg=25.0)


def test_roughness_needs_its_unit():
    message = (
        "^"
        + re.escape(
            "planner.body.w_roughness=0.5 needs max_leg_offset_m (it is the roughness's unit); "
            "set w_roughness=0 or give max_leg_offset_m"
        )
        + "$"
    )
    with pytest.raises(ConfigError, match=message):
        StateCostConfig(w_roughness=0.5, max_leg_offset_m=None)
    assert StateCostConfig(w_roughness=0.0, max_leg_offset_m=None).max_leg_offset_m is None


def test_check_number_states_a_strict_or_a_loose_bound():
    with pytest.raises(
        ConfigError, match=r"^planner\.body\.k=x: must be a finite number > 2 \(u\)$"
    ):
        check_number("k", "x", "u", minimum=2.0)
    with pytest.raises(
        ConfigError, match=r"^planner\.body\.k=1: must be a finite number >= 2 \(u\)$"
    ):
        check_number("k", 1, "u", minimum=2.0, strict=False)
    assert check_number("k", 2, "u", minimum=2.0, strict=False) == 2.0
    assert check_number("k", "2.5", "u", minimum=2.0) == 2.5
