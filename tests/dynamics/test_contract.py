"""One contract, every registered dynamics backend: shapes and dtypes, partial reset, hover, free fall,
thrust limits, determinism; and a cross-backend gap over a 1 s open-loop command sequence.

Free fall is checked against the exact parabola within the error of a first-order integrator,
``0.5 g h t`` (h the substep): the analytic backend is exact for constant acceleration, PyBullet's
semi-implicit Euler leads by exactly that much (0.49 mm after one 20 ms step, 2.5 cm after 1 s).
"""

from __future__ import annotations

import math

import pytest
import torch

from pafl.dynamics.base import GRAVITY, Dynamics
from pafl.math3d import quat_from_yaw
from pafl.registry import DYNAMICS
from tests.helpers import quad_params

BACKENDS = [pytest.param(n, marks=pytest.mark.pybullet) if n == "pybullet" else n for n in DYNAMICS.names()]
BACKENDS.append("analytic[numba]")  # the analytic backend's numba kernel (dynamics.kernel=numba) keeps the contract too
SHAPES = {"pos": (3,), "vel": (3,), "quat": (4,), "omega": (3,), "motor": (4,)}
N = 6
Z0 = torch.tensor([0.0, 0.0, 5.0])


def build(name: str, n: int = N, **quad_overrides) -> Dynamics:
    if name == "pybullet":
        pytest.importorskip("pybullet")
    kw = {"kernel": "numba"} if name == "analytic[numba]" else {}
    return DYNAMICS.build(name.split("[")[0], quad=quad_params(**quad_overrides), num_envs=n, device="cpu", **kw)


def level(dyn: Dynamics, ids: torch.Tensor | None = None) -> None:
    ids = torch.arange(dyn.num_envs) if ids is None else ids
    dyn.reset(ids, Z0.expand(len(ids), 3), quat_from_yaw(torch.zeros(len(ids))))


@pytest.mark.parametrize("name", BACKENDS)
def test_state_shapes_dtypes_and_partial_reset(name):
    dyn = build(name)
    for key, shape in SHAPES.items():
        t = getattr(dyn.state, key)
        assert t.shape == (N, *shape) and t.dtype == torch.float32 and torch.isfinite(t).all(), key
    level(dyn)
    thrust, rates = dyn.action_to_ctbr(dyn.hover_action(N) + 0.1)
    for _ in range(5):
        dyn.step(thrust, rates)
    before = dyn.state.clone()
    ids = torch.tensor([1, 4])
    pos = torch.tensor([[1.0, 2.0, 3.0], [-1.0, 0.5, 2.0]])
    vel = torch.tensor([[0.5, 0.0, -0.2], [0.0, 1.0, 0.0]])
    omega = torch.tensor([[0.0, 0.0, 1.0], [0.3, 0.0, 0.0]])
    dyn.reset(ids, pos, 2.0 * quat_from_yaw(torch.tensor([0.3, -1.0])), vel=vel, omega=omega)  # not unit
    st = dyn.state
    torch.testing.assert_close(st.pos[ids], pos)
    torch.testing.assert_close(st.vel[ids], vel)
    torch.testing.assert_close(st.omega[ids], omega)
    torch.testing.assert_close(st.quat[ids], quat_from_yaw(torch.tensor([0.3, -1.0])))
    torch.testing.assert_close(st.motor[ids], torch.full((2, 4), dyn.quad.hover_thrust / 4))
    others = torch.tensor([0, 2, 3, 5])
    for key in SHAPES:
        torch.testing.assert_close(getattr(st, key)[others], getattr(before, key)[others])
    # the reset state is the one the next step starts from
    dyn.step(*dyn.action_to_ctbr(dyn.hover_action(N)))
    assert (dyn.state.pos[ids] - (pos + vel * dyn.dt)).norm(dim=-1).max() < 0.01


@pytest.mark.parametrize("name", BACKENDS)
def test_hover_holds(name):
    dyn = build(name)
    level(dyn)
    thrust, rates = dyn.action_to_ctbr(dyn.hover_action(N))
    for _ in range(100):  # 2 s
        dyn.step(thrust, rates)
    assert (dyn.state.pos - Z0).norm(dim=-1).max() < 1e-3
    assert dyn.state.vel.norm(dim=-1).max() < 1e-3 and dyn.state.omega.abs().max() < 1e-3
    torch.testing.assert_close(dyn.state.quat, quat_from_yaw(torch.zeros(N)), atol=1e-4, rtol=0)


@pytest.mark.parametrize("name", BACKENDS)
def test_free_fall(name):
    dyn = build(name, drag=0.0)
    level(dyn)
    dyn.state.motor[:] = 0.0  # motors start at hover thrust; cut them
    h = dyn.dt / dyn.substeps
    for k in range(1, 51):  # 1 s
        dyn.step(torch.zeros(N), torch.zeros(N, 3))
        t = k * dyn.dt
        torch.testing.assert_close(dyn.state.vel[:, 2], torch.full((N,), -GRAVITY * t), atol=1e-4, rtol=1e-5)
        z_exact = float(Z0[2]) - 0.5 * GRAVITY * t * t
        assert (dyn.state.pos[:, 2] - z_exact).abs().max() <= 0.5 * GRAVITY * h * t + 1e-4
    assert dyn.state.vel[:, :2].abs().max() < 1e-5 and (dyn.state.motor == 0).all()


@pytest.mark.parametrize("name", BACKENDS)
def test_thrust_limits(name):
    dyn = build(name, n=2)
    q = dyn.quad
    level(dyn)
    full = torch.tensor([[1.0, 0.0, 0.0, 0.0], [-1.0, 0.0, 0.0, 0.0]])
    for _ in range(17):  # about 10 motor time constants
        dyn.step(*dyn.action_to_ctbr(full))
    torch.testing.assert_close(dyn.state.motor[0], torch.full((4,), q.thrust_max), atol=1e-3, rtol=0)
    torch.testing.assert_close(dyn.state.motor[1], torch.zeros(4), atol=1e-3, rtol=0)
    v0 = dyn.state.vel[:, 2].clone()
    dyn.step(*dyn.action_to_ctbr(full))
    acc = (dyn.state.vel[:, 2] - v0) / dyn.dt  # drag changes it by drag / m * v dt, under 1 %
    expect = torch.tensor([4 * q.thrust_max / q.mass - GRAVITY, -GRAVITY])
    torch.testing.assert_close(acc, expect, atol=0.05 * abs(float(expect[0])), rtol=0)
    for _ in range(10):  # commands far beyond the limits stay clamped per motor
        dyn.step(torch.tensor([1000.0, -50.0]), torch.tensor([[100.0, -100.0, 100.0], [0.0, 0.0, 0.0]]))
        assert (dyn.state.motor >= q.thrust_min).all() and (dyn.state.motor <= q.thrust_max).all()


@pytest.mark.parametrize("name", BACKENDS)
def test_determinism_for_a_seed(name):
    def fly(seed: int) -> dict[str, torch.Tensor]:
        dyn = build(name)
        level(dyn)
        g = torch.Generator().manual_seed(seed)
        for _ in range(25):
            dyn.step(*dyn.action_to_ctbr(dyn.hover_action(N) + 0.3 * torch.randn(N, 4, generator=g)))
        return dyn.state.tensors()

    a, b, c = fly(3), fly(3), fly(4)
    for key in SHAPES:
        assert torch.equal(a[key], b[key]), key
    assert not torch.equal(a["pos"], c["pos"])


# ---------------------------------------------------------------------- cross-backend gap
POS_BOUND_M = 0.05
ATT_BOUND_DEG = 3.0


def open_loop_sequence(n: int, hover: torch.Tensor) -> list[torch.Tensor]:
    """1 s (50 control steps) of thrust and roll / pitch / yaw-rate sinusoids around hover, one phase per env."""
    phase = torch.linspace(0.0, math.pi, n)
    seq = []
    for k in range(50):
        t = k * 0.02
        a = hover.clone()
        a[:, 0] += 0.15 * torch.sin(2 * math.pi * 1.5 * t + phase)
        a[:, 1] = 0.2 * torch.sin(2 * math.pi * t + phase)   # roll rate up to 2 rad/s
        a[:, 2] = 0.15 * torch.cos(2 * math.pi * 0.7 * t + phase)
        a[:, 3] = 0.25 * torch.cos(phase)  # yaw rate up to 1 rad/s: gyroscopic coupling in play
        seq.append(a)
    return seq


def attitude_gap_deg(qa: torch.Tensor, qb: torch.Tensor) -> torch.Tensor:
    return torch.rad2deg(2 * torch.acos((qa * qb).sum(-1).abs().clamp(max=1.0)))


@pytest.mark.pybullet
def test_cross_backend_gap_over_one_second():
    """Same 1 s open-loop CTBR sequence on both backends (planner drone, drag on).

    Bounds: 5 cm, 3 deg (the issue's). Where they differ is the integrator only, the action path is
    shared code: PyBullet's semi-implicit Euler uses the end-of-substep rates and velocity, so its
    attitude leads by ``h/2 |d omega|`` and its position by ``h/2 |d v|`` plus the effect of that
    attitude lead on the thrust direction. Measured: 1.9 cm and 0.4 deg; body rates agree to 1e-5 rad/s.
    """
    n = 4
    ana, pyb = build("analytic", n=n), build("pybullet", n=n)
    for d in (ana, pyb):
        d.reset(torch.arange(n), Z0.expand(n, 3), quat_from_yaw(torch.linspace(-1.0, 2.0, n)))
    pos_gap, att_gap = 0.0, 0.0
    for a in open_loop_sequence(n, ana.hover_action(n)):
        for d in (ana, pyb):
            d.step(*d.action_to_ctbr(a))
        pos_gap = max(pos_gap, float((ana.state.pos - pyb.state.pos).norm(dim=-1).max()))
        att_gap = max(att_gap, float(attitude_gap_deg(ana.state.quat, pyb.state.quat).max()))
        assert (ana.state.omega - pyb.state.omega).abs().max() < 1e-4
    assert (ana.state.pos - Z0).norm(dim=-1).min() > 0.3  # the sequence does move the vehicles
    print(f"cross-backend gap over 1 s: position {100 * pos_gap:.2f} cm, attitude {att_gap:.2f} deg")
    assert pos_gap <= POS_BOUND_M and att_gap <= ATT_BOUND_DEG
