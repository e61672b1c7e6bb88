"""Scale-out end to end at toy budgets: a 2-job sweep through the submitit_local launcher, a 2-process gloo
training through torchrun, and the bad input that must stop either before work starts."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import torch

from tests.trust.util import call

BIN = Path(sys.executable).parent
REPO = Path(__file__).resolve().parents[2]
NUM_ENVS, STEPS, ITERS = 16, 8, 3
TINY = ["experiment=columns_teacher", "logger=none", f"num_envs={NUM_ENVS}", f"algo.num_steps_per_env={STEPS}",
        f"train.max_iterations={ITERS}", "algo.save_interval=1", "train.validate_runs=0"]


def run(cmd: list[str], cwd: Path, check: bool = True, **env) -> subprocess.CompletedProcess:
    env = {**os.environ, "WANDB_MODE": "offline", "PAFL_CONFIG_DIR": str(REPO / "configs"), "OMP_NUM_THREADS": "1",
           **env}
    with subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          start_new_session=True) as proc:  # its own process group: a timeout ends torchrun's workers
        try:
            out, err = proc.communicate(timeout=300)  # generous: a loaded machine starves nice 19
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            raise
    p = subprocess.CompletedProcess(cmd, proc.returncode, out, err)
    if check and p.returncode != 0:
        raise AssertionError(f"{cmd} failed ({p.returncode}):\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    return p


def test_submitit_local_sweep_runs_both_jobs(tmp_path):
    sweep = tmp_path / "sweep"
    run([str(BIN / "pafl-train"), "-m", "hydra/launcher=submitit_local", "hydra.launcher.cpus_per_task=1",
         "hydra.launcher.timeout_min=5", *TINY, "seed=0,1", f"hydra.sweep.dir={sweep}",
         "hydra.sweep.subdir=seed${seed}"], cwd=tmp_path, OMP_NUM_THREADS="")  # threads from cpus_per_task
    for seed in (0, 1):
        job = sweep / f"seed{seed}"
        assert sorted(p.name for p in job.glob("model_*.pt")) == [f"model_{i}.pt" for i in range(ITERS)]
        assert f"seed: {seed}\n" in (job / "config.yaml").read_text()
    a, b = (torch.load(sweep / f"seed{s}" / f"model_{ITERS - 1}.pt")["actor_state_dict"] for s in (0, 1))
    assert any(not torch.equal(a[k], b[k]) for k in a)  # two trainings, not one twice
    logs = list((sweep / ".submitit").rglob("*_log.out"))
    assert len(logs) == 2 and all("pafl-train: done" in f.read_text() for f in logs)
    assert all("pafl: this job runs torch on 1 thread(s) (LocalLauncher" in f.read_text() for f in logs)


def test_torchrun_two_gloo_processes_train_one_policy(tmp_path):
    d = tmp_path / "ddp"
    p = run([str(BIN / "torchrun"), "--nproc_per_node=2", "--standalone", str(BIN / "pafl-train"), *TINY,
             "train.validate_runs=2", "algo.save_interval=2", f"hydra.run.dir={d}"], cwd=tmp_path,
            TMPDIR=str(tmp_path))
    rec = json.loads((d / "distributed.json").read_text())
    assert rec["backend"] == "gloo" and rec["world_size"] == 2
    assert rec["max_parameter_spread"] == 0.0  # every parameter and normaliser buffer equal across ranks
    r0, r1 = rec["ranks"]
    assert r0["seed"] == 0 and r1["seed"] != r0["seed"] and r0["first_starts"] != r1["first_starts"]
    # rank 0 alone writes: one config, checkpoints, validation; rank 1's Hydra dir was temporary and is gone
    assert sorted(x.name for x in d.glob("model_*.pt")) == ["model_0.pt", f"model_{ITERS - 1}.pt"]
    assert [r["iteration"] for r in json.loads((d / "validation.json").read_text())] == [0, ITERS - 1]
    assert not list(tmp_path.glob("pafl-rank*")) and p.stdout.count("pafl-train: done") == 1
    # the effective batch: the normaliser counted every sample of both ranks (it all-reduces its statistics)
    ckpt = torch.load(d / f"model_{ITERS - 1}.pt")
    assert int(ckpt["actor_state_dict"]["obs_normalizer.count"]) == 2 * NUM_ENVS * STEPS * ITERS
    assert rec["samples_per_iteration"] == 2 * NUM_ENVS * STEPS


TORCHRUN_RANK0 = {"WORLD_SIZE": "2", "RANK": "0", "LOCAL_RANK": "0", "LOCAL_WORLD_SIZE": "2"}


@pytest.mark.parametrize(("cmd", "env", "message"), [
    (["-m", "hydra/launcher=ray", "seed=0,1"], {},
     "pafl-train: error: hydra/launcher=ray: the launcher plugin hydra-ray-launcher is not installed"),
    # rank 0 of `torchrun --nproc_per_node=2 --standalone pafl-train ...`: torchrun's variables, pafl-train's own
    # function (a real torchrun run is test_torchrun_two_gloo_processes_train_one_policy above)
    (["num_envs=15", "algo.num_steps_per_env=5"], TORCHRUN_RANK0,
     "pafl-train: error: num_envs=15 is per process under torchrun (WORLD_SIZE=2: 30 vehicles in all)"),
])
def test_bad_scale_out_input_is_one_message_before_work(tmp_path, cmd, env, message):
    p = call([str(BIN / "pafl-train"), *TINY, *cmd, f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path, check=False,
             **env)
    assert p.returncode != 0 and p.stderr.count(message) == 1, p.stderr[-2000:]
    assert "Learning iteration" not in p.stdout and not list(tmp_path.rglob("model_*.pt"))


@pytest.mark.skipif(torch.cuda.is_available(), reason="checks the message of a machine without CUDA")
def test_cuda_without_a_gpu_stops_before_training(tmp_path):
    """In-process (the CLI prints the same message as one line, exit 2: tests/test_cli.py)."""
    from pafl.cli.common import compose
    from pafl.training import train

    cfg = compose([*TINY, "device=cuda"])
    with pytest.raises(RuntimeError, match=r"device 'cuda' asked for, but no CUDA device is available"):
        train(cfg, tmp_path / "run")
    assert not list(tmp_path.rglob("model_*.pt"))
