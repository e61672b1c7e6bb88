"""A Gymnasium :class:`~gymnasium.vector.VectorEnv` view of a :class:`FlightEnv`, for other RL libraries.

Same env, same batch: observations are the teacher group as float32 numpy ``(num_envs, 35)``,
actions ``(num_envs, 4)`` in [-1, 1]. Gymnasium's terminated/truncated split comes from the env's
``time_outs``; finished envs reset inside ``step`` (autoreset mode SAME_STEP: the returned
observation of a finished env is the first of its next episode).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import torch
from gymnasium.vector import AutoresetMode, VectorEnv

from pafl.env.flight_env import OBS_GROUP, FlightEnv


class GymFlightEnv(VectorEnv):
    """Wrap ``env``; ``reset(seed=...)`` reseeds the env's generator."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, env: FlightEnv):
        self.env = env
        self.num_envs = env.num_envs
        obs_dim = env.num_obs
        self.single_observation_space = gym.spaces.Box(-np.inf, np.inf, (obs_dim,), np.float32)
        self.single_action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        if seed is not None:
            self.env.generator.manual_seed(seed)
        obs, _ = self.env.reset()
        return obs[OBS_GROUP].cpu().numpy(), {}

    def step(self, actions):
        a = torch.as_tensor(np.asarray(actions), dtype=torch.float32, device=self.env.device)
        obs, rew, done, extras = self.env.step(a)
        truncated = extras["time_outs"].bool()
        terminated = done.bool() & ~truncated
        info = self._episode_info(done.bool(), extras.get("episode", {}))
        return (obs[OBS_GROUP].cpu().numpy(), rew.cpu().numpy(), terminated.cpu().numpy(),
                truncated.cpu().numpy(), info)

    def _episode_info(self, done: torch.Tensor, episode: dict[str, torch.Tensor]) -> dict[str, np.ndarray]:
        """Per-finished-episode stats as Gymnasium vector infos: ``info[k]`` ``(num_envs,)`` with the
        mask ``info["_" + k]`` marking the envs whose episode just ended."""
        ids = done.nonzero().squeeze(-1).cpu().numpy()
        info: dict[str, np.ndarray] = {}
        for key, v in episode.items():
            v = v.detach().cpu().numpy().reshape(-1)
            if len(v) != len(ids):  # scalars (curriculum, counters) and subsets (flight time) stay as they are
                info[key] = v
                continue
            full = np.zeros(self.num_envs, dtype=np.float32)
            mask = np.zeros(self.num_envs, dtype=bool)
            full[ids], mask[ids] = v, True
            info[key], info["_" + key] = full, mask
        return info
