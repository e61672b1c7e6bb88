"""Fitting a student: the held-out split by vehicle, the learning-rate schedule, the best epoch on held-out
loss, truncated BPTT for a recurrent student (a label that needs memory), the store's collection layout,
action noise on the teacher's flown actions, the per-round validation report."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from pafl.vision.autoencoder import PaperAutoencoder
from pafl.vision.data import FrameStore, collect, record_fields
from pafl.vision.distill import wilson95, write_validation
from pafl.vision.fit import FitConfig, _schedule, fit_student, split_vehicles
from pafl.vision.student import STATE_DIM, new_student
from tests.vision.conftest import TINY_SPEC


def test_split_holds_out_the_last_vehicles_of_each_collection():
    a, b = np.arange(12).reshape(3, 4), np.arange(12, 32).reshape(2, 10)
    train, held = split_vehicles([a, b], 0.25)
    assert [t.tolist() for t in train] == [a[:, :3].tolist(), b[:, :8].tolist()]  # round(1.0) = 1, round(2.5) = 2
    assert [h.tolist() for h in held] == [[[3], [7], [11]], b[:, 8:].tolist()]
    train, held = split_vehicles([a], 0.0)
    assert train[0].shape == (3, 4) and held[0].size == 0
    assert split_vehicles([np.arange(3).reshape(3, 1)], 0.5)[1][0].size == 0  # one vehicle: nothing held out


def test_cosine_schedule_and_bad_settings():
    p = torch.nn.Parameter(torch.zeros(1))
    opt = torch.optim.SGD([p], lr=1.0)
    sched = _schedule(opt, FitConfig(lr=1.0, min_lr_ratio=0.1), total_steps=4)
    lrs = []
    for _ in range(5):
        lrs.append(opt.param_groups[0]["lr"])
        opt.step()
        sched.step()
    # 0.1 + 0.9 * (1 + cos(pi k / 4)) / 2, k = 0..4
    assert np.allclose(lrs, [1.0, 0.1 + 0.9 * (1 + 2 ** -0.5) / 2, 0.55, 0.1 + 0.9 * (1 - 2 ** -0.5) / 2, 0.1])
    with pytest.raises(ValueError, match="lr_schedule"):
        FitConfig(lr_schedule="step")
    with pytest.raises(ValueError, match="holdout"):
        FitConfig(holdout=1.0)


def _memory_store(root, collections=2, steps=40, n=8, seed=0) -> tuple[FrameStore, torch.Tensor]:
    """Records whose label's first component is the *previous* step's v_x (0 at an episode's first step):
    only a student with memory can fit it. Vehicle 0's episode restarts at step 20 of each collection."""
    g = np.random.default_rng(seed)
    store = FrameStore.create(root, record_fields(12, 16))
    zs = []
    for c in range(collections):
        state = np.zeros((steps, n, STATE_DIM), np.float32)
        state[..., :3] = g.uniform(-1, 1, size=(steps, n, 3))
        done = np.zeros((steps, n), np.uint8)
        done[19, 0] = 1
        label = np.zeros((steps, n, 4), np.float32)
        label[1:, :, 0] = state[:-1, :, 0]
        label[20, 0, 0] = 0.0  # a new episode: nothing to remember
        arrays = {k: np.zeros((steps * n, *shape), dt) for k, (shape, dt) in store.fields.items()}
        arrays |= {"student": state.reshape(-1, STATE_DIM), "teacher_action": label.reshape(-1, 4),
                   "done": done.reshape(-1)}
        store.write_shard(arrays, {"round": c, "collection": c, "num_envs": n})
        zs.append(torch.zeros(steps * n, 8))
    return store, torch.cat(zs)


def test_gru_fits_what_needs_memory_and_the_mlp_cannot(tmp_path):
    store, z = _memory_store(tmp_path / "s")
    assert [c.shape for c in store.collections()] == [(40, 8), (40, 8)]
    ae = PaperAutoencoder(12, 16, **{k: v for k, v in TINY_SPEC.items() if k != "name"})
    fit = FitConfig(epochs=40, batch_size=64, lr=1e-2, holdout=0.25)
    torch.manual_seed(0)
    gru = new_student(ae, 10.0, (16,), "elu", name="gru", rnn_hidden_dim=16, train_window=8)
    mlp = new_student(ae, 10.0, (16,), "elu")
    out_gru, out_mlp = fit_student(gru, z, store, fit, seed=0), fit_student(mlp, z, store, fit, seed=0)
    assert out_gru["heldout_records"] == 2 * 40 * 2 and out_gru["train_records"] == 2 * 40 * 6
    # v_x ~ U(-1, 1) has variance 1/3: an MLP that cannot remember is left with ~1/3 / 4 per component
    assert out_mlp["heldout_mse"] > 0.06 and out_gru["heldout_mse"] < 0.3 * out_mlp["heldout_mse"]
    assert out_gru["heldout_mse"] == min(out_gru["heldout_curve"])  # the best epoch's weights are kept
    assert 1 <= out_gru["best_epoch"] <= out_gru["epochs_run"] == 40


def test_best_epoch_and_patience(tmp_path, tiny_student):
    store, z = _memory_store(tmp_path / "s", collections=1)
    student, _ = tiny_student
    out = fit_student(student, z, store, FitConfig(epochs=30, batch_size=32, lr=3e-2, holdout=0.25, patience=2), 1)
    curve = out["heldout_curve"]
    assert out["epochs_run"] == len(curve) and out["heldout_mse"] == min(curve) == curve[out["best_epoch"] - 1]
    assert out["epochs_run"] == 30 or out["epochs_run"] - out["best_epoch"] == 2  # stopped 2 epochs after the best


def test_collect_layout_noise_and_reset(tiny_env, tmp_path):
    store = FrameStore.create(tmp_path / "c", record_fields(12, 16))
    teacher = lambda obs: torch.full((obs.batch_size[0], 4), 0.5)  # noqa: E731
    resets = []

    class Student:
        def __call__(self, obs):
            return torch.full((obs.batch_size[0], 4), -0.25)

        def reset(self, done):
            resets.append(done.clone())

    g = torch.Generator().manual_seed(0)
    collect(tiny_env, teacher, store, 6, progress=False, shard_records=8, action_noise=0.1, generator=g)
    collect(tiny_env, teacher, store, 3, student=Student(), beta=0.0, progress=False)
    assert [s["collection"] for s in store.shards] == [0, 0, 0, 1] and store.shards[0]["num_envs"] == 4
    cols = store.collections()
    assert [c.shape for c in cols] == [(6, 4), (3, 4)] and cols[1][0].tolist() == [24, 25, 26, 27]
    flown, label = store.load("action")[:24], store.load("teacher_action")[:24]
    assert np.all(label == 0.5) and 0.05 < np.std(flown - label) < 0.15  # the label stays the clean action
    assert np.all(store.load("action")[24:] == -0.25) and len(resets) == 3 and resets[0].shape == (4,)


def test_validation_report_and_wilson(tmp_path):
    lo, hi = wilson95(45, 50)
    assert abs(lo - 0.7864) < 1e-3 and abs(hi - 0.9565) < 1e-3  # Wilson's interval of 90 % over 50
    assert wilson95(0, 10)[0] == 0.0 and wilson95(10, 10)[1] == pytest.approx(1.0)
    hist = [{"round": i, "beta": 0.5 ** i, "validation_success": v, "validation_runs": 64, "heldout_mse": 0.1}
            for i, v in enumerate([0.2, 0.9, 0.95, 0.875])]
    hist.append({"round": 3, "kept_round": 2, "validation_success": 0.95})
    report = json.loads(write_validation(tmp_path, hist, 2).read_text())
    assert [r["round"] for r in report["rounds"]] == [0, 1, 2, 3] and report["kept_round"] == 2
    assert report["last3_spread_points"] == pytest.approx(7.5)
