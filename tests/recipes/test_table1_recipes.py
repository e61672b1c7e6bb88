"""Every Table I recipe composes, stage by stage, to exactly what the chain of experiment files it replaced composed
(``table1_chains.json``, written from those files before they left the tree), key by key; and every recipe in
``configs/recipe`` loads, composes and passes pafl's checks."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pafl.cli.common import compose, config_dir
from pafl.recipes import load_recipe, recipe_file

SNAPSHOT = json.loads((Path(__file__).with_name("table1_chains.json")).read_text())
CHAINS = SNAPSHOT["rows"]
IGNORED = ("run_name", "logger", "train.resume")  # set per run by the recipe runner, or where the run logs
RECIPES = sorted(str(p.relative_to(Path(config_dir()) / "recipe").with_suffix(""))
                 for p in (Path(config_dir()) / "recipe").rglob("*.yaml"))
MISSING = object()


def flat(d: dict, prefix: str = "") -> dict[str, object]:
    """Dotted key -> leaf value (mapping keys as strings: the JSON file's int keys are strings)."""
    out: dict[str, object] = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict) and v:
            out.update(flat(v, key + "."))
        else:
            out[key] = v
    return out


def stage_config(recipe, stage) -> dict:
    cfg = compose(recipe.stage_overrides(stage))
    cfg["train"]["stop_when"] = stage.stop_when
    return cfg


def ignored(key: str) -> bool:
    return any(key == k or key.startswith(k + ".") for k in IGNORED)


@pytest.mark.parametrize("row", sorted(CHAINS))
def test_recipe_composes_what_its_chain_composed(row):
    recipe = load_recipe(recipe_file(row, config_dir()), row)
    chain = CHAINS[row]
    assert [s.name for s in recipe.stages] and len(recipe.stages) == len(chain), row
    defaults, defaults_then = flat(compose([])), flat(SNAPSHOT["defaults"])
    for stage, (experiment, want) in zip(recipe.stages, chain):
        got, want = flat(stage_config(recipe, stage)), flat(json.loads(json.dumps(want)))
        diffs = {k: (want.get(k, MISSING), got.get(k, MISSING)) for k in set(got) | set(want)
                 if not ignored(k) and got.get(k, MISSING) != want.get(k, MISSING)
                 and not (k not in want and k in defaults)  # a key added to config.yaml since: not the recipe's
                 and not (k not in got and k in defaults_then and k not in defaults)}  # a key config.yaml dropped
        assert not diffs, f"{row} stage {stage.name} != {experiment}: {diffs}"


def test_office_again_runs_twice_as_shipped():
    stages = load_recipe(recipe_file("office/teacher_pa", config_dir())).stages
    assert [r for s in stages for r in s.run_names()] == ["routes", "fast", "again1", "again2"]


def test_every_table1_teacher_row_has_a_recipe():
    import yaml

    from pafl.cli.table1 import MANIFEST, TEACHER_POLICIES

    manifest = yaml.safe_load(Path(MANIFEST).read_text())
    rows = {f"{w}/{p}" for w, ps in manifest.items() for p in ps if p in TEACHER_POLICIES}
    assert rows and rows <= set(RECIPES)


DRAWN_RECIPES = ("forest", "rooms")  # configs/recipe/<family>/: teachers of drawn worlds (world=drawn_*)


@pytest.mark.parametrize("name", RECIPES)
def test_every_recipe_composes_and_passes_the_checks(name):
    from pafl.cli.recipe import stage_configs

    recipe = load_recipe(recipe_file(name, config_dir()), name)
    # a drawn world's recipe is checked on its first 2 layouts per split: its 512 training layouts would be planned
    # on a fresh machine (minutes) only to compose the same config
    small = ["world.splits.train=[0,2]", "world.splits.val=[100000,1]", "world.splits.test=[200000,1]"]
    configs = stage_configs(recipe, ["num_envs=4", *(small if name.split("/")[0] in DRAWN_RECIPES else [])])
    assert list(configs) == [s.name for s in recipe.stages]
