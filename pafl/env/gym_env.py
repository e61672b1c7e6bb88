"""A Gymnasium 1.x :class:`~gymnasium.vector.VectorEnv` view of a :class:`FlightEnv`, for other RL libraries.

Same env, same batch: observations are the teacher group as float32 NumPy ``(num_envs, 35)``, actions
``(num_envs, 4)`` in [-1, 1]; rewards float32 ``(num_envs,)``. Gymnasium's split of an episode's end:
``truncated`` is the env's ``time_outs`` (a time-out, or a non-finite state that was repaired: bootstrap
there), ``terminated`` every other end (success, crash, missed waypoint: do not bootstrap).

Autoreset mode ``SAME_STEP`` (``metadata["autoreset_mode"]``), as Gymnasium 1.x defines it: an env whose
episode ends in ``step`` is reset inside that same call, so the returned observation of that env is the first
of its next episode; its last observation is ``info["final_obs"][i]`` (an object array, ``None`` for envs that
go on; mask ``info["_final_obs"]``) and its episode's statistics are ``info["final_info"]``, a dict of
``(num_envs,)`` arrays each with its mask ``"_" + key`` (mask ``info["_final_info"]``). That is what
:class:`gymnasium.wrappers.vector.DictInfoToList` and :class:`~gymnasium.wrappers.vector.RecordEpisodeStatistics`
expect, and what a learner needs to bootstrap the value of a truncated episode from its true last state.
Same-step rather than next-step: the underlying env resets inside its own step (rsl-rl's contract), and
next-step autoreset would spend one dead step per episode end in every env of the batch.

Scalars that belong to the whole batch, not to one env (``Curriculum/*``, ``Env/nonfinite_resets``) are kept
out of the per-env infos: :attr:`GymFlightEnv.batch_stats` holds their latest values.
"""

from __future__ import annotations

import operator
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from gymnasium.vector import AutoresetMode, VectorEnv

from pafl.env.flight_env import OBS_GROUP, FlightEnv

BATCH_KEYS = ("Curriculum/", "Env/")  # prefixes of scalars over the whole batch


class GymFlightEnv(VectorEnv):
    """Wrap ``env`` (it is shared, not copied: the view and the env step the same vehicles).

    ``reset(seed=s)`` seeds :attr:`np_random` (Gymnasium's, through ``super().reset``) and the env's own
    ``torch.Generator`` (starts, curriculum draws, action repeats) with the same integer; any integer-like
    seed (``3``, ``np.int64(3)``) is taken.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(self, env: FlightEnv):
        self.env = env
        self.num_envs = env.num_envs
        self.single_observation_space = gym.spaces.Box(-np.inf, np.inf, (env.num_obs,), np.float32)
        self.single_action_space = gym.spaces.Box(-1.0, 1.0, (4,), np.float32)
        self.observation_space = gym.vector.utils.batch_space(self.single_observation_space, self.num_envs)
        self.action_space = gym.vector.utils.batch_space(self.single_action_space, self.num_envs)
        self.batch_stats: dict[str, float] = {}
        env.keep_final_obs = True  # FlightEnv then puts the last observation of each ended env in its extras

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """Reset every env; returns ``(obs (num_envs, 35), {})``."""
        if options:
            raise ValueError(f"GymFlightEnv.reset: no options are supported (got {sorted(options)})")
        if seed is not None:
            try:
                seed = operator.index(seed)
            except TypeError:
                raise TypeError(f"GymFlightEnv.reset: seed must be an integer, got {seed!r}") from None
        super().reset(seed=seed)  # Gymnasium's np_random
        if seed is not None:
            self.env.generator.manual_seed(seed)
        obs, _ = self.env.reset()
        return self._obs(obs), {}

    def step(self, actions):
        """One control step of every env; returns ``(obs, reward, terminated, truncated, info)``."""
        a = torch.as_tensor(np.asarray(actions, dtype=np.float32), device=self.env.device)
        from_start, slot = self.env.from_case_start.clone(), self.env.slot.clone()  # this episode's, before resets
        obs, rew, done, extras = self.env.step(a)
        done = done.bool()
        truncated = extras["time_outs"].bool() & done
        terminated = done & ~truncated
        info: dict[str, Any] = {}
        if done.any():
            d = done.cpu().numpy()
            final_obs = np.full(self.num_envs, None, dtype=object)
            last = extras["final_obs"].detach().cpu().numpy().astype(np.float32)
            for i, row in zip(np.flatnonzero(d), last):
                final_obs[i] = row
            info = {"final_obs": final_obs, "_final_obs": d,
                    "final_info": self._final_info(done, from_start, slot, extras.get("episode", {})),
                    "_final_info": d}
        return (self._obs(obs), rew.detach().cpu().numpy().astype(np.float32), terminated.cpu().numpy(),
                truncated.cpu().numpy(), info)

    def _obs(self, obs) -> np.ndarray:
        return obs[OBS_GROUP].detach().cpu().numpy().astype(np.float32)

    def _final_info(self, done: torch.Tensor, from_start: torch.Tensor, slot: torch.Tensor,
                    episode: dict[str, torch.Tensor]) -> dict[str, np.ndarray]:
        """The ended episodes' statistics, one ``(num_envs,)`` float32 array per key with its bool mask.

        Most keys have one value per ended env; a few only for some of them (as :class:`FlightEnv` writes
        them): ``Episode/flight_time_s`` for successes from the case start, ``Episode/success_from_case_start``
        for episodes from the case start, ``Episode/success_case<c>`` for those of case ``c``.
        """
        ids = done.nonzero().squeeze(-1)
        won = episode["Episode/success"].bool() if "Episode/success" in episode else torch.zeros_like(ids).bool()
        start = from_start[ids]
        subsets = {"Episode/flight_time_s": ids[won & start], "Episode/success_from_case_start": ids[start]}
        for i, c in enumerate(self.env.cases):
            subsets[f"Episode/success_case{c}"] = ids[start & (slot[ids] == i)]
        out: dict[str, np.ndarray] = {}
        for key, v in episode.items():
            v = v.detach().reshape(-1)
            if key.startswith(BATCH_KEYS):
                self.batch_stats[key] = float(v[-1])
                continue
            rows = subsets.get(key, ids)
            if len(rows) != len(v):
                raise RuntimeError(f"GymFlightEnv: episode statistic {key} has {len(v)} values for {len(rows)} envs")
            full, mask = np.zeros(self.num_envs, dtype=np.float32), np.zeros(self.num_envs, dtype=bool)
            full[rows.cpu().numpy()], mask[rows.cpu().numpy()] = v.cpu().numpy(), True
            out[key], out["_" + key] = full, mask
        return out
