"""Build an experiment's components from a plain config dict (what Hydra composed, resolved).

The library below the CLI does not import Hydra: give it a dict shaped like ``configs/config.yaml``.
Every component is looked up by registry name and its parameters are checked before anything runs. The builder
loads what it builds from first: the modules that register the built-in worlds, dynamics, curricula, case
samplers, rewards, observations and loggers are imported here, and every plugin (:func:`pafl.registry.load_plugins`)
before the first check.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import torch

from pafl import logging as _loggers  # noqa: F401  (registers the loggers check_root checks)
from pafl.dynamics import QuadParams
from pafl.dynamics import pybullet_backend as _pybullet  # noqa: F401  (registers "pybullet"; imports it only when built)
from pafl.env import EnvConfig, FlightEnv
from pafl.path import GuidingPath, PathError
from pafl.path.guide import GammaConfig
from pafl.path.prm import PER_CASE_KEY, PRMConfig, cached_path, case_config, per_case_settings
from pafl.registry import (
    CASE_SAMPLERS,
    CURRICULA,
    DYNAMICS,
    LOGGERS,
    WORLDS,
    RegistryError,
    check_keys,
    field_names,
    from_section,
    load_plugins,
)
from pafl.rewards import RewardComposer
from pafl.settings import EvalConfig, TrainConfig
from pafl.validation import check_values
from pafl.worlds import World
from pafl.worlds import forest as _forest  # noqa: F401  (registers the "forest" world)
from pafl.worlds.bank import bank_of

_ROOT_KEYS = {"world", "quad", "dynamics", "reward", "curriculum", "algo", "logger", "path", "run_name", "seed",
              "device", "num_envs", "env", "train", "eval", "transfer", "guard", "sensor", "encoder", "distill",
              "student", "policy"}


def train_settings(cfg: Mapping[str, Any]) -> TrainConfig:
    """``cfg["train"]``, strictly (unknown keys fail); absent keys take :class:`TrainConfig`'s defaults."""
    return from_section(TrainConfig, cfg.get("train"), "train")


def eval_settings(cfg: Mapping[str, Any]) -> EvalConfig:
    """``cfg["eval"]``, strictly (unknown keys fail); absent keys take :class:`EvalConfig`'s defaults."""
    return from_section(EvalConfig, cfg.get("eval"), "eval")


def check_root(cfg: Mapping[str, Any]) -> None:
    """Reject unknown keys at the top level and in the sections that no registry or dataclass checks, and values of
    the wrong type or out of range anywhere (:func:`pafl.validation.check_values`)."""
    load_plugins()  # plugins' entries (reward terms, world families...) before any name is checked
    check_keys(cfg, _ROOT_KEYS, "config")
    check_keys(cfg.get("train"), field_names(TrainConfig), "train")
    check_keys(cfg.get("eval"), field_names(EvalConfig), "eval")
    check_keys(cfg.get("path"), field_names(PRMConfig) | {PER_CASE_KEY}, "path")
    per_case_settings((cfg.get("path") or {}).get(PER_CASE_KEY))  # its indices and fields (the world's cases later)
    check_keys((cfg.get("env") or {}).get("gamma"), field_names(GammaConfig), "env.gamma")
    check_values(cfg)  # every numeric and enumerated value: type, sign, range (pafl.validation)
    if "logger" in cfg:  # built only when training starts: its keys are checked here, before anything runs
        LOGGERS.check_section(cfg["logger"], "logger", key="type")


def case_indices(spec: Any, world: World, key: str) -> list[int]:
    """``"all"`` or a list of case indices (config key ``key``) -> the indices, each checked against the world."""
    n = len(world.cases)
    if spec == "all":
        return list(range(n))
    if isinstance(spec, (int, str)) or not isinstance(spec, (list, tuple)):
        raise RegistryError(f"{key}={spec!r}: give 'all' or a list of case indices of world '{world.name}' "
                            f"(0..{n - 1})")
    if not spec:
        raise RegistryError(f"{key}=[]: the list of cases is empty; give 'all' or indices 0..{n - 1} of '{world.name}'")
    out = []
    for c in spec:
        if isinstance(c, bool) or not isinstance(c, int) or not 0 <= c < n:
            raise RegistryError(f"{key}: case {c!r} does not exist in world '{world.name}' (it has {n}: 0..{n - 1})")
        out.append(int(c))
    if len(set(out)) != len(out):
        raise RegistryError(f"{key}={list(spec)}: a case is listed twice")
    return out


def eval_cases(cfg: Mapping[str, Any], world: World) -> list[int]:
    """The cases evaluation flies (``eval.cases``)."""
    return case_indices(eval_settings(cfg).cases, world, "eval.cases")


def resolve_device(device: str) -> str:
    if device.startswith("cuda") and not torch.cuda.is_available():
        raise RuntimeError(f"device '{device}' asked for, but no CUDA device is available (use device=cpu)")
    return device


def build_world(cfg: Mapping[str, Any], device: str = "cpu") -> World:
    load_plugins()  # a plugin's world family
    return WORLDS.build_section(cfg["world"], "world", device=device)


def build_env(cfg: Mapping[str, Any], num_envs: int | None = None, case: int | None = None,
              seed: int | None = None, world: World | None = None, dynamics_name: str | None = None,
              quad: QuadParams | None = None) -> FlightEnv:
    """Compose a :class:`FlightEnv` from the config; keyword arguments override the config's."""
    check_root(cfg)
    device = resolve_device(str(cfg.get("device", "cpu")))
    n = int(num_envs if num_envs is not None else cfg["num_envs"])
    seed = int(cfg.get("seed", 0) if seed is None else seed)
    env_params = dict(cfg.get("env") or {})
    env_params["gamma"] = from_section(GammaConfig, env_params.get("gamma"), "env.gamma")
    if case is not None:  # one case asked for: it wins over env.cases
        env_params["case"], env_params["cases"] = case, None
    env_cfg = from_section(EnvConfig, env_params, "env", num_envs=n, seed=seed)
    world = world or build_world(cfg, device)
    cases = train_cases(env_cfg, world)
    quad = quad or QuadParams.from_dict(dict(cfg["quad"]))
    dyn = {**cfg["dynamics"], "name": dynamics_name} if dynamics_name else cfg["dynamics"]
    dynamics = DYNAMICS.build_section(dyn, "dynamics", quad=quad, num_envs=n, device=device)
    path = GuidingPath.stack(case_paths(cfg, world, cases))
    rewards = RewardComposer(cfg["reward"]["terms"], n, device)
    curriculum = CURRICULA.build_section(cfg["curriculum"], "curriculum")
    sampler = CASE_SAMPLERS.build_section(env_cfg.case_sampler, "env.case_sampler")
    return FlightEnv(world, path, dynamics, rewards, curriculum, env_cfg, cases=cases, case_sampler=sampler)


def case_paths(cfg: Mapping[str, Any], world: World, cases: list[int]) -> list[GuidingPath]:
    """The guiding path of each case: a drawn world's own (planned per layout with ``world.path``), else planned
    (cached) with the ``path`` section and ``path.per_case[c]`` over it."""
    bank = bank_of(world)
    if bank is not None:
        per_case = (cfg.get("path") or {}).get(PER_CASE_KEY)
        if per_case:
            raise RegistryError(f"path.{PER_CASE_KEY}: world '{world.name}' draws its layouts; its guiding paths are "
                                "planned per layout with world.path (remove path.per_case)")
        return [bank.case_paths[c] for c in cases]
    paths = []
    for c in cases:
        prm = case_config(cfg.get("path"), c, world)  # the section, with path.per_case[c] over it
        try:
            paths.append(cached_path(world, world.case(c), prm))
        except PathError as e:
            raise PathError(f"env.cases: case {c} ({world.case(c).name}) of world '{world.name}' has no guiding "
                            f"path: {e}") from None
    return paths


def train_cases(env_cfg: EnvConfig, world: World) -> list[int]:
    """The cases an env flies: ``env.cases`` ("all" or indices), else the single ``env.case``."""
    if env_cfg.cases is None:
        world.case(env_cfg.case)  # a clear error for a case the world lacks
        return [env_cfg.case]
    return case_indices(env_cfg.cases, world, "env.cases")


def validate(cfg: Mapping[str, Any]) -> None:
    """Fail on any unknown name, misspelt parameter or unreadable world before training starts."""
    check_root(cfg)
    build_env(cfg, num_envs=2)
