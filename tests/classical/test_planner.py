"""The PMM planner: hand-computed segment times, a trajectory through every waypoint in order, the thrust
bound, gates, collision repair on Columns, and its errors."""

import math

import numpy as np
import pytest
import torch

from pafl.classical.planner import PlanError, PlannerConfig, PMMPlanner, Route
from pafl.classical.route import CollisionCheck, case_route, plan_case
from pafl.eval.pmm import pmm_bound_for_case
from pafl.geometry.primitives import Geometry
from pafl.path import GuidingPath
from pafl.worlds.world import Case, World
from tests.helpers import prm_config, quad_params, shipped_world

G = 9.81
A = 28.0 / 0.85  # the planner quad's a_max


def _route(points, normals=None) -> Route:
    p = np.asarray(points, dtype=float)
    return Route(np.arange(1.0, len(p) + 1), p, np.zeros(len(p)), np.zeros_like(p) if normals is None else normals)


def test_horizontal_segment_from_rest_is_the_hand_computed_time():
    # full thrust tilted so that its vertical part carries the weight: d = a_h T^2 / 2, a_h = sqrt(a^2 - g^2)
    traj = PMMPlanner(PlannerConfig(), A).solve((0.0, -6.0, 1.3), (0.0, 0.0, 0.0), _route([(0.0, 7.5, 1.3)]))
    assert traj.duration == pytest.approx(math.sqrt(2 * 13.5 / math.sqrt(A**2 - G**2)), rel=1e-4)


def test_vertical_segment_uses_gravity():
    traj = PMMPlanner(PlannerConfig(), A).solve((0.0, 0.0, 1.0), (0.0, 0.0, 0.0), _route([(0.0, 0.0, 4.0)]))
    assert traj.duration == pytest.approx(math.sqrt(2 * 3.0 / (A - G)), rel=1e-4)


def test_a_waypoint_on_the_straight_line_costs_nothing():
    planner = PMMPlanner(PlannerConfig(), A)
    one = planner.solve((0.0, 0.0, 1.0), np.zeros(3), _route([(13.5, 0.0, 1.0)]))
    two = planner.solve((0.0, 0.0, 1.0), np.zeros(3), _route([(5.0, 0.0, 1.0), (13.5, 0.0, 1.0)]))
    assert two.duration == pytest.approx(one.duration, rel=1e-4)


def test_trajectory_passes_every_waypoint_in_order_within_the_thrust_bound():
    wps = [(3.0, 2.0, 1.5), (6.0, -1.0, 2.5), (9.0, 1.0, 1.0), (12.0, 0.0, 1.5)]
    traj = PMMPlanner(PlannerConfig(), A).solve((0.0, 0.0, 1.0), np.zeros(3), _route(wps))
    ends = np.cumsum(traj.leg_times)
    assert (np.diff(np.r_[0.0, ends]) > 0).all()  # each leg takes time: the waypoints come in order
    p_end, _ = traj.sample(ends)
    np.testing.assert_allclose(p_end, wps, atol=1e-5)
    u = traj.acc - np.array([0.0, 0.0, -G])  # thrust acceleration of every interval
    assert np.linalg.norm(u, axis=1).max() <= A * (1 + 1e-6)
    # between the samples the trajectory is continuous: position and velocity match across interval ends
    p, v = traj.sample(traj.t0[1:] - 1e-9)
    np.testing.assert_allclose(p, traj.p0[1:], atol=1e-5)
    np.testing.assert_allclose(v, traj.v0[1:], atol=1e-4)


def test_a_gate_is_crossed_forwards_at_the_least_speed():
    normal = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 0.0]])  # the gate at x = 5 faces +y: cross it sideways
    free = PMMPlanner(PlannerConfig(gate_speed=0.0), A).solve((0.0, 0.0, 1.0), np.zeros(3),
                                                               _route([(5.0, 0.0, 1.0), (8.0, 0.0, 1.0)], normal))
    traj = PMMPlanner(PlannerConfig(gate_speed=2.0), A).solve((0.0, 0.0, 1.0), np.zeros(3),
                                                               _route([(5.0, 0.0, 1.0), (8.0, 0.0, 1.0)], normal))
    assert abs(float(free.end_vel[0, 1])) < 0.01  # m/s: along the line, unconstrained
    assert float(traj.end_vel[0] @ normal[0]) >= 2.0 - 1e-6
    assert traj.duration > free.duration


def test_columns_case0_is_collision_free_and_within_10_percent_of_the_bound():
    world = shipped_world("columns")
    case = world.case(0)
    from pafl.path.prm import cached_path

    path = cached_path(world, case, prm_config("columns"))
    cfg = PlannerConfig()
    check = CollisionCheck(world, 0.15 + cfg.margin, cfg.samples_per_segment)
    traj = plan_case(PMMPlanner(cfg, A), check, path, case, np.asarray(case.start), np.zeros(3), "columns/case0")
    assert not check.failing(traj)[2].any()
    bound = pmm_bound_for_case(world, case, quad_params("planner"))
    assert bound <= traj.duration <= 1.10 * bound


def test_a_goal_inside_an_obstacle_names_the_case():
    geo = Geometry.empty()
    geo = Geometry(cylinders=torch.tensor([[5.0, 0.0, 0.3, 0.0, 3.0]]), box_center=geo.box_center,
                   box_half=geo.box_half, box_yaw=geo.box_yaw, annuli=geo.annuli)
    case = Case("blocked", (0.0, 0.0, 1.0), (5.0, 0.4, 1.0))  # 0.1 m from the cylinder's wall
    world = World("tiny", geo, (-1.0, -3.0, 0.0), (10.0, 3.0, 3.0), [case])
    path = GuidingPath(torch.tensor([case.start, case.goal]), torch.tensor([5.016]))
    check = CollisionCheck(world, 0.25, 8)
    with pytest.raises(PlanError, match="tiny/blocked"):
        plan_case(PMMPlanner(PlannerConfig(), A), check, path, case, np.asarray(case.start), np.zeros(3),
                  "tiny/blocked")


def test_bad_planner_settings_name_the_key():
    with pytest.raises(ValueError, match="policy.planner.segments"):
        PlannerConfig(segments=0)
    with pytest.raises(ValueError, match="policy.planner.margin"):
        PlannerConfig(margin=-0.1)
    with pytest.raises(ValueError, match="cannot hover"):
        PMMPlanner(PlannerConfig(), 9.0)


def test_case_route_is_the_targets_with_gate_normals():
    world = shipped_world("racing_mw")
    case = world.case(0)
    path = GuidingPath(torch.tensor([case.start, *case.targets]), torch.arange(1.0, len(case.targets) + 1))
    r = case_route(case, path)
    np.testing.assert_allclose(r.center, case.targets)
    gated = [g is not None for g in case.target_gates]
    assert ((np.abs(r.normal).sum(1) > 0) == gated).all() and (r.radius == 0).all()
