"""Transfer perturbations: delay lines, config parsing, model mismatch, state noise on observations,
and their hook into evaluation (evaluation_env, fly_case)."""

from __future__ import annotations

import copy
import dataclasses

import pytest
import torch
import yaml

from pafl.env.flight_env import OBS_GROUP
from pafl.eval.flights import evaluation_env, fly_case
from pafl.math3d import quat_to_matrix
from pafl.transfer import DelayLine, Perturbations, TransferConfig, perturbations_for
from tests.helpers import CONFIGS, composed, quad_params


def _yaml(name: str) -> dict:
    return yaml.safe_load((CONFIGS / "transfer" / f"{name}.yaml").read_text())


def test_delay_line_returns_what_was_pushed_steps_ago():
    fill = torch.zeros(2, 1)
    line = DelayLine(2, fill)
    outs = [float(line(torch.full((2, 1), float(k)))[0, 0]) for k in range(1, 6)]
    assert outs == [0.0, 0.0, 1.0, 2.0, 3.0]
    line.refill(torch.tensor([1]), torch.full((1, 1), -1.0))
    out = line(torch.full((2, 1), 9.0))
    assert out[:, 0].tolist() == [4.0, -1.0]
    same = torch.ones(2, 1)
    assert DelayLine(0, fill)(same) is same


def test_config_files_parse_and_none_is_inactive():
    none = TransferConfig.from_dict(_yaml("none"))
    assert none == TransferConfig() and not none.active
    assert TransferConfig.from_dict(None) == none  # runs saved before the section existed
    hitl = TransferConfig.from_dict(_yaml("hitl"))
    assert (hitl.action_delay_s, hitl.mass_scale, hitl.obs_delay_s) == (0.02, 1.1, 0.0) and hitl.active
    assert TransferConfig.from_dict(_yaml("stress")).state_noise["pos"] > 0
    assert set(composed()["transfer"]) == set(_yaml("none"))


@pytest.mark.parametrize("bad, match", [
    ({"action_delay": 0.02}, r"unknown key\(s\) \['action_delay'\]"),
    ({"state_noise": {"position": 0.1}}, r"state_noise: unknown key\(s\) \['position'\]"),
    ({"mass_scale": 0.0}, "mass_scale"),
    ({"obs_delay_s": -0.02}, "obs_delay_s"),
])
def test_bad_config_is_rejected(bad, match):
    with pytest.raises(ValueError, match=match):
        TransferConfig.from_dict(bad)


def test_delay_must_be_a_whole_number_of_control_steps():
    cfg = TransferConfig(action_delay_s=0.01)
    with pytest.raises(ValueError, match=r"action_delay_s=0.01 s is not a multiple of the control period 0.02"):
        Perturbations(cfg, 2, 0.02, torch.zeros(2, 4), torch.Generator())
    assert cfg.steps(0.04, 0.02, "x") == 2


def test_flown_quad_scales_mass_and_thrust():
    q = quad_params()
    flown = TransferConfig(mass_scale=1.1, thrust_scale=0.9).flown_quad(q)
    assert flown.mass == pytest.approx(1.1 * q.mass) and flown.thrust_max == pytest.approx(0.9 * q.thrust_max)
    assert dataclasses.replace(flown, mass=q.mass, thrust_max=q.thrust_max) == q  # nothing else changes


def test_action_and_observation_delay_and_refill_on_done():
    hover = torch.full((2, 4), -0.4)
    p = Perturbations(TransferConfig(action_delay_s=0.02, obs_delay_s=0.04), 2, 0.02, hover, torch.Generator())
    first = p.reset(torch.zeros(2, 35))
    assert (first == 0).all()
    assert torch.equal(p.act(torch.ones(2, 4)), hover)  # one step late: hover first
    assert torch.equal(p.act(2 * torch.ones(2, 4)), torch.ones(2, 4))
    seen = [p.observe(torch.full((2, 35), float(k)), torch.zeros(2, dtype=torch.bool))[0, 0] for k in (1, 2, 3)]
    assert [float(s) for s in seen] == [0.0, 0.0, 1.0]  # two steps late
    done = torch.tensor([False, True])
    out = p.observe(torch.full((2, 35), 4.0), done)
    assert out[:, 0].tolist() == [2.0, 4.0]  # env 1 was reset: it sees its new episode at once
    assert torch.equal(p.act(5 * torch.ones(2, 4))[1], hover[1])  # and its action line starts over


@pytest.fixture(scope="module")
def env():
    return evaluation_env(copy.deepcopy(composed()), 0, 4)


def test_state_noise_acts_like_a_wrong_state(env):
    env.reset()
    obs = env.get_observations()[OBS_GROUP]
    g = torch.Generator().manual_seed(0)
    zero = Perturbations(TransferConfig(), 4, env.dt, env.dyn.hover_action(4), g)
    assert zero.noise(obs) is obs
    noisy = Perturbations(TransferConfig(state_noise={"pos": 0.3, "vel": 0.0, "att": 0.0, "omega": 0.0}),
                          4, env.dt, env.dyn.hover_action(4), g).noise(obs)
    shift = noisy[:, 0:3] - obs[:, 0:3]
    assert shift.abs().max() > 0.01
    env.dyn.state.pos += shift  # the observation of a vehicle that really is there (s, gamma unchanged)
    torch.testing.assert_close(env._teacher_obs(), noisy, atol=1e-5, rtol=0)
    env.dyn.state.pos -= shift
    att = Perturbations(TransferConfig(state_noise={"pos": 0.0, "vel": 0.0, "att": 0.1, "omega": 0.0}),
                        4, env.dt, env.dyn.hover_action(4), g).noise(obs)
    rot = att[:, 6:15].reshape(4, 3, 3)
    torch.testing.assert_close(rot @ rot.transpose(-1, -2), torch.eye(3).expand(4, 3, 3), atol=1e-5, rtol=0)
    angle = torch.acos(((rot * quat_to_matrix(env.dyn.state.quat)).sum((-1, -2)) - 1) / 2)
    assert 0.0 < float(angle.mean()) < 0.5
    torch.testing.assert_close(att[:, 15:], obs[:, 15:])


def test_evaluation_env_flies_the_mismatched_vehicle():
    cfg = copy.deepcopy(composed())
    cfg["transfer"] = _yaml("hitl")
    env = evaluation_env(cfg, 0, 2)
    assert env.dyn.quad.mass == pytest.approx(1.1 * cfg["quad"]["mass"])
    assert perturbations_for(cfg["transfer"], env, seed=0) is not None
    assert perturbations_for(_yaml("none"), env, seed=0) is None
    cfg["transfer"] = {"mass_scale": 1.1}  # mismatch only: nothing to do per step
    assert perturbations_for(cfg["transfer"], env, seed=0) is None


def test_fly_case_applies_the_action_delay(env):
    seen_vz = []

    def full_thrust(obs):
        seen_vz.append(float(obs[OBS_GROUP][0, 5]))  # v_z the policy sees
        a = torch.zeros(4, 4)
        a[:, 0] = 1.0
        return a

    delayed = Perturbations(TransferConfig(action_delay_s=0.04), 4, env.dt, env.dyn.hover_action(4),
                            torch.Generator())
    fly_case(env, full_thrust, transfer=delayed)
    assert abs(seen_vz[1]) < 1e-3 and abs(seen_vz[2]) < 1e-3 and seen_vz[3] > 0.1  # hover for two steps
    seen_vz.clear()
    fly_case(env, full_thrust)
    assert seen_vz[1] > 0.1


def test_eval_presets_replace_whole_sections():
    from pafl.cli.evaluate import apply_presets

    cfg = {"dynamics": {"name": "analytic", "dt": 0.02, "substeps": 4}, "transfer": {"mass_scale": 1.0}}
    apply_presets(cfg, ["dynamics=pybullet", "transfer=hitl", "guard=recovery"])
    assert cfg["dynamics"]["name"] == "pybullet" and "bodies_per_client" in cfg["dynamics"]
    assert cfg["transfer"] == _yaml("hitl") and cfg["guard"]["name"] == "recovery"
    with pytest.raises(ValueError, match="write group=option"):
        apply_presets(cfg, ["dynamics"])
    with pytest.raises(FileNotFoundError, match="options of 'transfer': .*hitl.*none"):
        apply_presets(cfg, ["transfer=hilt"])
    with pytest.raises(ValueError, match="global-package"):
        apply_presets(cfg, ["world=office"])
