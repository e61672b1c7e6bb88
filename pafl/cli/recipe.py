"""``pafl-train recipe=<world>/<row> [hydra.run.dir=DIR] [overrides]``: train a recipe's stages in order.

Every stage's config is composed and checked before the first trains (a typo in the last stage stops the
recipe before hours of training). Each stage run trains in a process of its own into
``<DIR>/<stage>`` (default DIR: ``runs/recipe/<world>/<row>``), from the kept checkpoint of the stage it
resumes; a finished run leaves ``stage.json`` (its overrides, rule and kept checkpoint) and is skipped when
the recipe runs again with the same settings. The command line's overrides apply to every stage, after the
recipe's (a smoke run: ``num_envs=16 train.max_iterations=2``). The recipe format: :mod:`pafl.recipes`.
"""

from __future__ import annotations

import copy
import json
import multiprocessing
import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from hydra.errors import HydraException

from pafl.checkpoints import run_checkpoint, run_checkpoints
from pafl.cli.common import USER_ERRORS, close_progress_bars, compose, config_dir, report_error
from pafl.experiment import validate
from pafl.recipes import STAGE_FILE, Recipe, RecipeError, check_overrides, load_recipe, recipe_file
from pafl.signals import TrainingInterrupted
from pafl.training import make_stop_when, train
from pafl.vision.pipeline import check_vision_config, run_pipeline

DEFAULT_DIR = "runs/recipe"  # a recipe's run dir when the command line names none: runs/recipe/<world>/<row>
PROG = "pafl-train"


def parse_args(argv: Sequence[str]) -> tuple[str, Path | None, list[str]]:
    """``recipe=<name>``, the recipe's run dir (``hydra.run.dir=``, else None) and the other overrides."""
    names = [a.split("=", 1)[1] for a in argv if a.startswith("recipe=")]
    dirs = [a.split("=", 1)[1] for a in argv if a.startswith("hydra.run.dir=")]
    rest = [a for a in argv if not a.startswith(("recipe=", "hydra.run.dir="))]
    if len(names) != 1 or not names[0]:
        raise RecipeError(f"recipe=: name one recipe (recipe=<world>/<row>), got {names or 'none'}")
    if any(a.startswith("-") for a in rest):
        raise RecipeError(f"recipe={names[0]}: {[a for a in rest if a.startswith('-')]}: a recipe takes overrides "
                          "only (key=value); its stages run one after the other, not as a sweep")
    return names[0], Path(dirs[-1]) if dirs else None, list(check_overrides(rest, "the command line"))


def stage_configs(recipe: Recipe, extra: Sequence[str] = ()) -> dict[str, dict[str, Any]]:
    """Stage name -> the config its runs train (less ``train.resume``, set per run): composed and checked.

    Raises:
        RecipeError: an override Hydra cannot apply, or a config pafl refuses, naming the file and the stage.
    """
    out = {}
    for k, stage in enumerate(recipe.stages):
        where = f"{recipe.path}: stages[{k}] ({stage.name})"
        try:
            cfg = compose(recipe.stage_overrides(stage, extra))
        except HydraException as e:
            raise RecipeError(f"{where}.overrides: {' '.join(str(e).split())}") from None
        cfg["train"]["stop_when"] = copy.deepcopy(stage.stop_when)
        cfg["run_name"] = f"{recipe.name.replace('/', '_')}_{stage.name}"
        try:
            if recipe.command == "pafl-vision":
                check_vision_config(cfg)
            else:
                make_stop_when(cfg)
                validate(cfg)
        except (KeyError, ValueError, FileNotFoundError) as e:
            msg = e.args[0] if type(e) is KeyError and e.args else str(e)
            raise RecipeError(f"{where}: {' '.join(str(msg).split())}") from None
        out[stage.name] = cfg
    return out


def _train_child(cfg: dict[str, Any], run_dir: str) -> None:
    """One stage run, in a process of its own (a fresh torch, logger and signal state per stage)."""
    try:
        train(cfg, run_dir)
    except TrainingInterrupted as e:
        close_progress_bars()
        print(f"{PROG}: {e}", file=sys.stderr, flush=True)
        raise SystemExit(128 + e.signum) from None
    except USER_ERRORS as e:
        raise report_error(PROG, e) from None


def train_in_process(cfg: dict[str, Any], run_dir: Path) -> None:
    """Train one stage run in a spawned process; raises SystemExit with its code when it fails."""
    proc = multiprocessing.get_context("spawn").Process(target=_train_child, args=(cfg, str(run_dir)))
    proc.start()
    try:
        proc.join()
    except KeyboardInterrupt:  # the child got the signal too: let it save and leave
        proc.join()
    if proc.exitcode != 0:
        raise SystemExit(proc.exitcode if proc.exitcode and proc.exitcode > 0 else 1)


def distil_stage(cfg: dict[str, Any], run_dir: Path) -> Path:
    """A pafl-vision recipe's stage: the vision pipeline into ``run_dir``; returns the student's checkpoint."""
    results = run_pipeline(cfg, run_dir)
    print((run_dir / "table.md").read_text(), flush=True)
    return Path(results["student_checkpoint"])


def _finished(run_dir: Path, record: dict[str, Any], where: str) -> Path | None:
    """The kept checkpoint of a run that finished with these settings; None when the run has not started."""
    marker = run_dir / STAGE_FILE
    if marker.is_file():
        done = json.loads(marker.read_text())
        if {k: done.get(k) for k in ("overrides", "stop_when")} != {k: record[k] for k in ("overrides", "stop_when")}:
            raise RecipeError(f"{where}: {run_dir} was trained with other settings ({marker}); run the recipe into "
                              "another hydra.run.dir, or remove that dir to train the stage again")
        return run_dir / done["checkpoint"]
    if run_dir.is_dir() and run_checkpoints(run_dir):
        raise RecipeError(f"{where}: {run_dir} holds checkpoints but the run did not finish (no {STAGE_FILE}); "
                          "remove that dir to train the stage again")
    return None


def run_recipe(recipe: Recipe, run_dir: Path, extra: Sequence[str] = (),
               train_stage: Callable[[dict[str, Any], Path], Path | None] | None = None,
               configs: dict[str, dict[str, Any]] | None = None) -> Path:
    """Train every stage run of ``recipe`` not yet finished in ``run_dir``; returns the last run's dir.

    ``train_stage(cfg, run dir)`` runs one stage (default: a PPO run in a process of its own, or the vision pipeline
    for a pafl-vision recipe) and may return its kept checkpoint (None: the run dir's, as PPO keeps it).
    ``configs``: :func:`stage_configs`' result when the caller already composed and checked them."""
    if train_stage is None:
        train_stage = distil_stage if recipe.command == "pafl-vision" else train_in_process

    configs = configs if configs is not None else stage_configs(recipe, extra)
    kept: dict[str, Path] = {}  # stage -> its last run's kept checkpoint
    last = run_dir
    for k, stage in enumerate(recipe.stages):
        start = kept[stage.resume] if stage.resume is not None else None
        for run in stage.run_names():
            where = f"{recipe.path}: stages[{k}] ({stage.name})"
            last = run_dir / run
            record = {"recipe": str(recipe.path), "stage": stage.name, "run": run,
                      "overrides": recipe.stage_overrides(stage, extra), "stop_when": stage.stop_when,
                      "resume": str(start) if start is not None else None}
            done = _finished(last, record, where)
            if done is not None:
                print(f"{recipe.command}: {recipe.name}: {run} finished before ({done}); skipped", flush=True)
                start = done
                continue
            cfg = copy.deepcopy(configs[stage.name])
            cfg["train"]["resume"] = record["resume"]
            print(f"{recipe.command}: {recipe.name}: {run} into {last}"
                  + (f", from {start}" if start else ", from scratch"), flush=True)
            start = train_stage(cfg, last) or run_checkpoint(last)
            (last / STAGE_FILE).write_text(json.dumps({**record, "checkpoint": str(start.relative_to(last))},
                                                      indent=2))
        kept[stage.name] = start
    return last


def main(argv: Sequence[str], prog: str = PROG) -> None:
    """``<prog> recipe=<name> ...``: ``prog`` is the command the user ran (pafl-train, pafl-vision); a recipe of the
    other command is refused, naming the one to run."""
    try:
        name, run_dir, extra = parse_args(argv)
        recipe = load_recipe(recipe_file(name, config_dir()), name)
        if recipe.command != prog:
            raise RecipeError(f"recipe={name}: {recipe.path} is a {recipe.command} recipe (its command key): run "
                              f"`{recipe.command} recipe={name}`")
        run_dir = run_dir or Path(DEFAULT_DIR) / name
        last = run_recipe(recipe, run_dir, extra)
    except USER_ERRORS as e:
        raise report_error(prog, e) from None
    print(f"{prog}: recipe {name} done; its last run is {last}")

