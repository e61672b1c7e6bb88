"""pafl.schema: a rule written on its dataclass field, read back as dotted keys; the messages validation prints."""

from __future__ import annotations

from dataclasses import dataclass, field

import pytest

from pafl.schema import COUNT, POS, UNIT, Rule, defaults, field_rules, optional, ranged, triple
from pafl.validation import ConfigValueError, check_values


@dataclass(frozen=True)
class _Section:
    size: int = ranged(rule=COUNT)
    share: float = ranged(0.5, UNIT)
    gains: tuple[float, float, float] = ranged((1.0, 2.0, 3.0), triple(POS))
    extra: dict | None = ranged(None, keys={"steps": optional(COUNT)})
    tags: list = field(default_factory=list)


def test_field_rules_are_the_fields_rules_under_the_prefix():
    assert field_rules(_Section, "sec") == {"sec.size": COUNT, "sec.share": UNIT, "sec.gains": triple(POS),
                                            "sec.extra.steps": optional(COUNT)}
    assert defaults(_Section) == {"share": 0.5, "gains": (1.0, 2.0, 3.0), "extra": None, "tags": []}
    with pytest.raises(TypeError):
        _Section()  # a ranged field without a default stays required


def test_rules_accept_and_describe():
    assert triple(POS).describe() == "three numbers, each a finite number > 0"
    assert triple(POS).accepts([1, 2.5, 3]) and not triple(POS).accepts([1, 2]) and not triple(POS).accepts([1, 0, 1])
    assert optional(COUNT).describe() == "an integer >= 1 or null" and optional(COUNT).accepts(None)
    assert not COUNT.accepts(None) and not COUNT.accepts(True) and not COUNT.accepts(1.0)
    assert UNIT.describe() == "a finite number in [0, 1]" and not UNIT.accepts(float("nan"))
    assert Rule("num", lo=1, lo_open=True).describe() == "a finite number > 1"


def test_a_quad_vector_out_of_range_is_named_with_its_rule():
    """QuadParams' fields carry the rules: quad.inertia takes three numbers > 0, quad.drag a number >= 0."""
    with pytest.raises(ConfigValueError) as e:
        check_values({"quad": {"inertia": [0.01, 0.0, 0.02], "drag": -1}, "train": {"max_iterations": 0}})
    assert str(e.value) == ("config: train.max_iterations=0: an integer >= 1; quad.inertia=[0.01, 0.0, 0.02]: three "
                            "numbers, each a finite number > 0; quad.drag=-1: a finite number >= 0")


def test_env_path_and_collect_rules_are_read_from_their_dataclasses():
    """EnvConfig, GammaConfig, PRMConfig and CollectConfig carry the rules of env.*, env.gamma.*, path.* and
    student.collect.*: a bad value fails naming its key, the table of rules without a dataclass lists none of them."""
    from pafl import validation

    with pytest.raises(ConfigValueError) as e:
        check_values({"env": {"case": -1, "gamma": {"step": 0}}, "path": {"samples": 0},
                      "student": {"collect": {"steps": 0}, "threads": 1}})
    assert str(e.value) == ("config: env.case=-1: an integer >= 0; env.gamma.step=0: a finite number > 0; "
                            "path.samples=0: an integer >= 1; student.collect.steps=0: an integer >= 1")
    assert not [k for k in validation.TABLE if k.startswith(("env.", "path.", "student.collect."))]


def test_env_rules_agree_with_what_env_config_accepts():
    """Validation refuses exactly what EnvConfig itself would: a miss margin of 0 m and an unknown frame."""
    from pafl.env.flight_env import EnvConfig

    for bad in ({"miss_margin": 0.0}, {"obs_frame": "map"}):
        with pytest.raises(ValueError):
            EnvConfig(**bad)
    with pytest.raises(ConfigValueError) as e:
        check_values({"env": {"miss_margin": 0.0, "obs_frame": "map"}})
    assert str(e.value) == ("config: env.miss_margin=0.0: a finite number > 0 or null; env.obs_frame='map': one of "
                            "world, body, case, case_rel")
