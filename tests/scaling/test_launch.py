"""pafl.cli.launch: launcher choice and plugin checks, threads per sweep job, torchrun's worker overrides, and
the documented SLURM launcher config."""

from __future__ import annotations

import pytest

from pafl.cli import launch
from tests.helpers import CONFIGS

JOBLIB = "hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher"
LOCAL = "hydra_plugins.hydra_submitit_launcher.submitit_launcher.LocalLauncher"
SLURM = "hydra_plugins.hydra_submitit_launcher.submitit_launcher.SlurmLauncher"
BASIC = "hydra._internal.core_plugins.basic_launcher.BasicLauncher"


def test_launcher_choice_takes_the_last_one():
    assert launch.launcher_choice(["seed=0,1", "hydra/launcher=basic", "hydra/launcher=joblib"]) == "joblib"
    assert launch.launcher_choice(["seed=0,1"]) is None


@pytest.mark.parametrize(("launcher", "cpus", "env", "threads"), [
    ({"_target_": JOBLIB, "n_jobs": -1}, 2, {}, 1),      # two workers on two cores: one thread each
    ({"_target_": JOBLIB, "n_jobs": 2}, 16, {}, 8),
    ({"_target_": JOBLIB, "n_jobs": 3}, 2, {}, 1),       # more jobs than cores: never 0
    ({"_target_": JOBLIB, "n_jobs": 2}, 16, {"OMP_NUM_THREADS": "3"}, 3),  # loky's (or the user's) setting wins
    ({"_target_": LOCAL, "cpus_per_task": None}, 16, {}, 1),  # every job at once
    ({"_target_": LOCAL, "cpus_per_task": 4}, 16, {}, 4),
    ({"_target_": SLURM, "cpus_per_task": None}, 64, {"SLURM_CPUS_PER_TASK": "6"}, 6),
    ({"_target_": BASIC}, 16, {}, None),                 # one job after another: torch's default
])
def test_threads_per_job(launcher, cpus, env, threads):
    assert launch.job_threads(launcher, cpus, env) == threads


def test_missing_plugin_is_one_line_naming_the_key_and_package(monkeypatch):
    monkeypatch.setattr(launch, "_installed", lambda module: "joblib" not in module)
    with pytest.raises(ValueError) as e:
        launch.check_launcher("joblib", CONFIGS)
    msg = str(e.value)
    assert msg.startswith("hydra/launcher=joblib: the launcher plugin hydra-joblib-launcher is not installed")
    assert "\n" not in msg and "available here: basic" in msg


def test_unknown_launcher_lists_what_is_available():
    with pytest.raises(ValueError, match=r"hydra/launcher=jobllib: no such launcher; available here: .*joblib"):
        launch.check_launcher("jobllib", CONFIGS)


def test_installed_and_shipped_launchers_pass():
    for name in ("basic", "joblib", "submitit_local", "submitit_slurm", "slurm", None):
        launch.check_launcher(name, CONFIGS)


def test_torchrun_rank_other_than_0_gets_a_temporary_run_dir(tmp_path, monkeypatch):
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    monkeypatch.setattr(launch.tempfile, "tempdir", None)  # re-read TMPDIR
    assert launch.torchrun_overrides(["seed=1"], {"WORLD_SIZE": "2", "RANK": "0"}) == []
    assert launch.torchrun_overrides(["seed=1"], {}) == []
    over = launch.torchrun_overrides(["seed=1"], {"WORLD_SIZE": "2", "RANK": "1"})
    assert "hydra.output_subdir=null" in over and "hydra/job_logging=disabled" in over
    run_dir = over[-1].split("=", 1)[1]
    assert launch.is_temporary_run_dir(run_dir) and run_dir.startswith(str(tmp_path))
    assert not launch.is_temporary_run_dir(tmp_path / "runs" / "x")


def test_multirun_under_torchrun_is_refused():
    with pytest.raises(ValueError, match="torchrun runs one data-parallel training: drop -m"):
        launch.torchrun_overrides(["-m", "seed=0,1"], {"WORLD_SIZE": "2", "RANK": "0"})


def test_slurm_launcher_config_composes_with_its_documented_keys():
    from hydra import compose, initialize_config_dir

    with initialize_config_dir(config_dir=str(CONFIGS), version_base="1.3"):
        c = compose("config", overrides=["hydra/launcher=slurm", "hydra.launcher.partition=gpu",
                                         "hydra.launcher.array_parallelism=4"], return_hydra_config=True)
    sl = c.hydra.launcher
    assert sl._target_ == SLURM
    assert (sl.partition, sl.array_parallelism, sl.gpus_per_node, sl.cpus_per_task) == ("gpu", 4, 1, 8)
    assert sl.timeout_min == 240 and launch.job_threads(sl, 64, {}) == 8


def test_sweep_overrides_share_the_cores_out():
    assert launch.sweep_overrides(None, 2) == [] and launch.sweep_overrides("basic", 2) == []
    assert launch.sweep_overrides("joblib", 2, cpus=2) == ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"]
    assert launch.sweep_overrides("joblib", 5, cpus=2) == ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"]
    assert launch.sweep_overrides("submitit_local", 2, cpus=16) == ["hydra/launcher=submitit_local",
                                                                    "hydra.launcher.cpus_per_task=8"]
    assert launch.sweep_overrides("slurm", 13) == ["hydra/launcher=slurm"]
