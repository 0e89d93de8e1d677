"""The step planner's torso-pose check (planning/steps/pose_check.py) on robosimian's bands.

Known answers: a level stance is served near the nominal height; a landing further below
the others leaves less slack, and one far enough below none; a block under the torso raises
the height that serves a stance, and a tall one serves none. And the two terrace stances
that issue 15's walks failed or could not plan: a descent the 3-D circles refuse, which a
torso raised over the tread's edge serves, and a stance across three treads, which none does.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from quadnav.gait.support_region import fit_torso_xy_yaw
from quadnav.maps.grid_map import GridMap
from quadnav.planning.steps.pose_check import SERVE_SLACK, PoseCheck
from quadnav.planning.steps.validity import plane_fit_moved, torso_can_shift
from quadnav.robot.torso_reach import torso_reach

TILT = 0.35


@pytest.fixture(scope="module")
def robosimian(models):
    model = models("robosimian")
    return model, torso_reach(model)


def flat_map(block: float = 0.0) -> GridMap:
    """Level ground at 0, with a ``block`` m high square of 0.6 m under the origin."""
    height = GridMap.from_region((-2.0, -2.0, 2.0, 2.0), 0.05, fill=0.0, name="height")
    gx, gy = height.mesh_xy()
    height.data[(np.abs(gx) < 0.3) & (np.abs(gy) < 0.3)] = block
    return height


def terraces_map() -> GridMap:
    """world=terraces' treads without its blocks: 1 m deep, up 0.15, 0.25, 0.35, then down."""
    height = GridMap.from_region((0.0, 0.0, 11.0, 4.0), 0.05, fill=0.0, name="height")
    gx, _ = height.mesh_xy()
    for x0, z in ((3, 0.15), (4, 0.4), (5, 0.75), (6, 0.4), (7, 0.15), (8, 0.0)):
        height.data[gx >= x0] = z
    return height


def serve(check, feet, leg, landing, xy, yaw=0.0):
    landing = np.asarray(landing, dtype=np.float64)
    _, gradient = plane_fit_moved(feet, landing[None], TILT)
    slack, z = check.serve(
        feet[None],
        np.array([leg - 1]),
        landing[None],
        np.asarray(xy)[None],
        np.array([yaw]),
        gradient,
    )
    return float(slack[0]), float(z[0])


def check_on(robosimian, height: GridMap) -> PoseCheck:
    model, torso = robosimian
    spec = model.spec
    return PoseCheck(torso, height, spec.nominal_height, spec.step_height)


def base_feet(robosimian) -> np.ndarray:
    return np.column_stack([robosimian[0].spec.base_state, np.zeros(4)])


def test_a_level_stance_is_served_near_the_nominal_height(robosimian):
    feet = base_feet(robosimian)
    slack, z = serve(check_on(robosimian, flat_map()), feet, 1, feet[0] + [0.1, 0.0, 0.0], (0, 0))
    assert slack > 0.15  # every limb well inside its band
    assert z == pytest.approx(robosimian[0].spec.nominal_height, abs=0.05)


def test_a_landing_further_below_leaves_less_slack_and_far_below_none(robosimian):
    check, feet = check_on(robosimian, flat_map()), base_feet(robosimian)
    slacks = [serve(check, feet, 1, feet[0] + [0.1, 0.0, -dz], (0, 0))[0] for dz in (0.1, 0.3, 0.5)]
    assert slacks[0] > slacks[1] > slacks[2] > 0.0
    # 0.8 m below the others: no crouch of the three and stretch of the fourth reaches it
    assert serve(check, feet, 1, feet[0] + [0.1, 0.0, -0.8], (0, 0))[0] < 0.0


def test_a_block_under_the_torso_raises_it_and_a_tall_one_serves_nothing(robosimian):
    feet = base_feet(robosimian)
    landing = feet[0] + [0.1, 0.0, 0.0]
    low = serve(check_on(robosimian, flat_map(0.1)), feet, 1, landing, (0, 0))
    high = serve(check_on(robosimian, flat_map(0.4)), feet, 1, landing, (0, 0))
    # the torso's underside stays 5 cm over the block: 0.4 m lifts it ~0.15 m over nominal
    assert high[1] > low[1] + 0.1
    assert 0.0 < high[0] < low[0]
    assert serve(check_on(robosimian, flat_map(0.8)), feet, 1, landing, (0, 0))[0] < 0.0


def shift_centre(robosimian, feet, leg, landing, three_d: bool):
    """``torso_can_shift``'s region centre for the move, as the step planner takes it."""
    model = robosimian[0]
    spec, reach = model.spec, model.reach
    landing = np.asarray(landing, dtype=np.float64)
    after = feet.copy()
    after[leg - 1] = landing
    yaw = np.array([fit_torso_xy_yaw(after[:, :2], spec.base_state)[1]])
    offsets = plane_fit_moved(feet, landing[None], TILT)[0]
    args = (spec.base_state, reach.range_radius, spec.support_margin, 0.03)
    if three_d:
        ok, xy = torso_can_shift(
            feet, leg, landing[None], yaw, *args, reach.vertical, TILT, offsets, centroid=True
        )
    else:
        ok, xy = torso_can_shift(feet[:, :2], leg, landing[None, :2], yaw, *args, centroid=True)
    return bool(ok[0]), xy[0], float(yaw[0])


def test_a_terrace_descent_the_3d_circles_refuse_is_served_by_a_raised_torso(robosimian):
    # front left on the top tread (0.75 m), the other three on the 0.40 m treads either side
    feet = np.array([[5.9, 2.8, 0.75], [6.2, 1.7, 0.4], [4.8, 1.4, 0.4], [4.8, 2.8, 0.4]])
    landing = [6.3, 2.8, 0.4]  # front left steps down, clear of the edge
    assert not shift_centre(robosimian, feet, 1, landing, three_d=True)[0]
    ok, xy, yaw = shift_centre(robosimian, feet, 1, landing, three_d=False)
    assert ok
    slack, z = serve(check_on(robosimian, terraces_map()), feet, 1, landing, xy, yaw)
    assert slack > 0.0
    assert z > 0.75 + 0.3  # the torso stands over the top tread, not the feet's mean


def test_a_stance_across_three_treads_is_refused_though_the_circles_pass(robosimian):
    # feet at 0.75, 0.75, 0.40 and 0.15 m: the walks failed their IK here
    feet = np.array([[5.3, 3.5, 0.75], [5.4, 2.4, 0.75], [4.1, 2.3, 0.4], [3.9, 3.6, 0.15]])
    landing = [4.2, 3.4, 0.4]
    ok, xy, yaw = shift_centre(robosimian, feet, 4, landing, three_d=True)
    assert ok
    assert serve(check_on(robosimian, terraces_map()), feet, 4, landing, xy, yaw)[0] < 0.0


def test_the_crawl_takes_the_centre_the_step_planner_kept_the_descent_for(robosimian):
    """The gait asks the same question (``CrawlGait._served_xy``): its torso goes over the
    centre of the 3-D circles' region where a torso height serves the step from there, and
    over the flat circles' centre where that region leaves it unserved."""
    from quadnav.gait.crawl import CrawlGait
    from quadnav.gait.support_region import plane_offsets, torso_target

    model = robosimian[0]
    spec, reach = model.spec, model.reach
    feet = np.array([[5.9, 2.8, 0.75], [6.2, 1.7, 0.4], [4.8, 1.4, 0.4], [4.8, 2.8, 0.4]])
    landing = np.array([6.3, 2.8, 0.4])
    after = feet.copy()
    after[0] = landing
    heading = fit_torso_xy_yaw(after[:, :2], spec.base_state)[1]
    radii, margin = reach.range_radius, spec.support_margin
    target = torso_target(
        feet,
        after,
        1,
        heading,
        spec.base_state,
        radii,
        margin,
        vertical_offset=plane_offsets(np.vstack([feet, landing]), TILT),
        vertical_range=reach.vertical,
    )
    check = check_on(robosimian, terraces_map())
    xy = CrawlGait()._served_xy(
        check, target, feet, landing, 1, heading, spec.base_state, radii, margin, TILT
    )
    ok, flat = torso_can_shift(
        feet[:, :2],
        1,
        landing[None, :2],
        np.array([heading]),
        spec.base_state,
        radii,
        margin,
        0.0,
        centroid=True,
    )
    # the 3-D region's own centre serves it here (the planner's grid, 3 cm inside every
    # circle, found no 3-D point and served it from the flat centre): the crawl keeps it
    assert not target.empty and ok[0]
    assert serve(check, feet, 1, landing, target.xy, heading)[0] >= SERVE_SLACK
    np.testing.assert_array_equal(xy, target.xy)
    # with no 3-D region, the flat circles' centre, which serves the step
    empty = dataclasses.replace(target, empty=True)
    xy = CrawlGait()._served_xy(
        check, empty, feet, landing, 1, heading, spec.base_state, radii, margin, TILT
    )
    np.testing.assert_allclose(xy, flat[0])
    assert serve(check, feet, 1, landing, xy, heading)[0] >= SERVE_SLACK
