"""What a config value may be, written once beside the field that holds it.

A dataclass-backed config section (``train``, ``eval``, ``quad``...) declares each field's rule with
:func:`ranged`: ``max_iterations: int = ranged(1500, COUNT)`` is the type, the default and the range in one place.
:func:`field_rules` reads them back as dotted keys (``train.max_iterations``) for :mod:`pafl.validation`, which
checks a composed config against them; ``configs/config.yaml`` keeps the defaults Hydra composes, and a test
holds them equal to the dataclasses' (``tests/test_configs.py``).
"""

from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

RULE_KEY = "rule"  # field metadata: the Rule of the field's value
KEYS_KEY = "keys"  # field metadata: key -> Rule of a mapping-valued field (``train.anneal.iterations``)


@dataclass(frozen=True)
class Rule:
    """What one key takes.

    Args:
        kind: ``"int"``, ``"num"`` (int or float, finite), ``"bool"``, ``"str"``, ``"enum"``, ``"ints"``
            (a non-empty list of integers) or ``"points"`` (a list, maybe empty, of [x, y, z] finite numbers).
        lo, hi: inclusive bounds (numbers only); ``lo_open``: the lower bound itself is excluded.
        null: None is allowed.
        choices: the allowed values of an ``"enum"``; ``pattern``: a regex a ``"str"`` must match whole.
        triple: the value is three of these (``quad.inertia``: three numbers, each > 0).
    """

    kind: str
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    null: bool = False
    choices: tuple = ()
    pattern: str | None = None
    triple: bool = False

    def describe(self) -> str:
        if self.triple:
            return "three numbers, each " + dataclasses.replace(self, triple=False).describe()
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
        if self.triple:
            one = dataclasses.replace(self, triple=False)
            return isinstance(v, (list, tuple)) and len(v) == 3 and all(map(one.accepts, v))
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
BOOL, STR = Rule("bool"), Rule("str")


def optional(r: Rule) -> Rule:
    """``r``, or None."""
    return dataclasses.replace(r, null=True)


def triple(r: Rule) -> Rule:
    """Three values, each taking ``r``."""
    return dataclasses.replace(r, triple=True)


def ranged(default: Any = dataclasses.MISSING, rule: Rule | None = None, keys: Mapping[str, Rule] | None = None,
           **field_kw: Any) -> Any:
    """A dataclass field with its rule: ``ranged(20, COUNT)``; ``ranged(rule=POS)`` for a required field;
    ``keys`` for a mapping-valued field, the rule of each of its keys. Other keywords go to ``dataclasses.field``."""
    meta = dict(field_kw.pop("metadata", None) or {})
    if rule is not None:
        meta[RULE_KEY] = rule
    if keys is not None:
        meta[KEYS_KEY] = dict(keys)
    return dataclasses.field(default=default, metadata=meta, **field_kw)


def field_rules(cls: type, prefix: str) -> dict[str, Rule]:
    """Dotted key -> Rule of every field of the dataclass ``cls`` that declares one (and of every key of a
    mapping-valued field), the keys under ``prefix`` (``field_rules(TrainConfig, "train")``)."""
    out = {}
    for f in dataclasses.fields(cls):
        if RULE_KEY in f.metadata:
            out[f"{prefix}.{f.name}"] = f.metadata[RULE_KEY]
        for k, r in f.metadata.get(KEYS_KEY, {}).items():
            out[f"{prefix}.{f.name}.{k}"] = r
    return out


def check_fields(obj: Any, prefix: str) -> None:
    """Raise ``ValueError`` naming every field of the dataclass instance ``obj`` whose value its rule refuses
    (``env.miss_margin=0.0: a finite number > 0 or null``): a section built in code is held to the rules a composed
    config is checked against (:mod:`pafl.validation`)."""
    bad = [f"{prefix}.{f.name}={v!r}: {r.describe()}" for f in dataclasses.fields(obj)
           if (r := f.metadata.get(RULE_KEY)) is not None and not r.accepts(v := getattr(obj, f.name))]
    if bad:
        raise ValueError("; ".join(bad))


def defaults(cls: type) -> dict[str, Any]:
    """Field name -> default of every field of ``cls`` that has one (a factory's value made)."""
    out = {}
    for f in dataclasses.fields(cls):
        if f.default is not dataclasses.MISSING:
            out[f.name] = f.default
        elif f.default_factory is not dataclasses.MISSING:
            out[f.name] = f.default_factory()
    return out
