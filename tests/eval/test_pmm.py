"""PMM bound: hand-computed single segments, waypoint behaviour, monotonicity, the shipped cases."""

import math

import numpy as np
import pytest

from pafl.eval.pmm import _bang_bang_time, pmm_bound_for_case, pmm_min_time, pmm_solve
from tests.helpers import quad_params, shipped_world

G = 9.81
A = 28.0 / 0.85  # planner quad: 4 x 7 N over 0.85 kg
START, GOAL = (0.0, -6.0, 1.3), (0.0, 7.5, 1.3)  # Columns case 0, 13.5 m along y


def test_horizontal_segment_from_rest_is_exact():
    d = 13.5
    assert pmm_min_time([START, GOAL], A) == pytest.approx(math.sqrt(2 * d / math.sqrt(A**2 - G**2)), rel=1e-3)


def test_vertical_segments_use_gravity():
    up = pmm_min_time([(0, 0, 1), (0, 0, 4)], A)
    down = pmm_min_time([(0, 0, 4), (0, 0, 1)], A)
    assert up == pytest.approx(math.sqrt(2 * 3 / (A - G)), rel=1e-3)
    assert down == pytest.approx(math.sqrt(2 * 3 / (A + G)), rel=1e-3)


def test_start_velocity_along_the_segment():
    # d - v T = a_h T^2 / 2  ->  T = (sqrt(v^2 + 2 a_h d) - v) / a_h
    ah, v, d = math.sqrt(A**2 - G**2), 5.0, 13.5
    t = pmm_min_time([START, GOAL], A, v0=(0.0, v, 0.0))
    assert t == pytest.approx((math.sqrt(v * v + 2 * ah * d) - v) / ah, rel=1e-3)


def test_columns_case0_about_093_s():
    quad = quad_params("planner")
    assert quad.a_max == pytest.approx(A)
    world = shipped_world("columns")
    assert pmm_bound_for_case(world, world.case(0), quad) == pytest.approx(0.93, rel=0.02)


def test_waypoint_on_the_line_changes_little_and_detour_costs():
    straight = pmm_min_time([START, GOAL], A)
    on_line = pmm_min_time([START, (0.0, 0.75, 1.3), GOAL], A)
    several = pmm_min_time([START, (0.0, -3.0, 1.3), (0.0, 0.75, 1.3), (0.0, 4.0, 1.3), GOAL], A)
    detour = pmm_min_time([START, (3.0, 0.75, 1.3), GOAL], A)
    assert on_line == pytest.approx(straight, rel=0.02)
    assert several == pytest.approx(straight, rel=0.02)
    assert detour > 1.05 * straight


def test_monotone_in_a_max():
    pts = [START, (3.0, 0.75, 2.0), (-2.0, 4.0, 1.0), GOAL]
    times = [pmm_min_time(pts, a) for a in (15.0, 25.0, 35.0, 50.0)]
    assert np.all(np.diff(times) < 0)
    single = [pmm_min_time([START, GOAL], a) for a in (15.0, 25.0, 35.0, 50.0)]
    assert np.all(np.diff(single) < 0)


def test_racing_mw_deterministic_and_between_simple_bounds():
    # its speed (about 0.3 s here) is a benchmark figure, not a test: a timed assert fails on a loaded machine
    world = shipped_world("racing_mw")
    case = world.case(0)
    pts = np.array([case.start, *case.waypoints, case.goal])
    r = pmm_solve(pts, A)
    assert pmm_solve(pts, A).time == r.time
    assert r.leg_times.shape == (8,) and r.velocities.shape == (9, 3)
    # at least the first leg from rest; at most flying every leg from rest to rest
    legs = np.linalg.norm(pts[1:] - pts[:-1], axis=1)
    assert pmm_min_time(pts[:2], A) <= r.time < sum(2 * math.sqrt(d / (A - G)) for d in legs)


def test_bang_bang_hand_computed():
    # rest to rest over 1 m at +-1 m/s^2: 1 s up, 1 s down
    assert float(_bang_bang_time(np.array(1.0), np.array(0.0), np.array(0.0), 1.0, -1.0)) == pytest.approx(2.0)
    # 2 m/s to rest over 2 m at -1: exactly the braking distance, 2 s
    assert float(_bang_bang_time(np.array(2.0), np.array(2.0), np.array(0.0), 1.0, -1.0)) == pytest.approx(2.0)


def test_rejects_bad_input():
    with pytest.raises(ValueError):
        pmm_min_time([START], A)
    with pytest.raises(ValueError):
        pmm_min_time([START, GOAL], 9.0)
