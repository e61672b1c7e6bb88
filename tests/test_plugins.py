"""The example plugin (plugins/pafl-example-plugin), installed: its terms through the ``pafl.plugins`` entry point,
its config group option ``reward=altitude_hold`` and experiment ``experiment=altitude_hold`` through the
``pafl.configs`` entry point, composed and flown."""

from __future__ import annotations

import copy
import math

import torch

from pafl.experiment import build_env, validate
from pafl.registry import REWARDS
from tests.helpers import composed


def test_the_plugin_reward_option_adds_its_terms_to_the_papers():
    terms = composed("reward=altitude_hold")["reward"]["terms"]
    assert terms["altitude"] == {"weight": -0.1, "func": "altitude_error", "params": {"z_ref": 1.3}}
    assert terms["tilt"] == {"weight": -0.05}
    paper = composed()["reward"]["terms"]
    assert {k: v for k, v in terms.items() if k not in ("altitude", "tilt")} == paper  # reward/pa, unchanged
    assert {"altitude_error", "tilt", "yaw_rate"} <= set(REWARDS.names())


def test_the_plugin_experiment_composes_and_builds():
    cfg = composed("experiment=altitude_hold")
    assert cfg["run_name"] == "altitude_hold" and cfg["world"]["file"] == "columns"
    assert cfg["reward"]["terms"] == composed("reward=altitude_hold")["reward"]["terms"]
    validate(cfg)


def test_the_plugin_terms_are_summed_per_episode():
    """An episode that ends on its first step, 0.5 m above z_ref and rolled 30°: Episode_Reward/altitude is
    -0.1 * 0.5 and Episode_Reward/tilt -0.05 * (1 - cos 30°), within one 20 ms step's motion."""
    cfg = copy.deepcopy(composed("experiment=altitude_hold"))
    env = build_env(cfg, num_envs=2)
    st = env.dyn.state
    st.pos[:] = torch.tensor([env.world.bounds_max[0] + 1.0, 0.0, 1.8])  # out of the flight volume: done at once
    roll = math.radians(30.0)
    st.quat[:] = torch.tensor([math.cos(roll / 2), math.sin(roll / 2), 0.0, 0.0])
    st.vel[:] = 0.0
    st.omega[:] = 0.0
    _, _, done, extras = env.step(env.dyn.hover_action(2))
    assert done.all()
    ep = extras["episode"]
    torch.testing.assert_close(ep["Episode_Reward/altitude"], torch.full((2,), -0.05), atol=2e-3, rtol=0)
    torch.testing.assert_close(ep["Episode_Reward/tilt"], torch.full((2,), -0.05 * (1 - math.cos(roll))),
                               atol=2e-3, rtol=0)


def test_the_plugin_layout_family_draws_a_bank():
    """A family added by a plugin: its world option composes and its bank draws layouts with clear paths."""
    from pafl.experiment import build_world

    cfg = copy.deepcopy(composed("world=drawn_slalom", "world.splits.train=[0,2]"))
    bank = build_world(cfg)
    assert bank.family == "slalom" and bank.count == 2 and len(bank.cases) == 2
    for c, path in enumerate(bank.case_paths):
        v = path.vertices
        lay = torch.full((len(v) - 1,), bank.case_layout[c])
        assert bank.geometry.segment_clear(v[:-1], v[1:], 0.45, layout=lay).all()
