"""env.action: the policy's body rates as commanded (ctbr), or its yaw hard-wired to the direction of flight
(yaw_to_velocity): hand-computed rates, the policy's authority about the horizontal axes kept, the heading
turning onto the velocity in closed loop, and bad parameters named."""

from __future__ import annotations

import math

import pytest
import torch

from pafl.dynamics.analytic import AnalyticDynamics
from pafl.env.actions import BodyRates, YawToVelocity
from pafl.math3d import quat_from_yaw, quat_to_matrix, yaw_of
from pafl.registry import ACTIONS
from tests.helpers import composed, quad_params

OMEGA_MAX = torch.tensor([10.0, 10.0, 3.0])


def _pitch(theta: float) -> torch.Tensor:
    c, s = math.cos(theta), math.sin(theta)
    return torch.tensor([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def test_level_and_flying_sideways_the_yaw_rate_is_gain_times_the_heading_error():
    m = YawToVelocity(OMEGA_MAX, gain=1.5, min_speed=0.5)
    rot = torch.eye(3).expand(3, 3, 3)
    vel = torch.tensor([[0.0, 2.0, 0.0], [2.0, 2.0, 0.0], [0.1, 0.2, 5.0]])  # 90°, 45°, too slow horizontally
    out = m(torch.tensor([[0.3, -0.2, 2.5]]).expand(3, 3), rot, vel)
    torch.testing.assert_close(out, torch.tensor([[0.3, -0.2, min(1.5 * math.pi / 2, 3.0)],
                                                  [0.3, -0.2, 1.5 * math.pi / 4], [0.3, -0.2, 0.0]]))


def test_tilted_only_the_world_vertical_rate_is_replaced():
    m = YawToVelocity(OMEGA_MAX, gain=2.0)
    rot = torch.stack([_pitch(1.2), _pitch(-0.4) @ quat_to_matrix(quat_from_yaw(torch.tensor([0.7])))[0]])
    rates = torch.tensor([[0.4, -1.1, 0.8], [-0.3, 0.2, -0.5]])
    vel = torch.tensor([[-3.0, 1.0, 0.0], [1.0, -2.0, 1.0]])
    out = m(rates, rot, vel)
    world, world_out = torch.einsum("nij,nj->ni", rot, rates), torch.einsum("nij,nj->ni", rot, out)
    torch.testing.assert_close(world_out[:, :2], world[:, :2])  # roll/pitch authority about the horizontal axes
    torch.testing.assert_close(world_out[:, 2], m.yaw_rate(rot, vel))


def test_the_heading_turns_onto_the_velocity_in_closed_loop():
    quad = quad_params()
    dyn = AnalyticDynamics(quad, 2)
    dyn.reset(torch.arange(2), torch.tensor([[0.0, 0.0, 5.0]] * 2), quat_from_yaw(torch.tensor([0.0, 0.0])),
              vel=torch.tensor([[0.0, 3.0, 0.0], [-3.0, 0.0, 0.0]]))  # flying +y and -x, heading +x
    m = YawToVelocity(torch.tensor(quad.omega_max), gain=4.0)
    for _ in range(100):  # 2 s at 50 Hz, hover thrust, no commanded rates
        thrust, rates = dyn.action_to_ctbr(dyn.hover_action(2))
        dyn.step(thrust, m(rates, quat_to_matrix(dyn.state.quat), dyn.state.vel))
    want = torch.atan2(dyn.state.vel[:, 1], dyn.state.vel[:, 0])
    err = torch.remainder(yaw_of(dyn.state.quat) - want + math.pi, 2 * math.pi) - math.pi
    assert err.abs().max() < math.radians(3.0)
    assert torch.allclose(dyn.state.quat.norm(dim=-1), torch.ones(2), atol=1e-5)


def test_ctbr_is_the_default_and_keeps_the_rates():
    assert composed()["env"]["action"] == {"name": "ctbr"}
    rates = torch.randn(4, 3)
    assert ACTIONS.build_section({"name": "ctbr"}, "env.action", omega_max=OMEGA_MAX)(
        rates, torch.eye(3).expand(4, 3, 3), torch.randn(4, 3)) is rates
    assert isinstance(ACTIONS.build_section({"name": "ctbr"}, "env.action", omega_max=OMEGA_MAX), BodyRates)


@pytest.mark.parametrize("params, match", [({"gain": 0.0}, r"env.action.gain=0.0: a yaw gain > 0"),
                                           ({"min_speed": -1.0}, r"env.action.min_speed=-1.0: a speed >= 0")])
def test_bad_yaw_parameters_are_named(params, match):
    with pytest.raises(ValueError, match=match):
        ACTIONS.build_section({"name": "yaw_to_velocity", **params}, "env.action", omega_max=OMEGA_MAX)


def test_an_env_flies_with_the_yaw_hard_wired():
    from pafl.experiment import build_env

    env = build_env(composed("env.action.name=yaw_to_velocity"), num_envs=3)
    obs, rew, done, _ = env.step(torch.zeros(3, 4))
    assert torch.isfinite(obs["teacher"]).all() and isinstance(env.action_map, YawToVelocity)
