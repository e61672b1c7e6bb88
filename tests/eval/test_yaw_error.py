"""The evaluation's camera-alignment figure: |yaw − θ_dir| (r_pa's angle), wrapped, in degrees."""

from __future__ import annotations

import copy
import math

import pytest
import torch

from pafl.eval.flights import _yaw_error_deg, evaluation_env, fly_case
from pafl.math3d import quat_from_yaw
from tests.helpers import composed


@pytest.mark.parametrize("offset_deg", [30.0, -150.0, 179.0])
def test_yaw_error_is_the_wrapped_angle_to_gamma(offset_deg):
    env = evaluation_env(copy.deepcopy(composed()), 0, 2)
    st = env.dyn.state
    d = env.path.point_at(env.gamma_s) - st.pos
    theta = torch.atan2(d[:, 1], d[:, 0])
    st.quat[:] = quat_from_yaw(theta + math.radians(offset_deg) + 2 * math.pi)  # a full turn more: same heading
    assert _yaw_error_deg(env).tolist() == pytest.approx([abs(offset_deg)] * 2, abs=1e-3)


def test_every_flight_carries_its_median_yaw_error():
    env = evaluation_env(copy.deepcopy(composed()), 0, 3)
    flights = fly_case(env, lambda obs: env.dyn.hover_action(env.num_envs))  # hovers facing the start yaw
    assert all(f.yaw_error_deg is not None and 0.0 <= f.yaw_error_deg <= 180.0 for f in flights)
