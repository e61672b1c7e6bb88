"""Registry: errors that name what is wrong, and a contract test over every dynamics backend."""

from __future__ import annotations

import subprocess
import sys

import pytest

from pafl.registry import ALL, DYNAMICS, Registry, RegistryError


@pytest.fixture
def reg() -> Registry:
    r = Registry("widget")

    @r.register("plain")
    def plain(size: int, colour: str = "red"):
        return ("plain", size, colour)

    @r.register("fancy")
    class Fancy:
        def __init__(self, depth: float, *, shiny: bool = False):
            self.depth, self.shiny = depth, shiny

    return r


def test_unknown_name_lists_registered_names(reg):
    with pytest.raises(RegistryError) as e:
        reg.get("plian")
    msg = str(e.value)
    assert "widget" in msg and "'plian'" in msg
    assert "fancy, plain" in msg  # sorted, readable (not KeyError-quoted)


def test_unknown_name_in_shipped_registry_lists_backends():
    with pytest.raises(RegistryError, match="analytic"):
        DYNAMICS.get("no_such_backend")


def test_wrong_param_names_it_and_the_accepted_ones(reg):
    with pytest.raises(RegistryError) as e:
        reg.build("plain", size=1, color="blue")
    msg = str(e.value)
    assert "'color'" in msg and "colour" in msg and "size" in msg


def test_missing_param_names_it(reg):
    with pytest.raises(RegistryError, match=r"missing parameter\(s\) \['size'\]"):
        reg.build("plain", colour="blue")
    with pytest.raises(RegistryError, match="depth"):
        reg.build("fancy", shiny=True)


def test_provided_names_count_as_given(reg):
    reg.check_params("plain", {}, provided=("size",))
    with pytest.raises(RegistryError) as e:
        reg.check_params("plain", {"bogus": 1}, provided=("size",))
    assert "size" not in str(e.value).split("takes:")[1]  # the caller's own argument is not offered


def test_duplicate_registration_fails(reg):
    with pytest.raises(RegistryError, match="'plain' is registered twice"):
        @reg.register("plain")
        def other(size: int):
            return size


def test_reregistering_the_same_object_is_harmless(reg):
    fn = reg.get("plain")
    reg.register("plain")(fn)
    assert reg.get("plain") is fn


def test_build_passes_params(reg):
    assert reg.build("plain", size=3) == ("plain", 3, "red")
    assert reg.build("plain", size=3, colour="green") == ("plain", 3, "green")
    f = reg.build("fancy", depth=2.5, shiny=True)
    assert (f.depth, f.shiny) == (2.5, True)


def test_names_contains_iter_parameters(reg):
    assert reg.names() == ["fancy", "plain"] == list(reg)
    assert "plain" in reg and "nope" not in reg
    assert reg.parameters("plain")["colour"] == "red"


def test_all_registries_are_populated_where_the_package_registers():
    import pafl.curricula  # noqa: F401
    import pafl.rewards  # noqa: F401
    import pafl.worlds.forest  # noqa: F401

    assert "analytic" in ALL["dynamics"]
    assert {"progress", "perception_aware", "obstacle"} <= set(ALL["reward term"].names())
    assert {"none", "path_starts"} <= set(ALL["curriculum"].names())
    assert {"map", "forest"} <= set(ALL["world"].names())


def _fresh(code: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)


def test_the_registry_imports_no_component():
    """The ground floor: importing pafl.registry and asking it for names loads no component module, and a name no
    module registered yet is unknown (whoever builds imports the built-ins and plugins first)."""
    r = _fresh("import sys; from pafl.registry import DYNAMICS, REWARDS\n"
               "assert DYNAMICS.names() == [] and 'progress' not in REWARDS, (DYNAMICS.names(), REWARDS.names())\n"
               "print(*sorted(m for m in sys.modules if m.startswith('pafl')))")
    assert r.returncode == 0, r.stderr
    assert r.stdout.split() == ["pafl", "pafl.registry"], r.stdout


def test_the_experiment_builder_loads_the_built_ins_and_plugins_it_builds_from():
    """In a fresh process, pafl.experiment alone builds a plugin's experiment (plugin reward terms) on a
    forest world with the pybullet name checked: the builder imported what it builds from."""
    r = _fresh("from pafl.compose import compose\nfrom pafl.experiment import build_env\n"
               "from pafl.registry import DYNAMICS, WORLDS\n"
               "env = build_env(compose(['experiment=altitude_hold', 'num_envs=2']))\n"
               "assert 'altitude' in [t[0] for t in env.rewards.terms]\n"
               "assert {'analytic', 'pybullet'} <= set(DYNAMICS.names()) and 'forest' in WORLDS\n")
    assert r.returncode == 0, r.stderr



# ---------------------------------------------------------------------- the one builder of config sections
def test_build_section_checks_the_section_less_what_pafl_provides(reg):
    section = {"name": "plain", "colour": "blue"}
    assert reg.build_section(section, "widget", size=4) == ("plain", 4, "blue")
    assert section == {"name": "plain", "colour": "blue"}  # the caller's section is not touched
    with pytest.raises(RegistryError, match=r"widget 'plain' has no parameter\(s\) \['size'\]; it takes: \['colour'\]"):
        reg.build_section({"name": "plain", "size": 2}, "widget", size=4)  # a provided name is not the section's
    with pytest.raises(RegistryError, match=r"no parameter\(s\) \['color'\]"):
        reg.check_section({"name": "plain", "color": "blue"}, "widget", provided=("size",))
    with pytest.raises(RegistryError, match="config 'widget' needs a 'name' key"):
        reg.build_section({"colour": "blue"}, "widget", size=1)


def test_a_missing_section_is_the_entry_none_and_key_may_be_another_name(reg):
    reg.register("none")(lambda: "nothing")
    assert reg.build_section(None, "widget") == "nothing"
    assert reg.build_section({"type": "plain", "colour": "x"}, "widget", key="type", size=1) == ("plain", 1, "x")


def test_from_section_is_strict_and_takes_the_dataclass_defaults():
    from dataclasses import dataclass

    from pafl.registry import check_keys, from_section

    @dataclass
    class Box:
        width: float = 1.0
        depth: float = 2.0
        count: int = 0

    assert from_section(Box, {"width": 3.0}, "box", count=5) == Box(3.0, 2.0, 5)
    assert from_section(Box, None, "box") == Box()
    with pytest.raises(ValueError, match=r"box: unknown key\(s\) \['count', 'hight'\]; allowed: \['depth', 'width'\]"):
        from_section(Box, {"hight": 1.0, "count": 2}, "box", ValueError, count=5)
    with pytest.raises(RegistryError, match=r"x: unknown key\(s\) \['b'\]; allowed: \['a'\]"):
        check_keys({"a": 1, "b": 2}, ("a",), "x")


def test_every_none_and_every_logger_is_a_registry_entry():
    from pafl.logging import runner_logger_cfg
    from pafl.registry import LOGGERS

    for kind in ("curriculum", "guard", "sensor", "encoder", "distiller", "student", "logger"):
        assert "none" in ALL[kind], kind
    assert set(LOGGERS.names()) >= {"none", "tensorboard", "wandb"}
    assert runner_logger_cfg({"type": "tensorboard"}) == "tensorboard"
    assert runner_logger_cfg(None) == {"class_name": "pafl.logging:NullWriter"}
    assert runner_logger_cfg({"type": "wandb", "project": "p"}) == {
        "class_name": "pafl.logging:PaflWandbWriter", "project_name": "p", "mode": "offline"}
    with pytest.raises(RegistryError, match=r"logger 'wandb' has no parameter\(s\) \['projet'\]"):
        runner_logger_cfg({"type": "wandb", "projet": "p"})


def test_a_misspelt_logger_key_fails_validation_before_training():
    import copy

    from pafl.experiment import check_root
    from tests.helpers import composed

    cfg = copy.deepcopy(composed("logger=wandb"))
    cfg["logger"]["projet"] = "x"
    with pytest.raises(RegistryError, match="projet"):
        check_root(cfg)


def test_section_defaults_live_in_one_place_and_match_the_yaml():
    """The dataclass-backed sections' defaults are what configs/ shows (train.label, student.collect.steps had
    drifted apart before)."""
    import dataclasses

    import yaml

    from pafl.experiment import EvalConfig, TrainConfig, eval_settings, train_settings
    from pafl.settings import CollectConfig
    from tests.helpers import CONFIGS, composed

    cfg = composed()
    assert dataclasses.asdict(train_settings(cfg)) == dataclasses.asdict(TrainConfig()) == cfg["train"]
    assert dataclasses.asdict(eval_settings(cfg)) == dataclasses.asdict(EvalConfig()) == cfg["eval"]
    for student in ("mlp", "gru"):
        collect = yaml.safe_load((CONFIGS / "student" / f"{student}.yaml").read_text())["collect"]
        assert dataclasses.asdict(CollectConfig()) == collect, student
