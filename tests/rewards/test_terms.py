"""Reward terms (hand-computed values) and the composer (weights, ablation, errors, episode sums)."""

from __future__ import annotations

import dataclasses
import math

import pytest
import torch

from pafl.registry import REWARDS, RegistryError
from pafl.rewards import RewardComposer, RewardState
from pafl.rewards import terms as T

N = 3


def _state(**kw) -> RewardState:
    """A RewardState of N envs: zeros unless given (omega, pos, vel ``(N, 3)``, actions ``(N, 4)``, level attitude,
    dt 0.02), so that every registered term, the plugins' vehicle terms included, can read it."""
    vals = {}
    for f in dataclasses.fields(RewardState):
        if f.name == "dt":
            vals[f.name] = kw.pop("dt", 0.02)
        elif f.name == "path_length":
            vals[f.name] = kw.pop("path_length", 10.0)
        elif f.name in ("omega", "pos", "vel"):
            vals[f.name] = torch.as_tensor(kw.pop(f.name, torch.zeros(N, 3)), dtype=torch.float32)
        elif f.name in ("action", "prev_action"):
            vals[f.name] = torch.as_tensor(kw.pop(f.name, torch.zeros(N, 4)), dtype=torch.float32)
        elif f.name == "quat":  # level, yaw 0
            vals[f.name] = torch.as_tensor(kw.pop("quat", torch.tensor([[1.0, 0.0, 0.0, 0.0]] * N)))
        else:
            vals[f.name] = torch.as_tensor(kw.pop(f.name, torch.zeros(N)), dtype=torch.float32)
    assert not kw, f"unknown RewardState fields {kw}"
    return RewardState(**vals)


def test_progress_and_reached_distance():
    st = _state(progress=[0.2, -0.1, 0.0], s=[1.0, 5.0, 13.5], path_dist=[0.0, 0.5, 1.5])
    torch.testing.assert_close(T.progress(st), torch.tensor([0.2, -0.1, 0.0]))
    torch.testing.assert_close(T.reached_distance(st), torch.tensor([1.0, 5.0, 13.5]))
    # fading beyond dmax = 0.5 m from the path: exp(0.5 - d)
    torch.testing.assert_close(T.progress(st, dmax=0.5), torch.tensor([0.2, -0.1, 0.0]))
    torch.testing.assert_close(T.reached_distance(st, dmax=0.5), torch.tensor([1.0, 5.0, 13.5 * math.exp(-1.0)]))
    st2 = _state(progress=[0.3, 0.3, 0.3], path_dist=[0.4, 0.7, 2.5])
    torch.testing.assert_close(T.progress(st2, dmax=0.5),
                               torch.tensor([0.3, 0.3 * math.exp(-0.2), 0.3 * math.exp(-2.0)]))


def test_waypoint_obstacle_success():
    st = _state(waypoint=[0.0, math.exp(-0.5), 1.0], collided=[0.0, 1.0, 0.0], success=[0.0, 0.0, 1.0])
    torch.testing.assert_close(T.waypoint(st), torch.tensor([0.0, math.exp(-0.5), 1.0]))
    torch.testing.assert_close(T.obstacle(st), torch.tensor([0.0, 10.0, 0.0]))  # default penalty
    torch.testing.assert_close(T.obstacle(st, penalty=4.0), torch.tensor([0.0, 4.0, 0.0]))
    torch.testing.assert_close(T.success(st), torch.tensor([0.0, 0.0, 1.0]))


def test_body_rate_norm():
    st = _state(omega=[[3.0, 4.0, 0.0], [0.0, 0.0, -2.0], [1.0, 2.0, 2.0]])
    torch.testing.assert_close(T.body_rate(st), torch.tensor([5.0, 2.0, 3.0]))


def test_action_rate_is_the_squared_step_of_the_command():
    st = _state(action=[[1.0, 0.5, 0.0, -1.0], [0.2, 0.2, 0.2, 0.2], [0.0, 0.0, 0.0, 1.0]],
                prev_action=[[1.0, -0.5, 0.0, 1.0], [0.2, 0.2, 0.2, 0.2], [0.0, 0.0, 0.0, -1.0]])
    torch.testing.assert_close(T.action_rate(st), torch.tensor([1.0 + 4.0, 0.0, 4.0]))


def test_perception_aware_wraps_across_pi():
    st = _state(yaw=[0.5, 3.1, -3.0], dir_yaw=[0.5, -3.1, 1.0])
    # aligned: 1; 3.1 vs -3.1 differ by 2 pi - 6.2 = 0.0832 rad, not 6.2; -3 vs 1: |-4 + 2 pi| = 2.2832
    expect = torch.tensor([1.0, math.exp(-(2 * math.pi - 6.2)), math.exp(-(2 * math.pi - 4.0))])
    torch.testing.assert_close(T.perception_aware(st), expect, atol=1e-5, rtol=0)
    opposite = _state(yaw=[0.0, math.pi / 2, -math.pi / 2], dir_yaw=[math.pi, -math.pi / 2, math.pi / 2])
    torch.testing.assert_close(T.perception_aware(opposite), torch.full((N,), math.exp(-math.pi)),
                               atol=1e-5, rtol=0)
    # the penalty form: aligned costs nothing, opposite costs 1 - e^-pi; the yaw gradient is the paper's
    torch.testing.assert_close(T.perception_aware(st, baseline=1.0), expect - 1.0, atol=1e-5, rtol=0)
    assert float(T.perception_aware(opposite, baseline=1.0).max()) == pytest.approx(math.exp(-math.pi) - 1.0, abs=1e-5)


def test_every_registered_term_returns_one_value_per_env():
    st = _state(progress=[0.1, 0.2, 0.3], s=[1.0, 2.0, 3.0], omega=torch.ones(N, 3))
    for name in REWARDS.names():
        out = REWARDS.get(name)(st)
        assert out.shape == (N,) and torch.isfinite(out).all(), name


# ---------------------------------------------------------------------- composer
def test_composer_applies_weights_and_params():
    comp = RewardComposer({"progress": {"weight": 5.0}, "obstacle": {"weight": -0.5, "params": {"penalty": 10.0}},
                           "body_rate": {"weight": -0.02}}, N, "cpu")
    st = _state(progress=[0.2, 0.0, 0.1], collided=[0.0, 1.0, 0.0], omega=[[0, 0, 0], [3.0, 4.0, 0], [0, 0, 1.0]])
    torch.testing.assert_close(comp(st), torch.tensor([1.0, -5.0 - 0.1, 0.5 - 0.02]))
    assert comp.names == ["progress", "obstacle", "body_rate"]


def test_composer_func_key_reuses_a_term_under_another_name():
    comp = RewardComposer({"crash_big": {"func": "obstacle", "weight": 1.0, "params": {"penalty": 100.0}},
                           "crash_small": {"func": "obstacle", "weight": 1.0, "params": {"penalty": 1.0}}}, N, "cpu")
    torch.testing.assert_close(comp(_state(collided=[1.0, 0.0, 1.0])), torch.tensor([101.0, 0.0, 101.0]))


def test_weight_zero_term_is_skipped():
    comp = RewardComposer({"progress": {"weight": 1.0}, "perception_aware": {"weight": 0.0}}, N, "cpu")
    assert comp.names == ["progress"] and "perception_aware" not in comp.episode_sums
    st = _state(progress=[1.0, 2.0, 3.0], yaw=[0.0, 0.0, 0.0])
    torch.testing.assert_close(comp(st), torch.tensor([1.0, 2.0, 3.0]))


def test_unknown_term_name_raises_naming_it():
    with pytest.raises(RegistryError) as e:
        RewardComposer({"progres": {"weight": 1.0}}, N, "cpu")
    assert "'progres'" in str(e.value) and "progress" in str(e.value)  # and the registered names


def test_misspelt_param_raises_naming_it():
    with pytest.raises(RegistryError) as e:
        RewardComposer({"obstacle": {"weight": -0.5, "params": {"penalti": 10.0}}}, N, "cpu")
    assert "'penalti'" in str(e.value) and "penalty" in str(e.value) and "state" not in str(e.value)
    # checked even for an ablated (weight 0) term
    with pytest.raises(RegistryError, match="penalti"):
        RewardComposer({"obstacle": {"weight": 0.0, "params": {"penalti": 10.0}}}, N, "cpu")


def test_bad_term_spec_keys():
    with pytest.raises(RegistryError, match="missing 'weight'"):
        RewardComposer({"progress": {"params": {}}}, N, "cpu")
    with pytest.raises(RegistryError, match="'wieght'"):
        RewardComposer({"progress": {"weight": 1.0, "wieght": 2.0}}, N, "cpu")


def test_episode_sums_accumulate_and_pop():
    comp = RewardComposer({"progress": {"weight": 2.0}, "success": {"weight": 30.0}}, N, "cpu")
    comp(_state(progress=[0.1, 0.2, 0.3]))
    comp(_state(progress=[0.1, 0.2, 0.3], success=[0.0, 1.0, 0.0]))
    out = comp.pop_episode_sums(torch.tensor([1, 2]))
    assert set(out) == {"Episode_Reward/progress", "Episode_Reward/success"}
    torch.testing.assert_close(out["Episode_Reward/progress"], torch.tensor([0.8, 1.2]))
    torch.testing.assert_close(out["Episode_Reward/success"], torch.tensor([30.0, 0.0]))
    # popped envs start again from zero; env 0 keeps its sum
    torch.testing.assert_close(comp.episode_sums["progress"], torch.tensor([0.4, 0.0, 0.0]))
    comp(_state(progress=[1.0, 1.0, 1.0]))
    torch.testing.assert_close(comp.pop_episode_sums(torch.arange(N))["Episode_Reward/progress"],
                               torch.tensor([2.4, 2.0, 2.0]))


def test_param_named_state_is_rejected_at_construction():
    with pytest.raises(RegistryError, match="state"):
        RewardComposer({"progress": {"weight": 1.0, "params": {"state": 0.0}}}, N, "cpu")


def test_reached_distance_normalized_by_path_length():
    st = _state(s=[0.0, 5.0, 10.0], path_length=10.0)
    torch.testing.assert_close(REWARDS.get("reached_distance")(st, normalized=True), torch.tensor([0.0, 0.5, 1.0]))
    torch.testing.assert_close(REWARDS.get("reached_distance")(st), torch.tensor([0.0, 5.0, 10.0]))


def test_speed_scaling_fades_progress_outside_the_speed_band():
    # FlightBench's s_vmax * s_vmin: 10^(vmax - |v|) above vmax, 10^(|v| - vmin) below vmin, 1 between
    vel = [[3.0, 4.0, 0.0], [0.0, 0.0, 12.0], [0.5, 0.0, 0.0]]  # |v| = 5, 12, 0.5 m/s
    st = _state(progress=[0.2, 0.2, 0.2], s=[4.0, 4.0, 4.0], vel=vel)
    torch.testing.assert_close(T.progress(st, vmax=10.0, vmin=1.0), torch.tensor([0.2, 0.2 * 0.01, 0.2 / 10 ** 0.5]))
    torch.testing.assert_close(T.reached_distance(st, vmax=10.0), torch.tensor([4.0, 0.04, 4.0]))
    torch.testing.assert_close(T.progress(st), torch.tensor([0.2, 0.2, 0.2]))  # off by default
    # it multiplies the path fading: 1.5 m from the path at dmax 0.5, 11 m/s at vmax 10
    st2 = _state(progress=[0.3, 0.0, 0.0], path_dist=[1.5, 0.0, 0.0], vel=[[11.0, 0.0, 0.0], [0, 0, 0], [0, 0, 0]])
    assert T.progress(st2, dmax=0.5, vmax=10.0)[0].item() == pytest.approx(0.3 * math.exp(-1.0) * 0.1, rel=1e-5)


def test_time_term_is_the_step_length_so_its_weight_is_a_cost_per_second():
    st = _state(dt=0.02)
    torch.testing.assert_close(T.elapsed(st), torch.full((N,), 0.02))
    comp = RewardComposer({"time": {"weight": -1.5}}, N, "cpu")
    torch.testing.assert_close(sum(comp(st) for _ in range(50)), torch.full((N,), -1.5))  # one second of flight
