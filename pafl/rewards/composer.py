"""The reward composer: ``r = sum_i k_i * term_i(state, **params_i)``, weights only from config.

Each term is a pure function of a narrow :class:`RewardState`, registered in
:data:`pafl.registry.REWARDS`. The composer checks every term's params against its signature at
construction, skips terms of weight 0 (the ablation ``reward.terms.perception_aware.weight=0``),
and keeps per-env episode sums of every weighted term for logging as ``Episode_Reward/<name>``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import torch

from pafl.math3d import quat_to_matrix
from pafl.registry import REWARDS, RegistryError, check_keys


@dataclass
class RewardState:
    """What reward terms may read, one row per env.

    Attributes:
        progress: ``(N,)`` m, s(p_t) - s(p_{t-1}) along the guiding path.
        s: ``(N,)`` m, arc length reached, s(p_t).
        path_dist: ``(N,)`` m, distance from p_t to the guiding path.
        path_length: m, total length of the guiding path.
        waypoint: ``(N,)`` in [0, 1]: ``exp(-d / radius)`` on the step a target is reached at closest
            approach ``d``, else 0.
        collided: ``(N,)`` 1.0 on the step the vehicle hits an obstacle or leaves the bounds.
        success: ``(N,)`` 1.0 on the step the goal is reached after every waypoint.
        omega: ``(N, 3)`` rad/s, body rates.
        yaw: ``(N,)`` rad, heading of the camera (body x axis).
        dir_yaw: ``(N,)`` rad, heading of γ(t) - p(t).
        dt: control period, s.
        pos: ``(N, 3)`` m, position p_t (world frame).
        vel: ``(N, 3)`` m/s, velocity (world frame); :attr:`vel_body` is the body-frame view.
        quat: ``(N, 4)`` attitude quaternion ``(w, x, y, z)``, body -> world (:mod:`pafl.math3d`); :attr:`rot` is
            its rotation matrix.
        action: ``(N, 4)`` the action applied this step, in [-1, 1] (collective thrust, body rates).
        prev_action: ``(N, 4)`` the action applied the step before.
        obstacle_dist: ``(N,)`` m, distance from p_t to the nearest obstacle surface (signed: < 0 inside).
        step: ``(N,)`` control steps since the episode began (1 on its first step); :attr:`time_s` in seconds.
        case: ``(N,)`` the world case index each env flies.
        missed: ``(N,)`` 1.0 on the step the episode ends on a missed waypoint (progress ``env.miss_margin`` m of
            path past it, unreached), else 0.

    The vehicle fields are references to tensors the env holds anyway (computed once per step, whether a term
    reads them or not); the derived views (:attr:`rot`, :attr:`vel_body`, :attr:`time_s`) are computed on first
    use, so terms that do not read them cost nothing. The vehicle fields are None where a state is built by hand
    without them.
    """

    progress: torch.Tensor
    s: torch.Tensor
    path_dist: torch.Tensor
    path_length: float
    waypoint: torch.Tensor
    collided: torch.Tensor
    success: torch.Tensor
    omega: torch.Tensor
    yaw: torch.Tensor
    dir_yaw: torch.Tensor
    dt: float
    pos: torch.Tensor | None = None
    vel: torch.Tensor | None = None
    quat: torch.Tensor | None = None
    action: torch.Tensor | None = None
    prev_action: torch.Tensor | None = None
    obstacle_dist: torch.Tensor | None = None
    step: torch.Tensor | None = None
    case: torch.Tensor | None = None
    missed: torch.Tensor | None = None

    @cached_property
    def rot(self) -> torch.Tensor:
        """``(N, 3, 3)`` rotation matrix R(q), body -> world (columns: the body axes in the world frame)."""
        return quat_to_matrix(self.quat)

    @cached_property
    def vel_body(self) -> torch.Tensor:
        """``(N, 3)`` m/s, velocity in the body frame, Rᵀ v."""
        return (self.vel[:, None, :] @ self.rot).squeeze(1)

    @cached_property
    def time_s(self) -> torch.Tensor:
        """``(N,)`` s, time since the episode began."""
        return self.step.float() * self.dt


class RewardComposer:
    """Weighted sum of registered terms.

    Args:
        terms: name -> ``{"weight": k, "params": {...}, "func": registered name (default: the key)}``.
        num_envs, device: size and place of the episode sums.
    """

    def __init__(self, terms: Mapping[str, Mapping[str, Any]], num_envs: int, device: str | torch.device):
        self.terms: list[tuple[str, Any, float, dict]] = []
        for name, spec in terms.items():
            check_keys(spec, ("weight", "params", "func"), f"reward.terms.{name}")
            if "weight" not in spec:
                raise RegistryError(f"reward.terms.{name}: missing 'weight'")
            func_name = spec.get("func", name)
            params = dict(spec.get("params") or {})
            REWARDS.check_params(func_name, params, provided=("state",))
            weight = float(spec["weight"])
            if weight != 0.0:
                self.terms.append((name, REWARDS.get(func_name), weight, params))
        self.episode_sums = {n: torch.zeros(num_envs, device=device) for n, *_ in self.terms}

    @property
    def names(self) -> list[str]:
        return [n for n, *_ in self.terms]

    def __call__(self, state: RewardState) -> torch.Tensor:
        """Total reward ``(N,)``; adds each weighted term to its episode sum."""
        total = torch.zeros_like(state.s)
        for name, fn, weight, params in self.terms:
            r = weight * fn(state, **params)
            self.episode_sums[name] += r
            total += r
        return total

    def pop_episode_sums(self, env_ids: torch.Tensor) -> dict[str, torch.Tensor]:
        """Episode sums of the finished ``env_ids`` (keyed ``Episode_Reward/<name>``), then zeroed."""
        out = {}
        for name, buf in self.episode_sums.items():
            out[f"Episode_Reward/{name}"] = buf[env_ids].clone()
            buf[env_ids] = 0.0
        return out
