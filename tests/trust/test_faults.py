"""Fault injection through the command lines (in-process where the message is the subject, as processes where a
kill or a signal is; tests/trust/util.py): a hostile checkpoint runs nothing in any of them, a run
killed while writing a checkpoint resumes losing at most ``save_interval`` iterations, SIGINT and SIGTERM
save the iteration in progress and close the logger with one line, a damaged newest checkpoint is skipped on
resume and refused by evaluation, and a damaged guiding-path cache is planned again."""

from __future__ import annotations

import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

import pytest
import torch

from pafl.checkpoints import load_checkpoint
from tests.trust.util import BIN, REPO, call, cli_env, error_lines, malicious_copy, train

KILL_AT_SAVE = """
import io, os, signal, sys, torch
k, seen, save = int(sys.argv[1]), [0], torch.save
def dying_save(obj, f, *a, **kw):  # the k-th runner checkpoint: write half of it, then SIGKILL this process
    if isinstance(obj, dict) and "actor_state_dict" in obj:
        seen[0] += 1
        if seen[0] == k:
            buf = io.BytesIO(); save(obj, buf, *a, **kw); data = buf.getvalue()
            f.write(data[: len(data) // 2]); f.flush(); os.kill(os.getpid(), signal.SIGKILL)
    return save(obj, f, *a, **kw)
torch.save = dying_save
from pafl.cli.train import main
sys.argv = ["pafl-train", *sys.argv[2:]]
main()
"""


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("trust") / "run"
    train(d.parent, d)
    return d


@pytest.fixture()
def hostile(tiny_run, tmp_path) -> tuple[Path, Path]:
    """A run dir whose newest checkpoint carries a payload, and the file the payload would create."""
    d, marker = tmp_path / "hostile", tmp_path / "payload_ran"
    shutil.copytree(tiny_run, d)
    malicious_copy(tiny_run / "model_1.pt", d / "model_1.pt", marker)
    return d, marker


def _refused(p: subprocess.CompletedProcess, marker: Path, f: Path) -> None:
    assert p.returncode != 0 and not marker.exists(), (p.returncode, p.stderr[-2000:])
    lines = error_lines(p.stderr)
    assert len(lines) == 1 and str(f) in lines[0] and "refused" in lines[0], p.stderr[-2000:]


def test_hostile_checkpoint_runs_nothing_in_eval(hostile, tmp_path):
    d, marker = hostile
    p = call([str(BIN / "pafl-eval"), str(d), "eval.runs_per_case=2", "--no-wandb"], cwd=tmp_path, check=False)
    _refused(p, marker, d / "model_1.pt")


def test_hostile_checkpoint_runs_nothing_on_resume(hostile, tmp_path):
    d, marker = hostile
    p = train(tmp_path, tmp_path / "resumed", f"train.resume={d}", check=False)
    _refused(p, marker, d / "model_1.pt")
    assert not (tmp_path / "resumed").exists()  # a failed start leaves no run dir


def test_hostile_teacher_runs_nothing_in_vision(tmp_path):
    teacher, marker = tmp_path / "teacher", tmp_path / "payload_ran"
    shutil.copytree(REPO / "assets" / "demo" / "columns_teacher", teacher)
    malicious_copy(REPO / "assets/demo/columns_teacher/model_500.pt", teacher / "model_500.pt", marker)
    p = call([str(BIN / "pafl-vision"), "experiment=vision_smoke", f"student.teacher={teacher / 'model_500.pt'}",
              f"hydra.run.dir={tmp_path / 'vision'}"], cwd=tmp_path, check=False)
    _refused(p, marker, teacher / "model_500.pt")


def test_hostile_student_runs_nothing_in_latency(tmp_path):
    from pafl.vision.student import KIND
    from tests.trust.util import Payload

    d, marker = tmp_path / "student", tmp_path / "payload_ran"
    d.mkdir()
    torch.save({"kind": KIND, "height": 48, "width": 64, "info": {"x": Payload(marker)}}, d / "model_0.pt")
    p = call([str(BIN / "pafl-latency"), str(d), "--calls", "1", "--warmup", "0"], cwd=tmp_path, check=False)
    _refused(p, marker, d / "model_0.pt")


@pytest.mark.parametrize("interval, kill_at", [(1, 2), (1, 3), (2, 3)])
def test_killed_during_a_save_resumes_losing_at_most_save_interval(tmp_path, interval, kill_at):
    """SIGKILL in the middle of writing the ``kill_at``-th checkpoint; every earlier one stays whole, no truncated
    ``model_<it>.pt`` is left, and the resume goes on from the newest whole one."""
    d = tmp_path / "killed"
    cmd = [str(BIN / "python"), "-c", KILL_AT_SAVE, str(kill_at), "experiment=columns_teacher", "logger=none",
           "num_envs=16", "algo.num_steps_per_env=8", "train.max_iterations=8", f"algo.save_interval={interval}",
           "train.validate_runs=0", f"hydra.run.dir={d}"]
    p = subprocess.run(cmd, cwd=tmp_path, env=cli_env(), capture_output=True, text=True, timeout=300)
    assert p.returncode == -signal.SIGKILL, p.stderr[-2000:]
    killed_it = (kill_at - 1) * interval  # the iteration whose checkpoint was being written
    saved = sorted(int(f.stem.split("_")[1]) for f in d.glob("model_*.pt"))
    assert saved == list(range(0, killed_it, interval))
    assert all(load_checkpoint(f)["iter"] == int(f.stem.split("_")[1]) for f in d.glob("model_*.pt"))
    r = tmp_path / "resumed"
    train(tmp_path, r, f"train.resume={d}", f"algo.save_interval={interval}")
    resumed_from = min(int(f.stem.split("_")[1]) for f in r.glob("model_*.pt"))
    assert resumed_from == saved[-1] and killed_it - resumed_from <= interval


def test_zero_byte_newest_checkpoint_is_skipped_on_resume_and_refused_by_eval(tiny_run, tmp_path):
    d = tmp_path / "damaged"
    shutil.copytree(tiny_run, d)
    (d / "model_1.pt").write_bytes(b"")  # what an interrupted plain torch.save used to leave
    p = train(tmp_path, tmp_path / "resumed", f"train.resume={d}")
    warn = [ln for ln in p.stderr.splitlines() if "warning" in ln and "checkpoint" in ln]
    assert len(warn) == 1 and str(d / "model_1.pt") in warn[0]  # one warning, about the damaged checkpoint
    assert (tmp_path / "resumed" / "model_0.pt").is_file()  # went on from model_0
    e = call([str(BIN / "pafl-eval"), str(d / "model_1.pt"), "--no-wandb"], cwd=tmp_path, check=False)
    assert e.returncode == 2 and error_lines(e.stderr) == [f"pafl-eval: error: checkpoint {d / 'model_1.pt'} is "
                                                           "empty (0 bytes): its write was cut short"]


@pytest.mark.parametrize("sig, logger", [(signal.SIGINT, "none"), (signal.SIGTERM, "tensorboard")])
def test_a_signal_saves_the_iteration_in_progress_and_closes_the_logger(tmp_path, sig, logger):
    d = tmp_path / "run"
    cmd = [str(BIN / "pafl-train"), "experiment=columns_teacher", f"logger={logger}", "num_envs=16",
           "algo.num_steps_per_env=8", "train.max_iterations=100000", "algo.save_interval=100000",
           "train.validate_runs=0", f"hydra.run.dir={d}"]
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=cli_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    deadline = time.time() + 120
    while not (d / "model_0.pt").is_file() and time.time() < deadline:  # iteration 0 saved: training runs
        time.sleep(0.2)
    time.sleep(1.0)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 128 + sig, err[-2000:]
    assert "Traceback" not in err and len(error_lines(err)) == 1, err[-2000:]
    last = max(int(m) for m in re.findall(r"Learning iteration (\d+)/", out))
    assert f"{signal.Signals(sig).name} received: stopped after iteration {last}" in err
    ckpt = d / f"model_{last}.pt"
    assert last >= 1 and load_checkpoint(ckpt)["iter"] == last  # nothing trained is lost
    if logger == "tensorboard":  # the writer was closed: the last iteration's scalars are on disk
        from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

        acc = EventAccumulator(str(d)).Reload()
        assert max(e.step for e in acc.Scalars("Loss/learning_rate")) == last


def test_a_damaged_path_cache_file_is_planned_again(tmp_path, monkeypatch, capfd):
    from pafl.path.prm import PRMConfig, cached_path
    from tests.helpers import shipped_world

    w = shipped_world("columns")
    first = cached_path(w, w.case(0), PRMConfig(), cache_dir=str(tmp_path))
    (f,) = (tmp_path / "paths").glob("*.pt")
    f.write_bytes(b"\x80\x04garbage")
    again = cached_path(w, w.case(0), PRMConfig(), cache_dir=str(tmp_path))
    err = capfd.readouterr().err
    assert f"guiding-path cache file {f} is damaged; planning the path again" in err and "checkpoint" not in err
    assert torch.allclose(again.vertices, first.vertices)
    assert load_checkpoint(f)["vertices"].shape == first.vertices.shape  # rewritten whole


def test_fuzzed_actions_keep_the_env_finite():
    """Random, huge, NaN and infinite actions through the Gymnasium view: every observation and reward stays
    finite, and the envs that met a non-finite action are reset and counted."""
    import numpy as np

    from pafl.env.gym_env import GymFlightEnv
    from pafl.experiment import build_env
    from tests.helpers import composed

    env = GymFlightEnv(build_env(composed("logger=none"), num_envs=16))
    env.reset(seed=0)
    g = np.random.default_rng(0)
    for _ in range(200):
        a = g.normal(0, 5, (16, 4)).astype(np.float32)
        a[g.random((16, 4)) < 0.05] = np.nan
        a[g.random((16, 4)) < 0.05] = np.inf
        a[g.random((16, 4)) < 0.05] = -1e30
        obs, rew, term, trunc, info = env.step(a)
        assert np.isfinite(obs).all() and np.isfinite(rew).all()
    assert env.env.nonfinite_resets > 0
