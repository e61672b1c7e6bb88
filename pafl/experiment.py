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
from pafl.path import GuidingPath, PathError
from pafl.path.guide import GammaConfig
from pafl.path.prm import PRMConfig, cached_path
from pafl.registry import CASE_SAMPLERS, CURRICULA, DYNAMICS, WORLDS, RegistryError
from pafl.rewards import RewardComposer
from pafl.validation import check_values
from pafl.worlds import World

_ROOT_KEYS = {"world", "quad", "dynamics", "reward", "curriculum", "algo", "logger", "path", "run_name", "seed",
              "device", "num_envs", "env", "train", "eval", "transfer", "guard", "sensor", "encoder", "distill",
              "student", "policy"}


def split_name(section: Mapping[str, Any], where: str) -> tuple[str, dict[str, Any]]:
    """``{"name": n, **params}`` -> ``(n, params)`` without touching the caller's mapping."""
    if not isinstance(section, Mapping) or "name" not in section:
        raise RegistryError(f"config '{where}' needs a 'name' key (a registered {where})")
    params = {k: copy.deepcopy(v) for k, v in section.items() if k != "name"}
    return str(section["name"]), params


_SECTION_KEYS = {
    "train": {"max_iterations", "resume", "init_at_random_ep_len", "select_from", "validate_runs", "anneal", "evaluate",
              "label"},
    "eval": {"runs_per_case", "cases", "out_dir", "plots", "paper"},
    "logger": {"type", "project", "mode"},
}


def _check_keys(section: Mapping[str, Any] | None, allowed: set[str], where: str) -> None:
    unknown = set(section or {}) - allowed
    if unknown:
        raise RegistryError(f"{where}: unknown key(s) {sorted(unknown)}; allowed: {sorted(allowed)}")


def check_root(cfg: Mapping[str, Any]) -> None:
    """Reject unknown keys at the top level and in the sections that no registry checks, and values of the
    wrong type or out of range anywhere (:func:`pafl.validation.check_values`)."""
    _check_keys(cfg, _ROOT_KEYS, "config")
    for name, allowed in _SECTION_KEYS.items():
        _check_keys(cfg.get(name), allowed, name)
    _check_keys(cfg.get("path"), set(PRMConfig.__dataclass_fields__), "path")
    _check_keys((cfg.get("env") or {}).get("gamma"), set(GammaConfig.__dataclass_fields__), "env.gamma")
    check_values(cfg)  # every numeric and enumerated value: type, sign, range (pafl.validation)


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
    return case_indices((cfg.get("eval") or {}).get("cases", "all"), world, "eval.cases")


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
    if case is not None:  # one case asked for: it wins over env.cases
        env_params["case"], env_params["cases"] = case, None
    env_cfg = EnvConfig(num_envs=n, seed=seed, **env_params)
    world = world or build_world(cfg, device)
    cases = train_cases(env_cfg, world)
    quad = quad or QuadParams.from_dict(dict(cfg["quad"]))
    dyn_name, dyn_params = split_name(cfg["dynamics"], "dynamics")
    provided = ("quad", "num_envs", "device")
    DYNAMICS.check_params(dynamics_name or dyn_name, dyn_params, provided=provided)
    dynamics = DYNAMICS.build(dynamics_name or dyn_name, quad=quad, num_envs=n, device=device, **dyn_params)
    prm = PRMConfig(**cfg.get("path", {}))
    paths = []
    for c in cases:
        try:
            paths.append(cached_path(world, world.case(c), prm))
        except PathError as e:
            raise PathError(f"env.cases: case {c} ({world.case(c).name}) of world '{world.name}' has no guiding "
                            f"path: {e}") from None
    path = GuidingPath.stack(paths)
    rewards = RewardComposer(cfg["reward"]["terms"], n, device)
    cur_name, cur_params = split_name(cfg["curriculum"], "curriculum")
    curriculum = CURRICULA.build(cur_name, **cur_params)
    smp_name, smp_params = split_name(env_cfg.case_sampler, "env.case_sampler")
    sampler = CASE_SAMPLERS.build(smp_name, **smp_params)
    return FlightEnv(world, path, dynamics, rewards, curriculum, env_cfg, cases=cases, case_sampler=sampler)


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
