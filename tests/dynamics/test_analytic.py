"""Analytic quadrotor: hover, exact free fall, first-order motors, rate tracking, saturation."""

from __future__ import annotations

import math

import pytest
import torch

from pafl.dynamics.analytic import AnalyticDynamics
from pafl.dynamics.base import GRAVITY, QuadParams
from pafl.math3d import quat_from_yaw
from tests.helpers import quad_params


def _dyn(n: int = 4, quad: QuadParams | None = None, z: float = 5.0, **kw) -> AnalyticDynamics:
    quad = quad or quad_params()
    dyn = AnalyticDynamics(quad, n, **kw)
    dyn.reset(torch.arange(n), torch.tensor([0.0, 0.0, z]).expand(n, 3).clone(),
              quat_from_yaw(torch.linspace(-1.0, 2.0, n)))
    return dyn


def _mean_motor(dyn) -> torch.Tensor:
    return dyn.state.motor.mean(-1)


def test_action_mapping():
    dyn = _dyn(3)
    q = dyn.quad
    thrust, rates = dyn.action_to_ctbr(torch.tensor([[-1.0, 0.0, 0.5, -1.0], [1.0, 1.0, 0.0, 0.0],
                                                     [0.0, 3.0, -3.0, 0.2]]))
    torch.testing.assert_close(thrust, torch.tensor([0.0, 4 * q.thrust_max, 2 * q.thrust_max]))
    torch.testing.assert_close(rates, torch.tensor([[0.0, 0.5 * q.omega_max[1], -q.omega_max[2]],
                                                    [q.omega_max[0], 0.0, 0.0],
                                                    [q.omega_max[0], -q.omega_max[1], 0.2 * q.omega_max[2]]]))
    thrust, _ = dyn.action_to_ctbr(dyn.hover_action(3))
    torch.testing.assert_close(thrust, torch.full((3,), q.mass * GRAVITY))


def test_allocation_maps_equal_motors_to_pure_thrust():
    q = quad_params()
    w = torch.full((4,), 2.0) @ q.allocation().T
    torch.testing.assert_close(w, torch.tensor([8.0, 0.0, 0.0, 0.0]))
    a = q.arm_length / math.sqrt(2)
    # front-left motor alone: +roll torque (its y is +a), -pitch torque (its x is +a, tau_y = -x T)
    torch.testing.assert_close(q.allocation() @ torch.tensor([1.0, 0.0, 0.0, 0.0]),
                               torch.tensor([1.0, a, -a, q.torque_coeff]))


@pytest.mark.parametrize("name", ["planner", "icra23"])
def test_hover_holds_position(name):
    dyn = _dyn(8, quad_params(name))
    p0 = dyn.state.pos.clone()
    thrust, rates = dyn.action_to_ctbr(dyn.hover_action(8))
    for _ in range(100):  # 2 s
        dyn.step(thrust, rates)
    assert (dyn.state.pos - p0).norm(dim=-1).max() < 1e-3
    assert dyn.state.vel.norm(dim=-1).max() < 1e-3 and dyn.state.omega.abs().max() < 1e-4


def test_free_fall_is_exact_without_drag():
    dyn = _dyn(4, quad_params(drag=0.0), z=0.0)
    p0 = dyn.state.pos.clone()
    dyn.state.motor[:] = 0.0  # motors start at hover thrust; cut them, else they lag down over motor_tau
    for k in range(1, 51):  # 1 s
        dyn.step(torch.zeros(4), torch.zeros(4, 3))
        if k % 10 == 0:
            t = k * dyn.dt
            expect = p0.clone()
            expect[:, 2] -= 0.5 * GRAVITY * t * t
            torch.testing.assert_close(dyn.state.pos, expect, atol=1e-4, rtol=0)
            torch.testing.assert_close(dyn.state.vel[:, 2], torch.full((4,), -GRAVITY * t), atol=1e-4, rtol=0)
    assert (dyn.state.vel[:, :2] == 0).all() and (dyn.state.motor == 0).all()


def test_drag_slows_horizontal_flight():
    q = quad_params(drag=0.1)
    dyn = _dyn(1, q)
    dyn.state.vel[:] = torch.tensor([10.0, 0.0, 0.0])
    thrust, rates = dyn.action_to_ctbr(dyn.hover_action(1))
    dyn.step(thrust, rates)
    # dv/dt = -drag/m v: over 20 ms about -0.1/0.85 * 10 * 0.02
    assert float(dyn.state.vel[0, 0]) == pytest.approx(10.0 * math.exp(-q.drag / q.mass * dyn.dt), rel=1e-3)


def test_motor_step_response_is_first_order():
    q = quad_params()
    dyn = _dyn(2, q, dt=q.motor_tau, substeps=4)  # one control step is exactly one time constant
    m0 = q.hover_thrust / 4
    target = 0.5 * (m0 + q.thrust_max)
    dyn.step(torch.full((2,), 4 * target), torch.zeros(2, 3))
    covered = (_mean_motor(dyn) - m0) / (target - m0)
    torch.testing.assert_close(covered, torch.full((2,), 1 - math.exp(-1.0)), atol=0.01 * (1 - math.exp(-1)), rtol=0)
    # and at the default control rate the whole curve follows 1 - exp(-t / tau)
    dyn = _dyn(2, q)
    for k in range(1, 11):
        dyn.step(torch.full((2,), 4 * target), torch.zeros(2, 3))
        expect = m0 + (target - m0) * (1 - math.exp(-k * dyn.dt / q.motor_tau))
        torch.testing.assert_close(_mean_motor(dyn), torch.full((2,), expect), atol=1e-4, rtol=0)


def test_body_rate_step_settles():
    q = quad_params()
    dyn = _dyn(1, q, z=50.0)
    action = dyn.hover_action(1)
    action[0, 1] = 1.0 / q.omega_max[0]  # 1 rad/s roll rate
    thrust, rates = dyn.action_to_ctbr(action)
    roll = []
    for _ in range(60):  # 1.2 s
        dyn.step(thrust, rates)
        roll.append(float(dyn.state.omega[0, 0]))
        assert dyn.state.omega[0, 1:].abs().max() < 1e-3  # no cross-coupling into pitch and yaw
    after = torch.tensor(roll[19:])  # t >= 0.4 s
    assert ((after - 1.0).abs() < 0.05).all()
    assert abs(roll[-1] - 1.0) < 1e-3
    assert max(roll) < 1.25  # a damped response, not an oscillation


def test_quaternion_stays_unit_under_random_actions():
    dyn = _dyn(16, z=1000.0)
    g = torch.Generator().manual_seed(0)
    for _ in range(500):
        a = torch.rand(16, 4, generator=g) * 2 - 1
        dyn.step(*dyn.action_to_ctbr(a))
    st = dyn.state
    torch.testing.assert_close(st.quat.norm(dim=-1), torch.ones(16), atol=1e-5, rtol=0)
    for t in st.tensors().values():
        assert torch.isfinite(t).all()
    assert (st.motor >= dyn.quad.thrust_min - 1e-6).all() and (st.motor <= dyn.quad.thrust_max + 1e-6).all()


def test_thrust_saturates_at_the_motor_limits():
    q = quad_params()
    dyn = _dyn(2, q)
    full = torch.tensor([[1.0, 0.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0]])
    for _ in range(17):  # 0.34 s, about 10 motor time constants
        dyn.step(*dyn.action_to_ctbr(full))
    torch.testing.assert_close(dyn.state.motor[0], torch.full((4,), q.thrust_max), atol=1e-3, rtol=0)
    torch.testing.assert_close(dyn.state.motor[1], torch.zeros(4), atol=1e-3, rtol=0)
    torch.testing.assert_close((dyn.state.motor @ q.allocation().T)[:, 0], torch.tensor([4 * q.thrust_max, 0.0]),
                               atol=4e-3, rtol=0)
    # commands beyond the limits (thrust far above 4 thrust_max, extreme rates) stay clamped per motor
    dyn = _dyn(2, q)
    for _ in range(20):
        dyn.step(torch.tensor([1000.0, -50.0]), torch.tensor([[100.0, -100.0, 100.0], [0.0, 0.0, 0.0]]))
        assert (dyn.state.motor >= q.thrust_min).all() and (dyn.state.motor <= q.thrust_max).all()


def test_bad_construction():
    with pytest.raises(ValueError, match="substeps"):
        AnalyticDynamics(quad_params(), 2, substeps=0)
    with pytest.raises(ValueError, match="unknown key"):
        quad_params(masss=1.0)


def test_numba_kernel_matches_the_torch_kernel():
    """kernel=numba is the torch step in one compiled loop: over 1 s of random commands (drag on, gyroscopic terms
    in play) the two agree to float32 rounding carried through 50 steps (measured: 1e-5 m, 3e-5 rad/s)."""
    n = 64
    ref, fast = _dyn(n, quad_params(drag=0.1)), _dyn(n, quad_params(drag=0.1), kernel="numba")
    g = torch.Generator().manual_seed(0)
    for _ in range(50):
        a = ref.hover_action(n) + 0.4 * (torch.rand(n, 4, generator=g) * 2 - 1)
        for d in (ref, fast):
            d.step(*d.action_to_ctbr(a))
    tol = {"pos": 1e-4, "vel": 2e-4, "quat": 2e-5, "omega": 5e-4, "motor": 1e-4}
    for k, t in ref.state.tensors().items():
        torch.testing.assert_close(fast.state.tensors()[k], t, atol=tol[k], rtol=0, msg=k)
    assert (ref.state.pos[:, 2] - 5.0).abs().max() > 0.05  # the commands do move the vehicles
    before = fast.state.pos
    fast.step(*fast.action_to_ctbr(fast.hover_action(n)))
    assert fast.state.pos is not before  # a fresh tensor per step, as the torch kernel gives: callers may keep it


def test_numba_kernel_refuses_other_devices_and_unknown_kernels():
    with pytest.raises(ValueError, match="choose one of torch, numba"):
        AnalyticDynamics(quad_params(), 2, kernel="warp")
    with pytest.raises(ValueError, match="CPU only"):
        AnalyticDynamics(quad_params(), 2, device="meta", kernel="numba")
