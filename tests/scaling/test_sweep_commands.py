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


def test_table1_retrain_is_one_sweep_whose_runs_the_table_reads(commands, tmp_path):
    manifest = {"columns": {"teacher_pa": "assets/columns_teacher"},
                "racing_mw": {"state_nonpa": "assets/racing_mw_nopa", "student_pa": "assets/x"}}
    first = tmp_path / "train" / "racing_mw_nopa"  # what the (mocked) sweep would have written
    first.mkdir(parents=True)
    for it in (25, 50):
        (first / f"model_{it}.pt").write_bytes(b"")
    (first / "selection.json").write_text('{"checkpoint": "model_25.pt"}')
    fresh = table1.retrain(manifest, tmp_path, launcher="submitit_local")
    sweep, stage = commands
    assert "experiment=columns_teacher,racing_mw_nopa" in sweep and "hydra/launcher=submitit_local" in sweep
    assert f"hydra.sweep.dir={tmp_path / 'train'}" in sweep and "hydra.sweep.subdir=${run_name}" in sweep
    # Racing MW's second stage trains on from the first run's kept (selected) checkpoint; Columns has none
    assert stage[1:] == ["experiment=racing_mw_nopa_stable", f"train.resume={first / 'model_25.pt'}",
                         f"hydra.run.dir={tmp_path / 'train' / 'racing_mw_nopa_stable'}"]
    assert fresh == {"columns": {"teacher_pa": tmp_path / "train" / "columns_teacher"},
                     "racing_mw": {"state_nonpa": tmp_path / "train" / "racing_mw_nopa_stable",
                                   "student_pa": "assets/x"}}


def test_ablation_with_a_missing_launcher_stops_before_training(commands, monkeypatch):
    from pafl.cli import launch

    monkeypatch.setattr(launch, "_installed", lambda module: False)
    with pytest.raises(SystemExit, match=r"--launcher joblib: hydra/launcher=joblib: the launcher plugin "
                                         r"hydra-joblib-launcher is not installed"):
        ablation.main(["--profile", "smoke", "--launcher", "joblib"])
    assert commands == []  # nothing was started
