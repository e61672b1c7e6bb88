"""env.action_repeat_prob: training-time delay randomisation (the previous applied action, per env and step)."""

from __future__ import annotations

import copy

import pytest
import torch

from pafl.env import EnvConfig
from pafl.env.flight_env import OBS_GROUP
from pafl.experiment import build_env
from tests.helpers import composed

N, STEPS = 6, 25


def _env(prob: float | None, seed: int = 0):
    cfg = copy.deepcopy(composed())
    if prob is not None:
        cfg["env"]["action_repeat_prob"] = prob
    else:
        cfg["env"].pop("action_repeat_prob", None)  # a run saved before the key existed
    return build_env(cfg, num_envs=N, seed=seed)


def _actions(seed: int = 1) -> torch.Tensor:
    """``(STEPS, N, 4)`` actions around hover, the same for every env built here."""
    g = torch.Generator().manual_seed(seed)
    a = 0.3 * (2 * torch.rand(STEPS, N, 4, generator=g) - 1)
    a[..., 0] += -0.4
    return a


def _fly(env, actions) -> tuple[list[torch.Tensor], list[torch.Tensor]]:
    """Applied actions (``last_action`` after each step) and positions."""
    env.reset()
    applied, pos = [], []
    for a in actions:
        env.step(a)
        applied.append(env.last_action.clone())
        pos.append(env.dyn.state.pos.clone())
    return applied, pos


def test_default_and_zero_change_nothing():
    assert composed()["env"]["action_repeat_prob"] == 0.0 and EnvConfig().action_repeat_prob == 0.0
    acts = _actions()
    old, zero = _env(None), _env(0.0)
    applied_old, pos_old = _fly(old, acts)
    applied_zero, pos_zero = _fly(zero, acts)
    for k in range(STEPS):
        assert torch.equal(applied_old[k], acts[k].clamp(-1, 1))  # every new action is applied
        assert torch.equal(applied_zero[k], applied_old[k]) and torch.equal(pos_zero[k], pos_old[k])
    # and prob 0 draws nothing from the env's generator (starts and curriculum draws stay as they were)
    zero.reset()
    state = zero.generator.get_state()
    zero.step(acts[0])
    assert torch.equal(state, zero.generator.get_state())
    half = _env(0.5)
    half.reset()
    state = half.generator.get_state()
    half.step(acts[0])
    assert not torch.equal(state, half.generator.get_state())


def test_prob_one_applies_the_previous_applied_action():
    acts = _actions()
    env = _env(1.0)
    env.reset()
    hover = env.dyn.hover_action(N)
    env.step(acts[0])
    assert torch.equal(env.last_action, hover)  # after a reset the previous applied action is hover
    env.cfg.action_repeat_prob = 0.0
    env.step(acts[1])  # this one is applied...
    env.cfg.action_repeat_prob = 1.0
    before = env.dyn.state.clone()
    env.step(acts[2])  # ...and applied again instead of acts[2]
    assert torch.equal(env.last_action, acts[1])
    assert torch.equal(env.get_observations()[OBS_GROUP][:, 18:22], acts[1])  # the policy sees what was applied
    # the vehicle flew acts[1]: the same step from the same state with acts[1] given directly
    ref = _env(0.0)
    ref.reset()
    for name, t in before.tensors().items():
        getattr(ref.dyn.state, name).copy_(t)
    ref.dyn.step(*ref.dyn.action_to_ctbr(acts[1]))
    torch.testing.assert_close(ref.dyn.state.pos, env.dyn.state.pos, rtol=0, atol=0)


def test_half_repeats_each_env_on_its_own_and_is_seeded():
    acts = _actions()
    applied, _ = _fly(_env(0.5, seed=3), acts)
    repeated = torch.zeros(STEPS - 1, N, dtype=torch.bool)
    for k in range(1, STEPS):
        is_new = (applied[k] == acts[k].clamp(-1, 1)).all(-1)
        is_old = (applied[k] == applied[k - 1]).all(-1)
        assert (is_new | is_old).all()  # either the new action or the previous applied one
        repeated[k - 1] = is_old & ~is_new
    frac = float(repeated.float().mean())
    assert 0.3 < frac < 0.7 and repeated.any(0).all() and (~repeated).any(0).all()  # every env both ways
    assert not (repeated == repeated[:, :1]).all()  # envs draw independently
    again, _ = _fly(_env(0.5, seed=3), acts)
    assert all(torch.equal(a, b) for a, b in zip(applied, again))  # same seed: same repeats
    other, _ = _fly(_env(0.5, seed=4), acts)
    assert not all(torch.equal(a, b) for a, b in zip(applied, other))


def test_bad_probability_is_rejected():
    with pytest.raises(ValueError, match=r"env.action_repeat_prob=1.5.*\[0, 1\]"):  # the validation pass names the key
        _env(1.5)
