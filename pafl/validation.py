"""One pass over every numeric and enumerated config value before anything runs: type, sign and range.

:func:`check_values` reads a plain config dict (what Hydra composed) and raises :class:`ConfigValueError`
naming each key that is wrong, e.g. ``num_envs=0: an integer >= 1``. Three sources of rules:

- the dataclasses of config sections, whose fields carry their rules (:func:`pafl.schema.ranged`), listed in
  :data:`SECTIONS`: ``train.*``, ``eval.*`` and ``student.collect.*`` (:mod:`pafl.settings`), ``quad.*``
  (:class:`pafl.dynamics.QuadParams`), ``env.*`` (:class:`pafl.env.EnvConfig`), ``env.gamma.*``
  (:class:`pafl.path.guide.GammaConfig`), ``path.*`` (:class:`pafl.path.prm.PRMConfig`);
- :data:`TABLE`, the keys pafl reads that have no dataclass: the root keys, ``algo.*`` (rsl-rl's dict),
  ``logger.*``, ``dynamics.*`` (the registered backends' parameters) and ``student.threads`` (a pipeline key of
  the ``student`` section, whose other keys are the registered model's parameters);
- the registry: a registered component's parameter whose default is a number, a bool or a string takes only
  that type (``dynamics.substeps=abc`` fails here; ranges beyond sign are the component's own to check).

Keys that are absent are not checked (sections an experiment does not use); unknown keys are
:func:`pafl.experiment.check_root`'s and the registry's to reject.
"""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from typing import Any

import pafl.registry as registries
from pafl.dynamics.base import QuadParams
from pafl.env.flight_env import EnvConfig
from pafl.path.guide import GammaConfig
from pafl.path.prm import PRMConfig
from pafl.registry import LOGGERS
from pafl.schema import BOOL, COUNT, INT, NONNEG, NUM, POS, STR, UNIT, Rule, field_rules, optional
from pafl.settings import CollectConfig, EvalConfig, TrainConfig


class ConfigValueError(ValueError):
    """One or more config values of the wrong type or out of range; the message names every key."""


# Keys that have no dataclass to carry their rule (a section with one is in SECTIONS, its rules on its fields).
TABLE: dict[str, Rule] = {
    "seed": INT, "num_envs": COUNT, "device": Rule("str", pattern=r"cpu|cuda(:\d+)?|mps"), "run_name": STR,
    "logger.mode": Rule("enum", choices=("offline", "online", "disabled")), "logger.project": STR,
    # rsl-rl runner and PPO
    "algo.num_steps_per_env": COUNT, "algo.save_interval": COUNT,
    "algo.algorithm.learning_rate": POS, "algo.algorithm.num_learning_epochs": COUNT,
    "algo.algorithm.num_mini_batches": COUNT, "algo.algorithm.schedule": Rule("enum", choices=("adaptive", "fixed")),
    "algo.algorithm.desired_kl": optional(POS), "algo.algorithm.clip_param": POS, "algo.algorithm.gamma": UNIT,
    "algo.algorithm.lam": UNIT, "algo.algorithm.entropy_coef": NONNEG, "algo.algorithm.value_loss_coef": NONNEG,
    "algo.algorithm.max_grad_norm": POS,
    "algo.actor.hidden_dims": Rule("ints", lo=1), "algo.critic.hidden_dims": Rule("ints", lo=1),
    "algo.actor.obs_normalization": BOOL, "algo.critic.obs_normalization": BOOL,
    "algo.actor.distribution_cfg.init_std": POS,
    # the simulation step (the dynamics entries' parameters)
    "dynamics.dt": POS, "dynamics.substeps": COUNT,
    # the vision pipeline's own key of the student section (student.collect: CollectConfig)
    "student.threads": COUNT,
}
SECTIONS = (("train", TrainConfig), ("eval", EvalConfig), ("quad", QuadParams), ("env", EnvConfig),
            ("env.gamma", GammaConfig), ("path", PRMConfig), ("student.collect", CollectConfig))
"""Config sections read by a dataclass whose fields carry their rules: (section path, dataclass)."""
RULES: dict[str, Rule] = {**TABLE, **{k: r for where, cls in SECTIONS for k, r in field_rules(cls, where).items()}}
"""Every dotted key pafl itself reads -> its rule."""

# Sections built from a registry by ``name``: (section path, registry attribute of pafl.registry).
REGISTRY_SECTIONS = (("dynamics", "DYNAMICS"), ("curriculum", "CURRICULA"), ("world", "WORLDS"), ("guard", "GUARDS"),
                     ("sensor", "SENSORS"), ("encoder", "ENCODERS"), ("distill", "DISTILLERS"),
                     ("env.case_sampler", "CASE_SAMPLERS"))
_MISSING = object()


def get(cfg: Mapping[str, Any], key: str) -> Any:
    """``cfg`` at the dotted ``key``; ``_MISSING`` when a part is absent."""
    node: Any = cfg
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return _MISSING
        node = node[part]
    return node


def check_values(cfg: Mapping[str, Any]) -> None:
    """Raise :class:`ConfigValueError` naming every key whose value has the wrong type or is out of range."""
    errors = [_problem(k, v, r) for k, r in RULES.items() if (v := get(cfg, k)) is not _MISSING and not r.accepts(v)]
    errors += _reward_weights(cfg) + _logger(cfg) + _registry_types(cfg) + _batch(cfg) + _path_per_case(cfg)
    if errors:
        raise ConfigValueError("config: " + "; ".join(errors))


def _problem(key: str, v: Any, rule: Rule) -> str:
    return f"{key}={v!r}: {rule.describe()}"


def _reward_weights(cfg: Mapping[str, Any]) -> list[str]:
    terms = get(cfg, "reward.terms")
    if not isinstance(terms, Mapping):
        return []
    out = []
    for name, term in terms.items():
        if isinstance(term, Mapping) and "weight" in term and not NUM.accepts(term["weight"]):
            out.append(_problem(f"reward.terms.{name}.weight", term["weight"], NUM))
        params = term.get("params") if isinstance(term, Mapping) else None
        if isinstance(params, Mapping):
            fn = term.get("func", name)
            out += _typed_params(f"reward.terms.{name}.params", "REWARDS", fn, params)
    return out


def _path_per_case(cfg: Mapping[str, Any]) -> list[str]:
    """``path.per_case.<case>.<field>`` values against the rule of ``path.<field>`` (the keys are checked by
    :func:`pafl.path.prm.per_case_settings`)."""
    per = get(cfg, "path.per_case")
    if not isinstance(per, Mapping):
        return []
    out = []
    for case, fields in per.items():
        for k, v in (fields.items() if isinstance(fields, Mapping) else ()):
            rule = RULES.get(f"path.{k}")
            if rule is not None and not rule.accepts(v):
                out.append(_problem(f"path.per_case.{case}.{k}", v, rule))
    return out


def _logger(cfg: Mapping[str, Any]) -> list[str]:
    """``logger.type``: a registered logger (:data:`pafl.registry.LOGGERS`, plugins' included)."""
    v = get(cfg, "logger.type")
    if v is _MISSING or (isinstance(v, str) and v in LOGGERS):
        return []
    return [_problem("logger.type", v, Rule("enum", choices=tuple(LOGGERS.names())))]


def _registry_types(cfg: Mapping[str, Any]) -> list[str]:
    out = []
    for where, reg in REGISTRY_SECTIONS:
        section = get(cfg, where)
        if isinstance(section, Mapping) and isinstance(section.get("name"), str):
            params = {k: v for k, v in section.items() if k != "name"}
            out += _typed_params(where, reg, section["name"], params)
    return out


def _typed_params(where: str, registry: str, name: str, params: Mapping[str, Any]) -> list[str]:
    """A registered callable's parameters whose default is a bool, int, float or str take only that type."""
    reg = getattr(registries, registry)
    if name not in reg:
        return []  # the registry's own error names it
    out = []
    for p, default in reg.parameters(name).items():
        if p not in params or params[p] is None or default is None or default is inspect.Parameter.empty:
            continue
        v, key = params[p], f"{where}.{p}"
        rule = _rule_for(default)
        if rule is not None and key not in RULES and not rule.accepts(v):
            out.append(_problem(key, v, rule))
    return out


def _rule_for(default: Any) -> Rule | None:
    if isinstance(default, bool):
        return BOOL
    if isinstance(default, int):
        return INT
    if isinstance(default, float):
        return NUM
    if isinstance(default, str):
        return STR
    return None


def _batch(cfg: Mapping[str, Any]) -> list[str]:
    """PPO's mini-batches must each hold at least one sample: num_envs x num_steps_per_env >= num_mini_batches."""
    n, steps, mb = get(cfg, "num_envs"), get(cfg, "algo.num_steps_per_env"), get(cfg, "algo.algorithm.num_mini_batches")
    if all(COUNT.accepts(x) for x in (n, steps, mb)) and n * steps < mb:
        return [f"algo.algorithm.num_mini_batches={mb}: more mini-batches than the {n * steps} samples of an "
                f"iteration (num_envs x algo.num_steps_per_env)"]
    return []
