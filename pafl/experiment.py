"""Build an experiment's components from a plain config dict (what Hydra composed, resolved).

The library below the CLI does not import Hydra: give it a dict shaped like ``configs/config.yaml``.
Every component is looked up by registry name and its parameters are checked before anything runs.
"""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

import torch

from pafl.dynamics import QuadParams
from pafl.env import EnvConfig, FlightEnv
from pafl.path.guide import GammaConfig
from pafl.path.prm import PRMConfig, cached_path
from pafl.registry import CURRICULA, DYNAMICS, WORLDS, RegistryError
from pafl.rewards import RewardComposer
from pafl.worlds import World

_ROOT_KEYS = {"world", "quad", "dynamics", "reward", "curriculum", "algo", "logger", "path", "run_name", "seed",
              "device", "num_envs", "env", "train", "eval", "transfer", "guard", "sensor", "encoder", "distill",
              "student"}


def split_name(section: Mapping[str, Any], where: str) -> tuple[str, dict[str, Any]]:
    """``{"name": n, **params}`` -> ``(n, params)`` without touching the caller's mapping."""
    if not isinstance(section, Mapping) or "name" not in section:
        raise RegistryError(f"config '{where}' needs a 'name' key (a registered {where})")
    params = {k: copy.deepcopy(v) for k, v in section.items() if k != "name"}
    return str(section["name"]), params


_SECTION_KEYS = {
    "train": {"max_iterations", "resume", "init_at_random_ep_len", "select_from", "evaluate", "label"},
    "eval": {"runs_per_case", "cases", "out_dir", "plots", "paper"},
    "logger": {"type", "project", "mode"},
}


def _check_keys(section: Mapping[str, Any] | None, allowed: set[str], where: str) -> None:
    unknown = set(section or {}) - allowed
    if unknown:
        raise RegistryError(f"{where}: unknown key(s) {sorted(unknown)}; allowed: {sorted(allowed)}")


def check_root(cfg: Mapping[str, Any]) -> None:
    """Reject unknown keys at the top level and in the sections that no registry checks."""
    _check_keys(cfg, _ROOT_KEYS, "config")
    for name, allowed in _SECTION_KEYS.items():
        _check_keys(cfg.get(name), allowed, name)
    _check_keys(cfg.get("path"), set(PRMConfig.__dataclass_fields__), "path")
    _check_keys((cfg.get("env") or {}).get("gamma"), set(GammaConfig.__dataclass_fields__), "env.gamma")


def resolve_device(device: str) -> str:
    if device.startswith("cuda") and not torch.cuda.is_available():
        raise RuntimeError(f"device '{device}' asked for, but no CUDA device is available (use device=cpu)")
    return device


def build_world(cfg: Mapping[str, Any], device: str = "cpu") -> World:
    name, params = split_name(cfg["world"], "world")
    WORLDS.check_params(name, params, provided=("device",))
    return WORLDS.build(name, device=device, **params)


def build_env(cfg: Mapping[str, Any], num_envs: int | None = None, case: int | None = None,
              seed: int | None = None, world: World | None = None, dynamics_name: str | None = None,
              quad: QuadParams | None = None) -> FlightEnv:
    """Compose a :class:`FlightEnv` from the config; keyword arguments override the config's."""
    check_root(cfg)
    device = resolve_device(str(cfg.get("device", "cpu")))
    n = int(num_envs if num_envs is not None else cfg["num_envs"])
    seed = int(cfg.get("seed", 0) if seed is None else seed)
    env_params = dict(copy.deepcopy(cfg.get("env", {})))
    allowed = set(EnvConfig.__dataclass_fields__) - {"num_envs", "seed"}
    if set(env_params) - allowed:
        raise RegistryError(f"env: unknown key(s) {sorted(set(env_params) - allowed)}; allowed: {sorted(allowed)}")
    env_params["gamma"] = GammaConfig(**env_params.get("gamma", {}))
    if case is not None:
        env_params["case"] = case
    env_cfg = EnvConfig(num_envs=n, seed=seed, **env_params)
    world = world or build_world(cfg, device)
    quad = quad or QuadParams.from_dict(dict(cfg["quad"]))
    dyn_name, dyn_params = split_name(cfg["dynamics"], "dynamics")
    provided = ("quad", "num_envs", "device")
    DYNAMICS.check_params(dynamics_name or dyn_name, dyn_params, provided=provided)
    dynamics = DYNAMICS.build(dynamics_name or dyn_name, quad=quad, num_envs=n, device=device, **dyn_params)
    path = cached_path(world, world.case(env_cfg.case), PRMConfig(**cfg.get("path", {})))
    rewards = RewardComposer(cfg["reward"]["terms"], n, device)
    cur_name, cur_params = split_name(cfg["curriculum"], "curriculum")
    curriculum = CURRICULA.build(cur_name, **cur_params)
    return FlightEnv(world, path, dynamics, rewards, curriculum, env_cfg)


def validate(cfg: Mapping[str, Any]) -> None:
    """Fail on any unknown name, misspelt parameter or unreadable world before training starts."""
    check_root(cfg)
    build_env(cfg, num_envs=2)
