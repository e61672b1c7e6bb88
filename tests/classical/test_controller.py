"""The geometric tracking controller on the analytic backend: hover, a straight line, the thrust limits."""

import math

import pytest
import torch

from pafl.classical.controller import GeometricController, Reference
from pafl.dynamics.analytic import AnalyticDynamics
from pafl.registry import CONTROLLERS
from tests.helpers import quad_params

DT = 0.02  # s, 50 Hz as the env


def _fly(ref_at, seconds: float, p0=(0.0, 0.0, 1.0), n: int = 1):
    """Track ``ref_at(t) -> Reference`` for ``seconds``; the final state and the reference then."""
    quad = quad_params("planner")
    dyn = AnalyticDynamics(quad, n, dt=DT, substeps=4)
    dyn.reset(torch.arange(n), torch.tensor([p0] * n), torch.tensor([[1.0, 0.0, 0.0, 0.0]] * n))
    ctrl = CONTROLLERS.build("geometric", quad=quad)
    w_max = torch.tensor(quad.omega_max)
    steps = int(round(seconds / DT))
    for k in range(steps):
        thrust, rates = ctrl(dyn.state, ref_at(k * DT))
        dyn.step(thrust.clamp(0.0, quad.max_total_thrust), torch.maximum(torch.minimum(rates, w_max), -w_max))
    return dyn.state, ref_at(steps * DT)


def _still(p):
    z = torch.zeros(1, 3)
    return lambda t: Reference(torch.tensor([p]), z, z, torch.zeros(1))


def test_hover_holds_within_a_millimetre():
    st, ref = _fly(_still((0.0, 0.0, 1.0)), 2.0)
    assert (st.pos - ref.pos).norm() < 1e-3
    assert st.vel.norm() < 1e-3


def test_a_step_of_half_a_metre_settles_within_a_centimetre_in_two_seconds():
    st, ref = _fly(_still((0.5, -0.5, 1.5)), 2.0)
    assert (st.pos - ref.pos).norm() < 0.01


def test_straight_line_at_5_m_s_tracked_within_5_cm():
    v = torch.tensor([[3.0, 4.0, 0.0]])  # 5 m/s, accelerated at 5 m/s^2 for the first second
    a0 = v / 1.0

    def ref(t):
        if t < 1.0:
            return Reference(torch.tensor([[0.0, 0.0, 1.0]]) + 0.5 * a0 * t**2, a0 * t, a0, torch.zeros(1))
        p = torch.tensor([[0.0, 0.0, 1.0]]) + 0.5 * a0 + v * (t - 1.0)
        return Reference(p, v, torch.zeros(1, 3), torch.zeros(1))

    st, r = _fly(ref, 3.0)
    # linear drag (0.1 N per m/s) that the controller does not model leaves a steady lag of drag * v / (m kp)
    lag = 0.1 * 5.0 / (0.85 * 16.0)
    assert (st.pos - r.pos).norm() < lag + 0.02
    assert (st.vel - r.vel).norm() < 0.05


def test_a_saturated_command_keeps_its_vertical_part():
    quad = quad_params("planner")
    ctrl = GeometricController(quad, thrust_fraction=0.9, min_up_g=0.5)
    z = torch.zeros(1, 3)
    far = Reference(torch.tensor([[100.0, 0.0, -50.0]]), z, z, torch.zeros(1))  # far ahead and far below
    from pafl.dynamics.base import QuadState

    a = ctrl.thrust_acc(QuadState.zeros(1, "cpu"), far)
    assert a.norm() == pytest.approx(0.9 * quad.a_max, rel=1e-5)
    assert float(a[0, 2]) == pytest.approx(0.5 * 9.81, rel=1e-5)
    assert math.isclose(float(a[0, 1]), 0.0, abs_tol=1e-6) and float(a[0, 0]) > 0


def test_bad_gains_name_the_key():
    quad = quad_params("planner")
    with pytest.raises(ValueError, match="policy.controller.kp"):
        GeometricController(quad, kp=-1.0)
    with pytest.raises(ValueError, match="policy.controller.thrust_fraction"):
        GeometricController(quad, thrust_fraction=1.5)
