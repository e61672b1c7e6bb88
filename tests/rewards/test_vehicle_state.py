"""What a reward term may read of the vehicle (RewardState's vehicle fields), end to end through FlightEnv.step:
an altitude-hold and a tilt penalty, the two terms docs/plugins.md walks through, against hand-computed values."""

from __future__ import annotations

import copy
import math

import pytest
import torch

from pafl.experiment import build_env
from pafl.math3d import quat_from_yaw
from pafl.registry import REWARDS
from pafl.rewards import RewardState
from tests.helpers import composed


def _altitude_error(state: RewardState, z_ref: float = 1.3) -> torch.Tensor:
    return (state.pos[:, 2] - z_ref).abs()


def _tilt(state: RewardState) -> torch.Tensor:
    return 1.0 - state.rot[:, 2, 2]  # 1 - cos(tilt): body z against world z


@pytest.fixture
def terms():
    """Register the two terms for one test only (the registry-wide contract test builds states without a vehicle)."""
    added = {"test_altitude_error": _altitude_error, "test_tilt": _tilt}
    for name, fn in added.items():
        REWARDS.register(name)(fn)
    yield
    for name in added:
        REWARDS._entries.pop(name)


def _env():
    cfg = copy.deepcopy(composed("env.start_spread=0.0"))
    cfg["reward"]["terms"] = {"alt": {"weight": 1.0, "func": "test_altitude_error", "params": {"z_ref": 1.0}},
                              "tilt": {"weight": 2.0, "func": "test_tilt"}}
    return build_env(cfg, num_envs=2)


def test_altitude_and_tilt_terms_read_the_vehicle(terms):
    env = _env()
    st = env.dyn.state
    st.pos[:, 2] = torch.tensor([1.3, 1.8])  # the case start is at z = 1.3
    roll = math.radians(30.0)
    st.quat[1] = torch.tensor([math.cos(roll / 2), math.sin(roll / 2), 0.0, 0.0])  # env 1 rolled 30°, yaw 0
    st.vel[:] = 0.0
    st.omega[:] = 0.0
    env._sdf_pos[:] = env.world.geometry.sdf(st.pos)
    _, reward, _, _ = env.step(env.dyn.hover_action(2))
    z = env.dyn.state.pos[:, 2]
    assert abs(float(z[0]) - 1.3) < 1e-3 and abs(float(z[1]) - 1.8) < 5e-3  # one 20 ms step from rest
    # |z - 1| + 2 (1 - cos roll): 0.3 and 0.8 + 2 (1 - cos 30°) = 1.068, within the step's motion
    expected = (z - 1.0).abs() + 2.0 * torch.tensor([0.0, 1.0 - math.cos(roll)])
    torch.testing.assert_close(reward, expected, atol=5e-3, rtol=0)


def test_vehicle_fields_and_views(terms):
    env = _env()
    env.dyn.state.vel[:] = torch.tensor([3.0, 0.0, 0.0])
    seen = {}

    def capture(state: RewardState) -> torch.Tensor:
        seen["state"] = state
        return torch.zeros_like(state.s)

    env.rewards.terms.append(("capture", capture, 1.0, {}))
    env.rewards.episode_sums["capture"] = torch.zeros(2)
    a = env.dyn.hover_action(2)
    env.step(a)
    s = seen["state"]
    torch.testing.assert_close(s.action, a)
    assert s.prev_action.shape == (2, 4) and s.case.tolist() == [0, 0]
    torch.testing.assert_close(s.time_s, torch.full((2,), 0.02))
    torch.testing.assert_close(s.obstacle_dist, env.world.geometry.sdf(s.pos))
    yaw = quat_from_yaw(torch.tensor([math.pi / 2]))  # the case-0 start faces +y: world +x is body -y
    torch.testing.assert_close(s.quat[:1], yaw, atol=1e-3, rtol=0)
    assert float(s.vel_body[0, 1]) < -2.9 and abs(float(s.vel_body[0, 0])) < 0.1
