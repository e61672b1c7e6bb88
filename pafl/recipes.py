"""Training recipes: one YAML file per trained policy, an ordered list of stages.

A recipe (``configs/recipe/<world>/<row>.yaml``) names a base experiment and the overrides of every stage, then
its stages in order. Each stage adds its own Hydra overrides to those of the stage it resumes from (by default
the stage before), sets its stopping rule (``train.stop_when``) and how many times it runs; a stage after the
first starts from the kept checkpoint (``selection.json``'s choice, else the newest) of the stage it resumes,
and a stage run several times starts each run from the run before. ``pafl-train recipe=<world>/<row>`` runs it
(the ``pafl-train`` command); docs/configs.md, "Recipes".

This module reads and checks recipe files and says which overrides each stage composes; it composes nothing
itself (no Hydra here) and trains nothing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from pafl.registry import check_keys

RECIPE_KEYS = ("experiment", "overrides", "stages", "command")
# the command that runs a recipe: PPO stages (pafl-train), or one distillation by the vision pipeline (pafl-vision)
COMMANDS = ("pafl-train", "pafl-vision")
STAGE_KEYS = ("name", "overrides", "stop_when", "runs", "resume")
# keys a recipe sets through its own fields, never as an override: the stage chain owns resume and the rule
RESERVED_KEYS = ("train.resume", "train.stop_when", "experiment", "run_name", "hydra")
STAGE_FILE = "stage.json"  # written into a stage run's dir when it has finished (by pafl-train recipe=...)


class RecipeError(ValueError):
    """A recipe file that cannot be run; the message names the file and the key."""


@dataclass(frozen=True)
class Stage:
    """One stage of a recipe.

    Attributes:
        name: The stage's name, unique in its recipe; its run dir is ``<recipe dir>/<name>`` (``<name>1``,
            ``<name>2``, ... when it runs more than once).
        overrides: Hydra overrides added to those of the stage it resumes from.
        stop_when: ``train.stop_when`` of the stage (None: it trains its ``train.max_iterations``).
        runs: How many times it runs, each run from the run before.
        resume: The earlier stage whose kept checkpoint it starts from; None for the first stage (from scratch).
    """

    name: str
    overrides: tuple[str, ...]
    stop_when: Mapping[str, Any] | None
    runs: int
    resume: str | None

    def run_names(self) -> list[str]:
        """The names of this stage's run dirs, in the order they run."""
        return [self.name] if self.runs == 1 else [f"{self.name}{k + 1}" for k in range(self.runs)]


@dataclass(frozen=True)
class Recipe:
    """A recipe file, read and checked (:func:`load_recipe`)."""

    name: str
    path: Path
    experiment: tuple[str, ...]
    overrides: tuple[str, ...]
    stages: tuple[Stage, ...]
    command: str = "pafl-train"

    def stage(self, name: str) -> Stage:
        return next(s for s in self.stages if s.name == name)

    def lineage(self, stage: Stage) -> list[Stage]:
        """``stage`` and the stages it resumes from, the first stage first."""
        chain = [stage]
        while chain[0].resume is not None:
            chain.insert(0, self.stage(chain[0].resume))
        return chain

    def stage_overrides(self, stage: Stage, extra: Sequence[str] = ()) -> list[str]:
        """The Hydra overrides ``stage`` composes: the experiment, the recipe's overrides, those of every stage
        of its lineage in order, then ``extra`` (the command line's: they win)."""
        names = self.experiment[0] if len(self.experiment) == 1 else "[" + ",".join(self.experiment) + "]"
        out = [f"experiment={names}", *self.overrides]
        for s in self.lineage(stage):
            out += s.overrides
        return out + list(extra)


def recipe_file(name: str, config_dir: str | Path) -> Path:
    """``<config_dir>/recipe/<name>.yaml``, or ``name`` itself when it is a path to a YAML file."""
    p = Path(name)
    if p.suffix in (".yaml", ".yml") and p.is_file():
        return p
    root = Path(config_dir) / "recipe"
    f = root / f"{name}.yaml"
    if not f.is_file():
        found = sorted(str(q.relative_to(root).with_suffix("")) for q in root.rglob("*.yaml"))
        raise RecipeError(f"recipe={name}: no {f}; recipes here: {', '.join(found) or '(none)'}")
    return f


def check_overrides(overrides: Any, where: str) -> tuple[str, ...]:
    """A list of Hydra override strings that sets none of :data:`RESERVED_KEYS`."""
    if overrides is None:
        return ()
    if not isinstance(overrides, list) or not all(isinstance(o, str) for o in overrides):
        raise RecipeError(f"{where}: a list of Hydra overrides (key=value strings), not {overrides!r}")
    for o in overrides:
        key = o.split("=", 1)[0].lstrip("+~")
        for reserved in RESERVED_KEYS:
            if key == reserved or key.startswith(reserved + ".") or key.startswith(reserved + "/"):
                raise RecipeError(f"{where}: {o!r} sets {reserved}, which the recipe owns (experiment: the recipe's "
                                  "experiment key; train.stop_when: the stage's stop_when; train.resume: the stage "
                                  "chain; run_name and hydra: the recipe's run dir)")
    return tuple(overrides)


def _stage(raw: Any, k: int, before: Sequence[Stage], where: str) -> Stage:
    at = f"{where}: stages[{k}]"
    if not isinstance(raw, Mapping):
        raise RecipeError(f"{at}: a mapping with keys {list(STAGE_KEYS)}, not {raw!r}")
    check_keys(raw, STAGE_KEYS, at, RecipeError)
    name = raw.get("name")
    if not isinstance(name, str) or not name.isidentifier():
        raise RecipeError(f"{at}.name: a name of letters, digits and _ (it names the stage's run dir), not {name!r}")
    at = f"{where}: stages[{k}] ({name})"
    if any(s.name == name for s in before):
        raise RecipeError(f"{at}.name: another stage is named {name!r}")
    if "stop_when" not in raw:
        raise RecipeError(f"{at}.stop_when: missing; give the stage's rule ({{success: 0.95, checkpoints: 5}}) or "
                          "null (it trains its train.max_iterations)")
    stop_when = raw["stop_when"]
    if stop_when is not None and not isinstance(stop_when, Mapping):
        raise RecipeError(f"{at}.stop_when: a mapping (train.stop_when) or null, not {stop_when!r}")
    runs = raw.get("runs", 1)
    if not isinstance(runs, int) or isinstance(runs, bool) or runs < 1:
        raise RecipeError(f"{at}.runs: a whole number >= 1, not {runs!r}")
    resume = raw.get("resume", before[-1].name if before else None)
    if "resume" in raw and not any(s.name == resume for s in before):
        earlier = ", ".join(s.name for s in before) or "none: it is the first stage, which trains from scratch"
        raise RecipeError(f"{at}.resume: {resume!r} resumes from nothing: no earlier stage of that name "
                          f"(earlier stages: {earlier})")
    return Stage(name, check_overrides(raw.get("overrides"), f"{at}.overrides"),
                 dict(stop_when) if stop_when is not None else None, runs, resume)


def load_recipe(path: str | Path, name: str | None = None) -> Recipe:
    """Read and check a recipe file; every error names the file and the key.

    Raises:
        RecipeError: an unknown key, a stage without ``stop_when``, a stage that resumes from nothing, an override
            of a key the recipe owns (:data:`RESERVED_KEYS`), a bad value.
    """
    path = Path(path)
    where = str(path)
    try:
        raw = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as e:
        raise RecipeError(f"{where}: cannot read the recipe ({' '.join(str(e).split())})") from None
    if not isinstance(raw, Mapping):
        raise RecipeError(f"{where}: a mapping with keys {list(RECIPE_KEYS)}, not {type(raw).__name__}")
    check_keys(raw, RECIPE_KEYS, where, RecipeError)
    experiment = raw.get("experiment")
    experiment = [experiment] if isinstance(experiment, str) else experiment
    if not experiment or not isinstance(experiment, list) or not all(isinstance(e, str) for e in experiment):
        raise RecipeError(f"{where}: experiment: the base experiment's name (or a list of names), not "
                          f"{raw.get('experiment')!r}")
    stages_raw = raw.get("stages")
    if not isinstance(stages_raw, list) or not stages_raw:
        raise RecipeError(f"{where}: stages: a non-empty list of stages, not {stages_raw!r}")
    stages: list[Stage] = []
    for k, s in enumerate(stages_raw):
        stages.append(_stage(s, k, stages, where))
    command = raw.get("command", COMMANDS[0])
    if command not in COMMANDS:
        raise RecipeError(f"{where}: command: one of {list(COMMANDS)}, not {command!r}")
    if command == "pafl-vision" and (len(stages) != 1 or stages[0].stop_when is not None or stages[0].runs != 1):
        raise RecipeError(f"{where}: stages: a pafl-vision recipe is one distillation, one stage run once with "
                          "stop_when: null (the teacher it distils is named by student.teacher)")
    return Recipe(name or path.stem, path, tuple(experiment), check_overrides(raw.get("overrides"),
                                                                             f"{where}: overrides"), tuple(stages),
                  command)
