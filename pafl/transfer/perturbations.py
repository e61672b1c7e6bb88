"""Transfer perturbations, built from the ``transfer`` config section (``configs/transfer/*.yaml``).

* ``action_delay_s``: the vehicle applies the action the policy chose that long ago;
* ``obs_delay_s``: the policy sees the observation of that long ago;
* ``mass_scale``, ``thrust_scale``: the flown vehicle's mass and per-motor thrust limits are scaled
  (the policy's action -> thrust map scales with them; the policy is not told);
* ``state_noise``: white Gaussian noise on the observed state, std per quantity: ``pos`` m, ``vel``
  m/s, ``att`` rad (a random rotation of R(q) about a random body axis), ``omega`` rad/s. Position
  noise also shifts every observed vector that is relative to the position, as a wrong position would.

Delays are ring buffers in control steps, so they must be multiples of the control period (0, 20,
40 ms at 50 Hz); an env that resets has its buffers refilled (hover actions, its new observation).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import torch

from pafl.dynamics import QuadParams
from pafl.math3d import quat_to_matrix
from pafl.registry import check_keys, field_names

# Teacher observation layout (pafl.env.flight_env.FlightEnv._teacher_obs): slices of the state and
# of the vectors measured from the vehicle position (target - p, gamma - p, path point - p).
OBS_POS, OBS_VEL, OBS_ROT, OBS_OMEGA = slice(0, 3), slice(3, 6), slice(6, 15), slice(15, 18)
OBS_RELATIVE = (slice(22, 25), slice(25, 28), slice(28, 31))
_NOISE_KEYS = ("pos", "vel", "att", "omega")


@dataclass(frozen=True)
class TransferConfig:
    """The ``transfer`` section (each key described in the module docstring); :meth:`from_dict` rejects unknown
    keys and values out of range."""

    action_delay_s: float = 0.0
    obs_delay_s: float = 0.0
    mass_scale: float = 1.0
    thrust_scale: float = 1.0
    state_noise: dict[str, float] = field(default_factory=lambda: dict.fromkeys(_NOISE_KEYS, 0.0))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any] | None) -> TransferConfig:
        d = dict(d or {})
        check_keys(d, field_names(cls), "transfer", ValueError)
        noise = dict(d.pop("state_noise", None) or {})
        check_keys(noise, _NOISE_KEYS, "transfer.state_noise", ValueError)
        cfg = cls(**{k: float(v) for k, v in d.items()},
                  state_noise={k: float(noise.get(k, 0.0)) for k in _NOISE_KEYS})
        cfg._check()
        return cfg

    def _check(self) -> None:
        bad = [k for k in ("action_delay_s", "obs_delay_s") if not getattr(self, k) >= 0.0]
        bad += [k for k in ("mass_scale", "thrust_scale") if not getattr(self, k) > 0.0]
        bad += [f"state_noise.{k}" for k, v in self.state_noise.items() if not v >= 0.0]
        if bad:
            raise ValueError(f"transfer: {bad} must be >= 0 (delays, noise) or > 0 (scales)")

    @property
    def active(self) -> bool:
        return self != TransferConfig()

    def flown_quad(self, quad: QuadParams) -> QuadParams:
        """The vehicle actually flown: mass and per-motor thrust limits scaled."""
        return dataclasses.replace(quad, mass=quad.mass * self.mass_scale,
                                   thrust_min=quad.thrust_min * self.thrust_scale,
                                   thrust_max=quad.thrust_max * self.thrust_scale)

    def steps(self, delay_s: float, dt: float, key: str) -> int:
        k = delay_s / dt
        if abs(k - round(k)) > 1e-6:
            raise ValueError(f"transfer.{key}={delay_s} s is not a multiple of the control period {dt} s")
        return int(round(k))


class DelayLine:
    """A ring buffer that returns what was pushed ``steps`` calls ago, per env.

    Args:
        steps: delay in calls (0: pass-through). fill: ``(N, D)`` what it returns before anything was pushed.
    """

    def __init__(self, steps: int, fill: torch.Tensor):
        self.steps = steps
        self._buf = fill[None].repeat(max(steps, 1), 1, 1)
        self._i = 0

    def __call__(self, x: torch.Tensor) -> torch.Tensor:
        """Push ``x`` ``(N, D)``, return the value of ``steps`` calls ago ``(N, D)``."""
        if self.steps == 0:
            return x
        out = self._buf[self._i].clone()
        self._buf[self._i] = x
        self._i = (self._i + 1) % self.steps
        return out

    def refill(self, ids: torch.Tensor, value: torch.Tensor) -> None:
        """Envs ``ids`` forget their history: every slot holds ``value`` ``(len(ids), D)``."""
        self._buf[:, ids] = value


class Perturbations:
    """The perturbations of one evaluation env, in control steps.

    Args:
        cfg: the transfer settings. num_envs, dt: the env's. hover: ``(N, 4)`` normalised hover action of
        the nominal model (what the delay line sends before the policy's first action arrives).
        generator: draws the state noise.
    """

    def __init__(self, cfg: TransferConfig, num_envs: int, dt: float, hover: torch.Tensor,
                 generator: torch.Generator):
        self.cfg, self.num_envs, self._hover, self._g = cfg, num_envs, hover, generator
        self._act = DelayLine(cfg.steps(cfg.action_delay_s, dt, "action_delay_s"), hover)
        self._obs_steps = cfg.steps(cfg.obs_delay_s, dt, "obs_delay_s")
        self._obs: DelayLine | None = None

    def reset(self, obs: torch.Tensor) -> torch.Tensor:
        """After ``env.reset()``: fill the buffers; returns what the policy sees first ``(N, D)``."""
        noisy = self.noise(obs)
        self._obs = DelayLine(self._obs_steps, noisy)
        self._act.refill(torch.arange(self.num_envs), self._hover)
        return noisy

    def act(self, action: torch.Tensor) -> torch.Tensor:
        """The policy's action ``(N, 4)`` in, the action the vehicle applies now out."""
        return self._act(action)

    def observe(self, obs: torch.Tensor, done: torch.Tensor) -> torch.Tensor:
        """The env's observation ``(N, D)`` in (after ``step``), the one the policy sees out.

        Envs with ``done`` were reset inside the step: their delay lines start over.
        """
        noisy = self.noise(obs)
        out = self._obs(noisy)
        if done.any():
            ids = done.nonzero().squeeze(-1)
            self._obs.refill(ids, noisy[ids])
            self._act.refill(ids, self._hover[ids])
            out[ids] = noisy[ids]
        return out

    def noise(self, obs: torch.Tensor) -> torch.Tensor:
        """Teacher observations ``(N, 35)`` with state noise (a copy; unchanged without noise)."""
        sd = self.cfg.state_noise
        if not any(sd.values()):
            return obs
        obs, g, n = obs.clone(), self._g, obs.shape[0]
        randn = lambda k: torch.randn(n, k, generator=g, device=obs.device)  # noqa: E731
        if sd["pos"]:
            dp = sd["pos"] * randn(3)
            obs[:, OBS_POS] += dp
            for s in OBS_RELATIVE:
                obs[:, s] -= dp
        if sd["vel"]:
            obs[:, OBS_VEL] += sd["vel"] * randn(3)
        if sd["omega"]:
            obs[:, OBS_OMEGA] += sd["omega"] * randn(3)
        if sd["att"]:
            rot = obs[:, OBS_ROT].reshape(n, 3, 3)
            obs[:, OBS_ROT] = (rot @ quat_to_matrix(_small_rotation(sd["att"] * randn(3)))).reshape(n, 9)
        return obs


def _small_rotation(rotvec: torch.Tensor) -> torch.Tensor:
    """``(N, 3)`` rotation vectors -> ``(N, 4)`` unit quaternions."""
    angle = rotvec.norm(dim=-1, keepdim=True)
    axis = rotvec / angle.clamp(min=1e-12)
    return torch.cat((torch.cos(0.5 * angle), axis * torch.sin(0.5 * angle)), dim=-1)


def perturbations_for(section: Mapping[str, Any] | None, env, seed: int) -> Perturbations | None:
    """The perturbations of ``env`` (a :class:`~pafl.env.FlightEnv`) from a ``transfer`` section; None if inactive.

    The flown vehicle's mass and thrust are not set here: :func:`pafl.eval.flights.evaluation_env` builds
    the env with :meth:`TransferConfig.flown_quad`. Before the policy's first action arrives the
    vehicle holds hover.
    """
    cfg = TransferConfig.from_dict(section)
    if not (cfg.action_delay_s or cfg.obs_delay_s or any(cfg.state_noise.values())):
        return None
    g = torch.Generator(device=env.device).manual_seed(seed)
    return Perturbations(cfg, env.num_envs, env.dt, env.dyn.hover_action(env.num_envs), g)
