"""The Gymnasium view follows Gymnasium 1.x: same-step autoreset with final_obs/final_info, per-env infos that
Gymnasium's own vector wrappers accept, seeding through ``super().reset``, and a library other than rsl-rl
(skrl) that trains on it."""

from __future__ import annotations

import numpy as np
import pytest
import torch
from gymnasium.vector import AutoresetMode
from gymnasium.wrappers.vector import DictInfoToList, RecordEpisodeStatistics

from pafl.env.gym_env import GymFlightEnv
from pafl.experiment import build_env
from tests.helpers import composed

N = 8


def _view(*overrides: str, n: int = N) -> GymFlightEnv:
    """A short-episode view (0.3 s: 15 steps), so that 1000 steps end many episodes of every kind."""
    return GymFlightEnv(build_env(composed("logger=none", "env.episode_time_s=0.3", *overrides), num_envs=n))


def test_same_step_autoreset_returns_the_true_last_observation():
    env = _view()
    assert env.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    obs, info = env.reset(seed=0)
    assert obs.shape == (N, 35) and obs.dtype == np.float32 and info == {}
    hover = np.tile(env.env.dyn.hover_action(1).cpu().numpy(), (N, 1))
    for t in range(1, 16):
        obs, rew, term, trunc, info = env.step(hover)
        if t < 15:
            assert not (term | trunc).any() and info == {}
    assert trunc.all() and not term.any()  # hover until the 0.3 s limit: every episode is cut, none ended
    assert info["_final_obs"].all() and info["_final_info"].all()
    last = np.stack(info["final_obs"])
    assert np.allclose(last[:, :3], env.env.terminal_pos.cpu().numpy())  # where the episode ended ...
    assert np.allclose(obs[:, 18:22], hover)  # ... while obs is the next episode's first (last action: hover)
    assert not np.allclose(last, obs)
    fi = info["final_info"]
    assert (fi["Episode/time_out"] == 1).all() and fi["_Episode/time_out"].all()
    assert "Curriculum/path_start_fraction" not in fi and "Env/nonfinite_resets" not in fi


def test_final_info_masks_only_the_envs_each_statistic_is_about():
    """A crash ends env 0 at once; the others go on: every key and mask of final_info is about env 0 only."""
    env = _view()
    env.reset(seed=0)
    a = np.tile(env.env.dyn.hover_action(1).cpu().numpy(), (N, 1))
    env.env.dyn.state.pos[0] = torch.tensor(env.env.world.bounds_min) - 1.0  # env 0 out of the flight volume
    _, _, term, trunc, info = env.step(a)
    assert term.tolist() == [True] + [False] * (N - 1) and not trunc.any()
    assert info["_final_obs"].tolist() == term.tolist() and info["final_obs"][1] is None
    fi = info["final_info"]
    assert fi["Episode/crash"][0] == 1 and fi["Episode/out_of_bounds"][0] == 1
    for key, mask in ((k, fi[k]) for k in fi if k.startswith("_")):
        assert mask.tolist() == term.tolist(), key
    assert "Episode/flight_time_s" not in fi  # no success


def test_dict_info_to_list_and_record_episode_statistics_run_1000_steps():
    env = DictInfoToList(RecordEpisodeStatistics(_view()))
    env.reset(seed=3)
    g = np.random.default_rng(0)
    ended, lengths = 0, []
    for _ in range(1000):
        obs, rew, term, trunc, infos = env.step(g.uniform(-1, 1, (N, 4)).astype(np.float32))
        assert isinstance(infos, list) and len(infos) == N and np.isfinite(obs).all()
        for i in np.flatnonzero(term | trunc):
            ended += 1
            assert "final_obs" in infos[i] and infos[i]["final_obs"].shape == (35,)
            assert "Episode/success" in infos[i]["final_info"]
            lengths.append(infos[i]["episode"]["l"])
    assert ended >= 1000 // 15 * N // 2 and max(lengths) <= 15


@pytest.mark.parametrize("seed", [3, np.int64(3), np.int32(3), np.uint8(3)])
def test_any_integer_like_seed_seeds_np_random_and_the_env(seed):
    a, b = _view(), _view()
    oa, _ = a.reset(seed=seed)
    ob, _ = b.reset(seed=3)
    assert np.array_equal(oa, ob) and a.np_random_seed == 3
    assert a.np_random.integers(1 << 30) == b.np_random.integers(1 << 30)
    other, _ = _view().reset(seed=4)
    assert not np.array_equal(other, oa)
    with pytest.raises(TypeError, match="integer"):
        a.reset(seed=3.5)


def test_skrl_ppo_trains_on_the_view(tmp_path):
    """skrl (a Gymnasium vector-env consumer, test-only dependency) runs its PPO for a few updates."""
    import torch
    from skrl.agents.torch.ppo import PPO, PPO_CFG
    from skrl.envs.wrappers.torch import wrap_env
    from skrl.memories.torch import RandomMemory
    from skrl.models.torch import DeterministicMixin, GaussianMixin, Model
    from skrl.trainers.torch import SequentialTrainer

    class Policy(GaussianMixin, Model):
        def __init__(self, observation_space, action_space, device):
            Model.__init__(self, observation_space=observation_space, action_space=action_space, device=device)
            GaussianMixin.__init__(self, clip_actions=True)
            self.net = torch.nn.Sequential(torch.nn.Linear(35, 32), torch.nn.ELU(), torch.nn.Linear(32, 4))
            self.log_std = torch.nn.Parameter(torch.full((4,), -0.7))

        def compute(self, inputs, role=""):
            return self.net(inputs["observations"]), {"log_std": self.log_std}

    class Value(DeterministicMixin, Model):
        def __init__(self, observation_space, action_space, device):
            Model.__init__(self, observation_space=observation_space, action_space=action_space, device=device)
            DeterministicMixin.__init__(self)
            self.net = torch.nn.Sequential(torch.nn.Linear(35, 32), torch.nn.ELU(), torch.nn.Linear(32, 1))

        def compute(self, inputs, role=""):
            return self.net(inputs["observations"]), {}

    torch.manual_seed(0)
    env = wrap_env(RecordEpisodeStatistics(_view(n=16)), wrapper="gymnasium")
    obs_space, act_space = env.observation_space, env.action_space
    models = {"policy": Policy(obs_space, act_space, env.device), "value": Value(obs_space, act_space, env.device)}
    before = [p.detach().clone() for p in models["policy"].parameters()]
    cfg = PPO_CFG(rollouts=16, learning_epochs=2, mini_batches=2)
    cfg.experiment.directory, cfg.experiment.write_interval, cfg.experiment.checkpoint_interval = str(tmp_path), 0, 0
    agent = PPO(models=models, memory=RandomMemory(memory_size=16, num_envs=env.num_envs, device=env.device),
                observation_space=obs_space, action_space=act_space, device=env.device, cfg=cfg)
    SequentialTrainer(env=env, agents=agent, cfg={"timesteps": 64, "headless": True, "disable_progressbar": True,
                                                  "close_environment_at_exit": False}).train()  # 4 updates
    env.close()
    assert agent._rollout == 64
    after = list(models["policy"].parameters())
    assert any(not torch.equal(a, b) for a, b in zip(before, after))
    assert all(torch.isfinite(p).all() for p in after)
