"""One pass over every numeric and enumerated config value before anything runs: type, sign and range.

:func:`check_values` reads a plain config dict (what Hydra composed) and raises :class:`ConfigValueError`
naming each key that is wrong, e.g. ``num_envs=0: an integer >= 1``. Two sources of rules:

- :data:`RULES`, the keys pafl itself reads (``num_envs``, ``train.*``, ``eval.*``, ``algo.*``, ``env.*``,
  ``path.*``, ``quad.*``, every reward term's ``weight``), with their ranges;
- the registry: a registered component's parameter whose default is a number, a bool or a string takes only
  that type (``dynamics.substeps=abc`` fails here; ranges beyond sign are the component's own to check).

Keys that are absent are not checked (sections an experiment does not use); unknown keys are
:func:`pafl.experiment.check_root`'s and the registry's to reject.
"""

from __future__ import annotations

import inspect
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any


class ConfigValueError(ValueError):
    """One or more config values of the wrong type or out of range; the message names every key."""


@dataclass(frozen=True)
class Rule:
    """What one key takes.

    Args:
        kind: ``"int"``, ``"num"`` (int or float, finite), ``"bool"``, ``"str"``, ``"enum"``, ``"ints"``
            (a non-empty list of integers) or ``"points"`` (a list, maybe empty, of [x, y, z] finite numbers).
        lo, hi: inclusive bounds (numbers only); ``lo_open``: the lower bound itself is excluded.
        null: None is allowed.
        choices: the allowed values of an ``"enum"``; ``pattern``: a regex a ``"str"`` must match whole.
    """

    kind: str
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    null: bool = False
    choices: tuple = ()
    pattern: str | None = None

    def describe(self) -> str:
        if self.kind == "enum":
            what = "one of " + ", ".join(map(str, self.choices))
        elif self.kind == "str":
            what = f"a string matching {self.pattern}" if self.pattern else "a string"
        else:
            what = {"int": "an integer", "num": "a finite number", "bool": "true or false",
                    "ints": "a non-empty list of integers", "points": "a list of [x, y, z] points"}[self.kind]
            if self.lo is not None and self.hi is not None:
                what += f" in {'(' if self.lo_open else '['}{_fmt(self.lo)}, {_fmt(self.hi)}]"
            elif self.lo is not None:
                what += f" {'>' if self.lo_open else '>='} {_fmt(self.lo)}"
        return what + (" or null" if self.null else "")

    def accepts(self, v: Any) -> bool:
        if v is None:
            return self.null
        if self.kind == "bool":
            return isinstance(v, bool)
        if self.kind == "enum":
            return v in self.choices
        if self.kind == "str":
            return isinstance(v, str) and (self.pattern is None or re.fullmatch(self.pattern, v) is not None)
        if self.kind == "ints":
            return isinstance(v, (list, tuple)) and len(v) > 0 and all(self._number(x, True) for x in v)
        if self.kind == "points":
            return isinstance(v, (list, tuple)) and all(
                isinstance(p, (list, tuple)) and len(p) == 3 and all(self._number(x, False) for x in p) for p in v)
        return self._number(v, self.kind == "int")

    def _number(self, v: Any, integer: bool) -> bool:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or (integer and not isinstance(v, int)):
            return False
        if not math.isfinite(v):
            return False
        if self.lo is not None and (v < self.lo or (self.lo_open and v == self.lo)):
            return False
        return self.hi is None or v <= self.hi


def _fmt(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else str(x)


INT, COUNT, INDEX = Rule("int"), Rule("int", lo=1), Rule("int", lo=0)
NUM, POS, NONNEG, UNIT = Rule("num"), Rule("num", lo=0, lo_open=True), Rule("num", lo=0), Rule("num", lo=0, hi=1)
BOOL = Rule("bool")


def _optional(r: Rule) -> Rule:
    return Rule(r.kind, r.lo, r.hi, r.lo_open, True, r.choices, r.pattern)


PAPER_POLICIES = ("teacher_pa", "state_nonpa", "student_pa", "student_nonpa", "classical")  # classical: SB-MPC

RULES: dict[str, Rule] = {
    "seed": INT, "num_envs": COUNT, "device": Rule("str", pattern=r"cpu|cuda(:\d+)?|mps"), "run_name": Rule("str"),
    # env (EnvConfig, GammaConfig)
    "env.case": INDEX, "env.start_spread": NONNEG, "env.clearance": NONNEG, "env.episode_time_s": _optional(POS),
    "env.action_repeat_prob": UNIT, "env.miss_margin": _optional(NONNEG),
    "env.gamma.clearance": NONNEG, "env.gamma.start": NUM, "env.gamma.step": POS, "env.gamma.max_dist": POS,
    # train / eval
    "train.max_iterations": COUNT, "train.init_at_random_ep_len": BOOL, "train.resume_state": BOOL,
    "train.select_from": _optional(INDEX),
    "train.validate_runs": _optional(INDEX), "train.evaluate": BOOL, "train.label": _optional(Rule("str")),
    "train.anneal.iterations": _optional(COUNT), "train.anneal.desired_kl": _optional(POS),
    "train.anneal.entropy_coef": _optional(NONNEG), "train.anneal.restart": BOOL,
    "train.stop_when.success": Rule("num", lo=0, lo_open=True, hi=1), "train.stop_when.checkpoints": COUNT,
    "eval.runs_per_case": COUNT, "eval.plots": BOOL, "eval.paper": Rule("enum", choices=PAPER_POLICIES),
    "logger.mode": Rule("enum", choices=("offline", "online", "disabled")), "logger.project": Rule("str"),
    # rsl-rl runner and PPO
    "algo.num_steps_per_env": COUNT, "algo.save_interval": COUNT,
    "algo.algorithm.learning_rate": POS, "algo.algorithm.num_learning_epochs": COUNT,
    "algo.algorithm.num_mini_batches": COUNT, "algo.algorithm.schedule": Rule("enum", choices=("adaptive", "fixed")),
    "algo.algorithm.desired_kl": _optional(POS), "algo.algorithm.clip_param": POS, "algo.algorithm.gamma": UNIT,
    "algo.algorithm.lam": UNIT, "algo.algorithm.entropy_coef": NONNEG, "algo.algorithm.value_loss_coef": NONNEG,
    "algo.algorithm.max_grad_norm": POS,
    "algo.actor.hidden_dims": Rule("ints", lo=1), "algo.critic.hidden_dims": Rule("ints", lo=1),
    "algo.actor.obs_normalization": BOOL, "algo.critic.obs_normalization": BOOL,
    "algo.actor.distribution_cfg.init_std": POS,
    # the vehicle (QuadParams) and its simulation step
    "quad.mass": POS, "quad.arm_length": POS, "quad.thrust_min": NONNEG, "quad.thrust_max": POS,
    "quad.torque_coeff": POS, "quad.motor_tau": POS, "quad.drag": NONNEG,
    "dynamics.dt": POS, "dynamics.substeps": COUNT,
    # the guiding-path planner (PRMConfig)
    "path.clearance": NONNEG, "path.samples": COUNT, "path.neighbours": COUNT,
    "path.ellipse_ratio": Rule("num", lo=1, lo_open=True), "path.max_ratio": Rule("num", lo=1),
    "path.alternatives": COUNT, "path.attempts": COUNT, "path.minor_margin": NONNEG, "path.shorten_spacing": POS,
    "path.shorten_rounds": INDEX, "path.seed": INT, "path.via": Rule("points"),
    # the vision pipeline's own keys
    "student.collect.num_envs": COUNT, "student.collect.steps": COUNT, "student.threads": COUNT,
}
VECTOR_RULES: dict[str, Rule] = {"quad.inertia": POS, "quad.omega_max": POS, "quad.rate_gain": POS}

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
    for key, rule in VECTOR_RULES.items():
        v = get(cfg, key)
        if v is not _MISSING and not (isinstance(v, (list, tuple)) and len(v) == 3 and all(map(rule.accepts, v))):
            errors.append(f"{key}={v!r}: three numbers, each {rule.describe()}")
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
    from pafl.registry import LOGGERS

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
    import pafl.registry as registries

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
        return Rule("str")
    return None


def _batch(cfg: Mapping[str, Any]) -> list[str]:
    """PPO's mini-batches must each hold at least one sample: num_envs x num_steps_per_env >= num_mini_batches."""
    n, steps, mb = get(cfg, "num_envs"), get(cfg, "algo.num_steps_per_env"), get(cfg, "algo.algorithm.num_mini_batches")
    if all(COUNT.accepts(x) for x in (n, steps, mb)) and n * steps < mb:
        return [f"algo.algorithm.num_mini_batches={mb}: more mini-batches than the {n * steps} samples of an "
                f"iteration (num_envs x algo.num_steps_per_env)"]
    return []
