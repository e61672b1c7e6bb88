"""Recipe files: bad input stops with one message naming the file and the key, before anything trains; the stage
chain resumes each stage from the kept checkpoint of the one before, runs a stage as often as it says, and skips
what finished; a smoke profile of one recipe runs end to end through ``pafl-train recipe=``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pafl.cli.recipe import parse_args, run_recipe
from pafl.recipes import RecipeError, load_recipe
from tests.trust.util import BIN, REPO, call

SMOKE = ["num_envs=16", "algo.num_steps_per_env=8", "algo.save_interval=1", "train.max_iterations=2",
         "train.validate_runs=2", "eval.cases=[0]", "logger=none"]  # tiny budgets: the smoke profile


def write(tmp_path: Path, text: str) -> Path:
    f = tmp_path / "recipe.yaml"
    f.write_text(text)
    return f


def test_an_unknown_stage_key_names_the_file_and_key(tmp_path):
    f = write(tmp_path, "experiment: columns_teacher\nstages:\n  - {name: a, stop_when: null, run: 2}\n")
    with pytest.raises(RecipeError, match=rf"^{f}: stages\[0\]: unknown key\(s\) \['run'\]; allowed: "):
        load_recipe(f)


def test_a_stage_that_resumes_from_nothing_names_the_file_and_key(tmp_path):
    f = write(tmp_path, "experiment: columns_teacher\nstages:\n  - {name: a, stop_when: null}\n"
                        "  - {name: b, stop_when: null, resume: fast}\n")
    with pytest.raises(RecipeError, match=rf"^{f}: stages\[1\] \(b\).resume: 'fast' resumes from nothing: no earlier "
                                          r"stage of that name \(earlier stages: a\)"):
        load_recipe(f)
    f = write(tmp_path, "experiment: columns_teacher\nstages:\n  - {name: a, stop_when: null, resume: a}\n")
    with pytest.raises(RecipeError, match=r"stages\[0\] \(a\).resume: 'a' resumes from nothing: .*first stage"):
        load_recipe(f)


@pytest.mark.parametrize("text, match", [
    ("experiment: columns_teacher\nstages: []\n", r": stages: a non-empty list"),
    ("experiment: columns_teacher\nstage: []\n", r": unknown key\(s\) \['stage'\]"),
    ("stages:\n  - {name: a, stop_when: null}\n", r": experiment: the base experiment's name"),
    ("experiment: x\nstages:\n  - {name: a}\n", r": stages\[0\] \(a\).stop_when: missing"),
    ("experiment: x\nstages:\n  - {name: a, stop_when: null, runs: 0}\n", r": stages\[0\] \(a\).runs: a whole number"),
    ("experiment: x\nstages:\n  - {name: a, stop_when: null, overrides: [train.resume=assets/x]}\n",
     r": stages\[0\] \(a\).overrides: 'train.resume=assets/x' sets train.resume"),
    ("experiment: x\nstages:\n  - {name: a, stop_when: null}\n  - {name: a, stop_when: null}\n",
     r": stages\[1\] \(a\).name: another stage is named 'a'"),
    ("experiment: x\ncommand: pafl-eval\nstages:\n  - {name: a, stop_when: null}\n",
     r": command: one of \['pafl-train', 'pafl-vision'\], not 'pafl-eval'"),
    ("experiment: x\ncommand: pafl-vision\nstages:\n  - {name: a, stop_when: null}\n  - {name: b, stop_when: null}\n",
     r": stages: a pafl-vision recipe is one distillation, one stage run once with stop_when: null"),
    ("experiment: x\ncommand: pafl-vision\nstages:\n  - {name: a, stop_when: {success: 0.9}}\n",
     r": stages: a pafl-vision recipe is one distillation"),
])
def test_other_bad_recipes_name_the_file_and_key(tmp_path, text, match):
    f = write(tmp_path, text)
    with pytest.raises(RecipeError, match=rf"^{f}{match}"):
        load_recipe(f)


def test_an_override_hydra_refuses_stops_before_any_stage_trains(tmp_path):
    f = write(tmp_path, "experiment: columns_teacher\nstages:\n  - {name: a, stop_when: null}\n"
                        "  - {name: b, stop_when: null, overrides: [reward.terms.tiem.weight=-1.5]}\n")
    trained = []
    with pytest.raises(RecipeError, match=rf"^{f}: stages\[1\] \(b\).overrides: Could not override "
                                          r"'reward.terms.tiem.weight'"):
        run_recipe(load_recipe(f), tmp_path / "run", train_stage=lambda cfg, d: trained.append(d))
    assert trained == []


def test_the_command_line_names_one_recipe_and_its_dir():
    assert parse_args(["recipe=office/teacher_pa", "hydra.run.dir=/tmp/x", "num_envs=8"]) == (
        "office/teacher_pa", Path("/tmp/x"), ["num_envs=8"])
    with pytest.raises(RecipeError, match="sets train.resume"):
        parse_args(["recipe=office/teacher_pa", "train.resume=assets/x"])
    with pytest.raises(RecipeError, match="not as a sweep"):
        parse_args(["recipe=office/teacher_pa", "-m"])


CHAIN = """experiment: columns_teacher
overrides: [seed=3]
stages:
  - {name: first, stop_when: {success: 0.9, checkpoints: 2}}
  - {name: fast, stop_when: null, overrides: [+reward.terms.time.weight=-1.5], runs: 2}
  - {name: last, stop_when: null, overrides: [reward.terms.time.weight=-3.0]}
"""


def fake_trainer(seen):
    """A stand-in for a stage's training: records its config, writes one checkpoint per run."""
    def train(cfg, run_dir):
        seen.append((run_dir.name, cfg["train"]["resume"], cfg["train"]["stop_when"],
                     (cfg["reward"]["terms"].get("time") or {}).get("weight"), cfg["seed"]))
        run_dir.mkdir(parents=True)
        (run_dir / f"model_{len(seen) * 10}.pt").write_bytes(b"")
    return train


def test_each_stage_resumes_the_kept_checkpoint_of_the_one_before_and_reruns_skip_it(tmp_path):
    recipe = load_recipe(write(tmp_path, CHAIN), "w/row")
    out, seen = tmp_path / "run", []
    last = run_recipe(recipe, out, ["num_envs=4"], train_stage=fake_trainer(seen))
    assert last == out / "last"
    assert seen == [("first", None, {"success": 0.9, "checkpoints": 2}, None, 3),
                    ("fast1", str(out / "first" / "model_10.pt"), None, -1.5, 3),
                    ("fast2", str(out / "fast1" / "model_20.pt"), None, -1.5, 3),
                    ("last", str(out / "fast2" / "model_30.pt"), None, -3.0, 3)]
    record = json.loads((out / "fast2" / "stage.json").read_text())
    assert record["checkpoint"] == "model_30.pt" and record["overrides"][-1] == "num_envs=4"
    seen.clear()
    assert run_recipe(recipe, out, ["num_envs=4"], train_stage=fake_trainer(seen)) == last
    assert seen == []  # every stage finished before: nothing trains again
    with pytest.raises(RecipeError, match=r"stages\[0\] \(first\): .* was trained with other settings"):
        run_recipe(recipe, out, ["num_envs=8"], train_stage=fake_trainer(seen))


def test_a_stage_cut_short_is_not_taken_for_finished(tmp_path):
    recipe = load_recipe(write(tmp_path, CHAIN), "w/row")
    out = tmp_path / "run"
    (out / "first").mkdir(parents=True)
    (out / "first" / "model_5.pt").write_bytes(b"")  # a run that saved a checkpoint, then stopped
    with pytest.raises(RecipeError, match=r"stages\[0\] \(first\): .* holds checkpoints but the run did not finish"):
        run_recipe(recipe, out, train_stage=fake_trainer([]))


def test_a_smoke_profile_of_a_table1_recipe_runs_end_to_end(tmp_path):
    """``pafl-train recipe=racing/state_nonpa`` at tiny budgets: both stages train, the second from the first's
    kept checkpoint; run again, both are skipped."""
    out = tmp_path / "recipe"
    cmd = [str(BIN / "pafl-train"), "recipe=racing/state_nonpa", f"hydra.run.dir={out}", *SMOKE]
    done = call(cmd, cwd=REPO)  # in-process; each stage trains in a process of its own (pafl.cli.recipe)
    first, fast = (json.loads((out / s / "stage.json").read_text()) for s in ("nopa", "fast"))
    assert first["resume"] is None and fast["resume"] == str(out / "nopa" / first["checkpoint"])
    assert (out / "fast" / fast["checkpoint"]).is_file()
    assert f"its last run is {out / 'fast'}" in done.stdout
    again = call(cmd, cwd=REPO)
    assert again.stdout.count("skipped") == 2, again.stderr[-3000:]


def test_pafl_train_names_a_missing_recipe_and_the_ones_there(tmp_path):
    done = call([str(BIN / "pafl-train"), "recipe=office/nope"], cwd=tmp_path, check=False)
    assert done.returncode == 2
    assert done.stderr.startswith("pafl-train: error: recipe=office/nope: no ") and "office/teacher_pa" in done.stderr


def test_table1_retrain_runs_each_teacher_rows_recipe_and_reads_its_last_run(tmp_path):
    from pafl.cli import table1

    manifest = {"racing": {"teacher_pa": "assets/a", "state_nonpa": "assets/b", "student_pa": "assets/c"}}
    seen = []
    fresh = table1.retrain(manifest, tmp_path, train_stage=fake_trainer(seen))
    train = tmp_path / "train" / "racing"
    assert [(name, resume) for name, resume, *_ in seen] == [
        ("pa", None), ("nopa", None), ("fast", str(train / "state_nonpa" / "nopa" / "model_20.pt"))]
    assert fresh == {"racing": {"teacher_pa": train / "teacher_pa" / "pa",
                                "state_nonpa": train / "state_nonpa" / "fast",
                                "student_pa": "assets/c"}}  # students are not retrained here


def test_each_command_runs_its_own_recipes_and_names_the_other(tmp_path, capsys):
    from pafl.cli.recipe import main

    with pytest.raises(SystemExit):
        main(["recipe=rooms/student_pa"])  # pafl-train on a student's recipe
    err = capsys.readouterr().err
    assert "is a pafl-vision recipe (its command key): run `pafl-vision recipe=rooms/student_pa`" in err
    with pytest.raises(SystemExit):
        main(["recipe=rooms/teacher_pa"], prog="pafl-vision")
    err = capsys.readouterr().err
    assert "is a pafl-train recipe (its command key): run `pafl-train recipe=rooms/teacher_pa`" in err


def test_a_vision_recipe_keeps_the_students_checkpoint(tmp_path):
    """A pafl-vision stage returns the student's checkpoint (under student/): stage.json names it, a rerun skips."""
    f = write(tmp_path, "experiment: drawn_student\ncommand: pafl-vision\n"
                        "stages:\n  - {name: distill, stop_when: null}\n")
    recipe, seen = load_recipe(f, "rooms/s"), []

    def distil(cfg, run_dir):
        seen.append(cfg["student"]["teacher"])
        (run_dir / "student").mkdir(parents=True)
        (run_dir / "student" / "model_9.pt").write_bytes(b"")
        return run_dir / "student" / "model_9.pt"

    small = ["world.splits.train=[0,2]", "world.splits.val=[100000,1]", "world.splits.test=[200000,1]"]
    run_recipe(recipe, tmp_path / "run", small, train_stage=distil)
    assert json.loads((tmp_path / "run" / "distill" / "stage.json").read_text())["checkpoint"] == "student/model_9.pt"
    run_recipe(recipe, tmp_path / "run", small, train_stage=distil)
    assert len(seen) == 1
