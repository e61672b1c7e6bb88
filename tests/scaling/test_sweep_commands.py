"""The sweeps pafl's own commands start: pafl-ablation's teachers go to one ``pafl-train -m`` on the launcher
asked for, with the cores shared out; a missing plugin stops them first. (pafl-table1 --train runs the rows'
recipes: tests/recipes.)"""

from __future__ import annotations

import os

import pytest

from pafl.cli import ablation
from pafl.cli.launch import sweep_overrides


@pytest.fixture
def commands(monkeypatch):
    seen = []
    monkeypatch.setattr(ablation.subprocess, "run", lambda cmd, check: seen.append(cmd))
    return seen


def test_ablation_teachers_sweep_on_joblib(commands, tmp_path):
    ablation.train_teachers(tmp_path, [*sweep_overrides("joblib", len(ablation.JOBS)), "num_envs=64"])
    (cmd,) = commands
    assert cmd[1:3] == ["-m", "experiment=racing_mw_nopa,racing_mw_teacher"]
    assert f"hydra.launcher.n_jobs={min(2, os.cpu_count())}" in cmd and "hydra/launcher=joblib" in cmd
    assert cmd[-1] == "num_envs=64"  # the user's overrides come last and win


def test_ablation_with_a_missing_launcher_stops_before_training(commands, monkeypatch):
    from pafl.cli import launch

    monkeypatch.setattr(launch, "_installed", lambda module: False)
    with pytest.raises(SystemExit, match=r"--launcher joblib: hydra/launcher=joblib: the launcher plugin "
                                         r"hydra-joblib-launcher is not installed"):
        ablation.main(["--profile", "smoke", "--launcher", "joblib"])
    assert commands == []  # nothing was started
