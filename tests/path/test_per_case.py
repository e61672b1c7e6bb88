"""path.per_case: planner settings for one case over the section's, so each case of a world can have the route
whose plan flies fastest (pafl-paths); bad entries stop the run before training, naming the key."""

from __future__ import annotations

import copy

import pytest

from pafl.cli.evaluate import path_changes
from pafl.experiment import build_env, validate
from pafl.path.prm import PRMConfig, case_config
from pafl.registry import RegistryError
from pafl.validation import ConfigValueError
from tests.helpers import composed


def test_a_case_takes_its_fields_over_the_section():
    section = {"samples": 300, "seed": 0, "per_case": {2: {"samples": 1200}, "3": {"seed": 4}}}
    assert case_config(section, 0) == PRMConfig(samples=300, seed=0)
    assert case_config(section, 2) == PRMConfig(samples=1200, seed=0)
    assert case_config(section, 3) == PRMConfig(samples=300, seed=4)  # a YAML string key names the case too
    assert section["per_case"][2] == {"samples": 1200}  # the caller's mapping is not touched


def test_a_multi_case_env_plans_each_case_with_its_own_settings():
    """Case 2 with 1200 samples is the path a world-wide samples=1200 gives case 2; case 0 keeps the default's."""
    mixed = build_env(composed("world=columns", "env.cases=[0,2]", "path.per_case={2: {samples: 1200}}"), num_envs=2)
    default = build_env(composed("world=columns", "env.cases=[0,2]"), num_envs=2)
    dense = build_env(composed("world=columns", "env.cases=[0,2]", "path.samples=1200"), num_envs=2)
    assert mixed.path.paths[0].vertices.equal(default.path.paths[0].vertices)
    assert mixed.path.paths[1].vertices.equal(dense.path.paths[1].vertices)
    assert not mixed.path.paths[1].vertices.equal(default.path.paths[1].vertices)


@pytest.mark.parametrize(("per_case", "error", "match"), [
    ("{7: {samples: 1200}}", RegistryError, r"path\.per_case\.7: case 7 does not exist in world 'columns'"),
    ("{2: {samplez: 1200}}", RegistryError, r"path\.per_case\.2: unknown key\(s\) \['samplez'\]"),
    ("{2: {samples: -5}}", ConfigValueError, r"path\.per_case\.2\.samples=-5"),
    ("{2: 1200}", RegistryError, r"path\.per_case\.2=1200: give a mapping of path fields"),
    ("{x: {samples: 1200}}", RegistryError, r"path\.per_case\.x: 'x' is not a case index"),
])
def test_a_bad_entry_names_the_key_before_training(per_case, error, match):
    with pytest.raises(error, match=match):
        validate(composed("world=columns", "env.cases=all", f"path.per_case={per_case}"))


def test_the_teacher_warning_sees_per_case_changes_and_not_an_empty_one():
    trained = copy.deepcopy(composed("world=columns"))
    old = copy.deepcopy(trained)
    del old["path"]["per_case"]  # a run from before the key existed
    assert path_changes(old, trained) == []
    flown = copy.deepcopy(trained)
    flown["path"]["per_case"] = {2: {"samples": 1200}}
    assert path_changes(trained, flown) == ["path.per_case: None -> {2: {'samples': 1200}}"]
