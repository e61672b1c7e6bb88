"""The sweeps pafl's own commands start: pafl-ablation's teachers and pafl-table1 --train go to one
``pafl-train -m`` on the launcher asked for, with the cores shared out; a missing plugin stops them first."""

from __future__ import annotations

import os

import pytest

from pafl.cli import ablation, table1
from pafl.cli.launch import sweep_overrides


@pytest.fixture
def commands(monkeypatch):
    seen = []
    monkeypatch.setattr(ablation.subprocess, "run", lambda cmd, check: seen.append(cmd))
    monkeypatch.setattr(table1.subprocess, "run", lambda cmd, check: seen.append(cmd))
    return seen


def test_ablation_teachers_sweep_on_joblib(commands, tmp_path):
    ablation.train_teachers(tmp_path, [*sweep_overrides("joblib", len(ablation.JOBS)), "num_envs=64"])
    (cmd,) = commands
    assert cmd[1:3] == ["-m", "experiment=racing_mw_nopa,racing_mw_teacher"]
    assert f"hydra.launcher.n_jobs={min(2, os.cpu_count())}" in cmd and "hydra/launcher=joblib" in cmd
    assert cmd[-1] == "num_envs=64"  # the user's overrides come last and win


def _fake_run(run, iterations=(25, 50), kept=None):
    """What a (mocked) pafl-train would have written: checkpoints and, with ``kept``, selection.json."""
    run.mkdir(parents=True)
    for it in iterations:
        (run / f"model_{it}.pt").write_bytes(b"")
    if kept is not None:
        (run / "selection.json").write_text(f'{{"checkpoint": "model_{kept}.pt"}}')


def _experiment_files(tmp_path, monkeypatch, *names):
    """A config dir holding (empty) experiment files of these names, as pafl's own."""
    from pafl.cli import common

    configs = tmp_path / "configs"
    (configs / "experiment").mkdir(parents=True)
    for name in names:
        (configs / "experiment" / f"{name}.yaml").write_text("")
    monkeypatch.setattr(common, "config_dir", lambda: str(configs))


def test_table1_retrain_is_one_sweep_whose_runs_the_table_reads(commands, tmp_path):
    manifest = {"columns": {"teacher_pa": "assets/columns_teacher", "state_nonpa": "assets/columns_nopa"},
                "racing_mw": {"state_nonpa": "assets/racing_mw_nopa", "teacher_pa": "assets/y",
                              "student_pa": "assets/x"}}
    train = tmp_path / "train"
    _fake_run(train / "columns_teacher_paths")
    _fake_run(train / "columns_nopa_paths")
    _fake_run(train / "racing_mw_nopa_miss", kept=25)
    _fake_run(train / "racing_mw_nopa_miss_fast", iterations=(75, 100))  # what the mocked second stage would write
    _fake_run(train / "racing_mw_teacher_focus")
    fresh = table1.retrain(manifest, tmp_path, launcher="submitit_local")
    sweep, mw_stage, mw_again, mw_pa_stage = commands
    assert "experiment=columns_teacher_paths,columns_nopa_paths,racing_mw_nopa_miss,racing_mw_teacher_focus" in sweep
    assert "hydra/launcher=submitit_local" in sweep
    assert f"hydra.sweep.dir={train}" in sweep and "hydra.sweep.subdir=${run_name}" in sweep
    # the Columns rows are one stage each (no later stage); Racing MW k_pa = 0's is the priced-miss chain: _fast
    # from the first run's kept (selected) checkpoint, then _again from the second's newest
    assert mw_stage[1:] == ["experiment=racing_mw_nopa_miss_fast",
                            f"train.resume={train / 'racing_mw_nopa_miss' / 'model_25.pt'}",
                            f"hydra.run.dir={train / 'racing_mw_nopa_miss_fast'}"]
    assert mw_again[1:] == ["experiment=racing_mw_nopa_miss_again",
                            f"train.resume={train / 'racing_mw_nopa_miss_fast' / 'model_100.pt'}",
                            f"hydra.run.dir={train / 'racing_mw_nopa_miss_again'}"]
    assert mw_pa_stage[1:] == ["experiment=racing_mw_teacher_focus_fast",  # the focused-start chain: no _stable
                               f"train.resume={train / 'racing_mw_teacher_focus' / 'model_50.pt'}",
                               f"hydra.run.dir={train / 'racing_mw_teacher_focus_fast'}"]
    assert fresh == {"columns": {"teacher_pa": train / "columns_teacher_paths",
                                 "state_nonpa": train / "columns_nopa_paths"},
                     "racing_mw": {"state_nonpa": train / "racing_mw_nopa_miss_again",
                                   "teacher_pa": train / "racing_mw_teacher_focus_fast", "student_pa": "assets/x"}}


def test_table1_later_stages_chain_stable_then_fast(commands, tmp_path, monkeypatch):
    _experiment_files(tmp_path, monkeypatch, "w_teacher_fast", "w_teacher_stable")
    train = tmp_path / "train"
    _fake_run(train / "w_teacher", kept=25)
    _fake_run(train / "w_teacher_stable", iterations=(75,))  # what the mocked second stage would have written
    out = table1._later_stages({"w": {"teacher_pa": train / "w_teacher"}}, tmp_path)
    stable, fast = commands
    assert stable[1:] == ["experiment=w_teacher_stable", f"train.resume={train / 'w_teacher' / 'model_25.pt'}",
                          f"hydra.run.dir={train / 'w_teacher_stable'}"]
    assert fast[1:] == ["experiment=w_teacher_fast", f"train.resume={train / 'w_teacher_stable' / 'model_75.pt'}",
                        f"hydra.run.dir={train / 'w_teacher_fast'}"]
    assert out == {"w": {"teacher_pa": train / "w_teacher_fast"}}


def test_ablation_with_a_missing_launcher_stops_before_training(commands, monkeypatch):
    from pafl.cli import launch

    monkeypatch.setattr(launch, "_installed", lambda module: False)
    with pytest.raises(SystemExit, match=r"--launcher joblib: hydra/launcher=joblib: the launcher plugin "
                                         r"hydra-joblib-launcher is not installed"):
        ablation.main(["--profile", "smoke", "--launcher", "joblib"])
    assert commands == []  # nothing was started


def test_table1_later_stages_run_a_repeated_stage_each_from_the_one_before(commands, tmp_path, monkeypatch):
    """The Office door-route chains ran their _again stage twice: --train does too, each from the run before."""
    _experiment_files(tmp_path, monkeypatch, "office_teacher_doors_fast", "office_teacher_doors_again")
    train = tmp_path / "train"
    _fake_run(train / "office_teacher_doors", iterations=(375,))
    _fake_run(train / "office_teacher_doors_fast", iterations=(674,))
    _fake_run(train / "office_teacher_doors_again1", iterations=(973,))
    out = table1._later_stages({"office": {"teacher_pa": train / "office_teacher_doors"}}, tmp_path)
    assert [c[1:] for c in commands] == [
        ["experiment=office_teacher_doors_fast", f"train.resume={train / 'office_teacher_doors' / 'model_375.pt'}",
         f"hydra.run.dir={train / 'office_teacher_doors_fast'}"],
        ["experiment=office_teacher_doors_again",
         f"train.resume={train / 'office_teacher_doors_fast' / 'model_674.pt'}",
         f"hydra.run.dir={train / 'office_teacher_doors_again1'}"],
        ["experiment=office_teacher_doors_again",
         f"train.resume={train / 'office_teacher_doors_again1' / 'model_973.pt'}",
         f"hydra.run.dir={train / 'office_teacher_doors_again2'}"]]
    assert out == {"office": {"teacher_pa": train / "office_teacher_doors_again2"}}
