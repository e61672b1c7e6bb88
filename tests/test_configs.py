"""Every experiment and every world option composes and builds an env that steps without NaN; configs/config.yaml's
defaults are the dataclasses' and validation's rules are theirs."""

from __future__ import annotations

import copy
import dataclasses
from collections.abc import Mapping

import pytest
import torch

from pafl import schema, validation
from pafl.env.flight_env import OBS_GROUP, EnvConfig
from pafl.experiment import build_env, check_root
from pafl.path.guide import GammaConfig
from pafl.path.prm import PER_CASE_KEY, PRMConfig
from pafl.registry import RegistryError
from pafl.settings import EvalConfig, TrainConfig
from tests.helpers import CONFIGS, composed

EXPERIMENTS = sorted(p.stem for p in (CONFIGS / "experiment").glob("*.yaml"))
WORLDS = sorted(p.stem for p in (CONFIGS / "world").glob("*.yaml"))
N = 4


def _build_and_step(cfg: dict):
    env = build_env(copy.deepcopy(cfg), num_envs=N)
    obs, rew, done, extras = env.step(torch.zeros(N, env.num_actions))
    o = obs[OBS_GROUP]
    assert o.shape == (N, env.num_obs) and torch.isfinite(o).all()
    assert rew.shape == (N,) and torch.isfinite(rew).all()
    assert done.shape == (N,) and extras["time_outs"].shape == (N,)
    assert env.get_observations()[OBS_GROUP].shape == (N, env.num_obs)
    return env


def test_there_are_experiments_and_worlds():
    assert "columns_teacher" in EXPERIMENTS
    assert {"columns", "office", "racing", "racing_mw", "forest"} <= set(WORLDS)


# a drawn world's first layouts per split: the shipped splits plan hundreds of layouts on a fresh machine (minutes)
SMALL_SPLITS = ("world.splits.train=[0,2]", "world.splits.val=[100000,1]", "world.splits.test=[200000,1]")


@pytest.mark.parametrize("name", EXPERIMENTS)
def test_experiment_composes_and_builds(name):
    drawn = composed(f"experiment={name}")["world"]["name"] == "drawn"
    cfg = composed(f"experiment={name}", *(SMALL_SPLITS if drawn else ()))
    check_root(cfg)
    assert cfg["run_name"] == name
    _build_and_step(cfg)


@pytest.mark.parametrize("name", WORLDS)
def test_world_option_composes_and_builds(name):
    drawn = composed(f"world={name}")["world"]["name"] == "drawn"
    cfg = composed(f"world={name}", *(SMALL_SPLITS if drawn else ()))
    env = _build_and_step(cfg)
    if drawn:
        assert env.world.count == 2 and env.world.family == cfg["world"]["family"]["name"]
    else:
        assert env.world.name.startswith(name if name != "forest" else "forest-")


def test_default_config_is_the_columns_pa_teacher():
    cfg = composed()
    assert cfg["world"] == {"name": "map", "file": "columns"}
    assert cfg["dynamics"]["name"] == "analytic" and cfg["quad"]["name"] == "planner"
    w = {k: v["weight"] for k, v in cfg["reward"]["terms"].items()}
    # the paper's coefficients for sparse worlds
    assert (w["progress"], w["reached_distance"], w["waypoint"], w["obstacle"], w["body_rate"],
            w["perception_aware"]) == (5.0, 0.01, 5.5, -0.5, -0.02, 0.05)


def test_racing_mw_reward_doubles_k_pa():
    terms = composed("experiment=racing_mw_teacher")["reward"]["terms"]
    assert terms["perception_aware"]["weight"] == 0.1 and terms["progress"]["weight"] == 5.0


def test_pa_ablation_removes_the_term():
    cfg = composed("reward.terms.perception_aware.weight=0")
    env = build_env(copy.deepcopy(cfg), num_envs=2)
    assert "perception_aware" not in env.rewards.names
    assert "progress" in env.rewards.names
    full = build_env(copy.deepcopy(composed()), num_envs=2)
    assert "perception_aware" in full.rewards.names
    if "racing_mw_nopa" in EXPERIMENTS:
        nopa = composed("experiment=racing_mw_nopa")
        assert nopa["reward"]["terms"]["perception_aware"]["weight"] == 0.0


def test_unknown_keys_and_names_fail_before_running():
    cfg = copy.deepcopy(composed())
    cfg["reward"]["terms"]["obstacle"]["params"] = {"penalti": 1.0}
    with pytest.raises(RegistryError, match="penalti"):
        build_env(cfg, num_envs=2)
    cfg = copy.deepcopy(composed())
    cfg["dynamics"]["name"] = "warp_drive"
    with pytest.raises(RegistryError, match="analytic"):
        build_env(cfg, num_envs=2)
    with pytest.raises(RegistryError, match="'nmu_envs'"):
        check_root({**composed(), "nmu_envs": 3})


def test_build_does_not_mutate_the_config():
    cfg = copy.deepcopy(composed())
    before = copy.deepcopy(cfg)
    build_env(cfg, num_envs=2)
    assert cfg == before


def _parents(name: str) -> list[str]:
    """The experiments an experiment file lists in its defaults (not its group overrides)."""
    import yaml

    raw = yaml.safe_load((CONFIGS / "experiment" / f"{name}.yaml").read_text()) or {}
    return [d for d in raw.get("defaults", []) if isinstance(d, str) and d != "_self_"]


def _depth(name: str) -> int:
    parents = _parents(name)
    return 1 + max(_depth(p) for p in parents) if parents else 0


def test_no_experiment_or_recipe_inherits_more_than_two_levels():
    import yaml

    assert len(EXPERIMENTS) <= 20, "configs/experiment/: at most 20 files (stages belong in configs/recipe/)"
    deep = {n: _depth(n) for n in EXPERIMENTS if _depth(n) > 2}
    for f in (CONFIGS / "recipe").rglob("*.yaml"):
        names = yaml.safe_load(f.read_text())["experiment"]
        depth = 1 + max(_depth(n) for n in ([names] if isinstance(names, str) else names))
        if depth > 2:
            deep[str(f.relative_to(CONFIGS))] = depth
    assert not deep, f"inherit more than 2 levels: {deep}"


def _plain(v):
    """Dataclasses as dicts and tuples as lists, as YAML holds them."""
    if dataclasses.is_dataclass(v):
        return _plain(dataclasses.asdict(v))
    if isinstance(v, Mapping):
        return {k: _plain(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_plain(x) for x in v]
    return v


# (section of the composed default config, its dataclass, the fields pafl passes in rather than the section)
SECTION_CLASSES = (("train", TrainConfig, ()), ("eval", EvalConfig, ()), ("env", EnvConfig, ("num_envs", "seed")),
                   ("env.gamma", GammaConfig, ()), ("path", PRMConfig, ()))


@pytest.mark.parametrize(("where", "cls", "provided"), SECTION_CLASSES, ids=[s[0] for s in SECTION_CLASSES])
def test_config_yaml_defaults_are_the_dataclasses_defaults(where, cls, provided):
    """configs/config.yaml keeps the defaults Hydra composes; each equals the default of its dataclass field, and
    the section and the dataclass name the same keys (a new field needs its line in the YAML, and back)."""
    section = composed()
    for part in where.split("."):
        section = section[part]
    fields = schema.defaults(cls)
    assert set(section) - {PER_CASE_KEY} == set(fields) - set(provided), where
    assert {k: _plain(section[k]) for k in fields if k in section} == {
        k: _plain(v) for k, v in fields.items() if k in section}, where


def test_validation_reads_the_rules_from_the_dataclasses():
    """Every rule a dataclass field carries is what pafl.validation checks, and its table lists none of them again;
    every default is one its own rule accepts."""
    for where, cls in validation.SECTIONS:
        rules = schema.field_rules(cls, where)
        assert rules and all(validation.RULES[k] is r for k, r in rules.items()), where
        assert not set(validation.TABLE) & set(rules), where
        for f in dataclasses.fields(cls):
            rule = f.metadata.get(schema.RULE_KEY)
            if rule is not None and f.default is not dataclasses.MISSING:
                assert rule.accepts(f.default), f"{where}.{f.name}={f.default!r}: {rule.describe()}"
