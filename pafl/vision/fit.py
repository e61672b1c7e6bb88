"""Fitting a student to the teacher's labels on stored records: a held-out split by vehicle, a decaying
learning rate, the best epoch on held-out loss (what ``bc`` and ``dagger`` share).

* **Held-out split.** The last ``holdout`` share of each collection's vehicles (``FrameStore.collections``)
  never enters training: their records are whole flights from other starts, so the held-out loss measures
  what a random split of neighbouring, nearly identical frames cannot.
* **Learning rate.** Adam at ``lr``; ``lr_schedule: cosine`` decays it to ``min_lr_ratio · lr`` over the fit's
  steps, so the weights a fit ends with are not a random point of constant-step SGD noise.
* **Best epoch.** After each epoch the held-out MSE is measured; the fit returns the weights of the best
  epoch (``patience`` > 0 also stops after that many epochs without improvement).

A feed-forward student trains on shuffled minibatches of records. A recurrent one
(``student.is_recurrent``) trains by truncated back-propagation through time: per collection, every
training vehicle's stream in windows of ``student.train_window`` steps, in time order, the hidden state
carried (detached) between windows and zeroed where an episode starts; collections in random order.
"""

from __future__ import annotations

import copy
import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import torch

from pafl.vision.data import FrameStore
from pafl.vision.student import StudentPolicy

SCHEDULES = ("cosine", "constant")


@dataclass(frozen=True)
class FitConfig:
    """How a student is fitted after each round (one place for the keys ``bc`` and ``dagger`` share).

    Attributes:
        epochs: passes over the training records. batch_size: records per step (feed-forward students).
        lr, weight_decay: Adam's. lr_schedule: ``cosine`` (to ``min_lr_ratio · lr``) or ``constant``.
        holdout: share of each collection's vehicles held out (0: none; the last epoch is kept).
        patience: stop after this many epochs without a better held-out loss (0: run every epoch).
    """

    epochs: int = 30
    batch_size: int = 512
    lr: float = 1e-3
    weight_decay: float = 0.0
    lr_schedule: str = "cosine"
    min_lr_ratio: float = 0.05
    holdout: float = 0.1
    patience: int = 0

    def __post_init__(self) -> None:
        if self.lr_schedule not in SCHEDULES:
            raise ValueError(f"distill.lr_schedule: '{self.lr_schedule}' is not one of {list(SCHEDULES)}")
        if not 0.0 <= self.holdout < 1.0:
            raise ValueError(f"distill.holdout: a share of vehicles in [0, 1) (got {self.holdout})")
        if self.epochs < 1 or self.batch_size < 1 or not 0.0 <= self.min_lr_ratio <= 1.0:
            raise ValueError(f"distill: epochs and batch_size >= 1, min_lr_ratio in [0, 1] (got {self.epochs}, "
                             f"{self.batch_size}, {self.min_lr_ratio})")


def split_vehicles(collections: list[np.ndarray], holdout: float) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """Each ``(T, n)`` collection -> its training columns and its held-out columns (the last
    ``round(holdout · n)`` vehicles, at least one where ``holdout`` > 0 and ``n`` > 1)."""
    train, held = [], []
    for c in collections:
        n = c.shape[1]
        k = 0 if holdout <= 0.0 or n < 2 else min(n - 1, max(1, round(holdout * n)))
        train.append(c[:, :n - k])
        held.append(c[:, n - k:])
    return train, held


def _schedule(opt: torch.optim.Optimizer, fit: FitConfig, total_steps: int):
    if fit.lr_schedule == "constant":
        return torch.optim.lr_scheduler.LambdaLR(opt, lambda k: 1.0)
    lo = fit.min_lr_ratio
    return torch.optim.lr_scheduler.LambdaLR(
        opt, lambda k: lo + (1.0 - lo) * 0.5 * (1.0 + math.cos(math.pi * min(k, total_steps) / max(1, total_steps))))


class _Data:
    """The store's z, state, clipped labels and episode starts, as tensors indexed by record."""

    def __init__(self, z: torch.Tensor, store: FrameStore) -> None:
        self.z = z
        self.state = torch.from_numpy(store.load("student"))
        self.target = torch.from_numpy(store.load("teacher_action")).clamp(-1.0, 1.0)
        self.done = torch.from_numpy(store.load("done").astype(bool))

    def starts(self, idx: np.ndarray) -> torch.Tensor:
        """``(T, B)`` record indices -> ``(T, B)`` bool: the record is an episode's first step (the collection's
        first step, or the step after a ``done``)."""
        s = torch.zeros(idx.shape, dtype=torch.bool)
        s[0] = True
        s[1:] = self.done[torch.from_numpy(idx[:-1])]
        return s


def _mse_records(student: StudentPolicy, data: _Data, idx: np.ndarray, batch: int = 8192) -> float:
    if idx.size == 0:
        return float("nan")
    with torch.no_grad():
        flat = torch.from_numpy(idx.reshape(-1))
        err = sum(float(torch.nn.functional.mse_loss(student.head(data.z[i], data.state[i]), data.target[i],
                                                     reduction="sum")) for i in flat.split(batch))
    return err / (4 * flat.numel())


def _mse_sequences(student: StudentPolicy, data: _Data, cols: list[np.ndarray]) -> float:
    err, count = 0.0, 0
    with torch.no_grad():
        for c in cols:
            if c.size == 0:
                continue
            i = torch.from_numpy(c)
            a, _ = student.sequence(data.z[i], data.state[i], data.starts(c))
            err += float(torch.nn.functional.mse_loss(a, data.target[i], reduction="sum"))
            count += 4 * c.size
    return err / count if count else float("nan")


def _epoch_records(student, data, train, fit, opt, sched, g) -> float:
    flat = torch.from_numpy(np.concatenate([c.reshape(-1) for c in train]))
    total = 0.0
    for idx in flat[torch.randperm(len(flat), generator=g)].split(fit.batch_size):
        loss = torch.nn.functional.mse_loss(student.head(data.z[idx], data.state[idx]), data.target[idx])
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        total += float(loss.detach()) * len(idx)
    return total / max(1, len(flat))


def _epoch_sequences(student, data, train, opt, sched, g) -> float:
    window, total, count = student.train_window, 0.0, 0
    for ci in torch.randperm(len(train), generator=g).tolist():
        c = train[ci]
        if c.size == 0:
            continue
        starts, h = data.starts(c), None
        for t0 in range(0, c.shape[0], window):
            i = torch.from_numpy(c[t0:t0 + window])
            a, h = student.sequence(data.z[i], data.state[i], starts[t0:t0 + window], h)
            h = h.detach()
            loss = torch.nn.functional.mse_loss(a, data.target[i])
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            total += float(loss.detach()) * i.numel()
            count += i.numel()
    return total / max(1, count)


def _steps_per_epoch(student: StudentPolicy, train: list[np.ndarray], batch_size: int) -> int:
    if student.is_recurrent:
        return sum(math.ceil(c.shape[0] / student.train_window) for c in train if c.size)
    return math.ceil(sum(c.size for c in train) / batch_size)


def fit_student(student: StudentPolicy, z: torch.Tensor, store: FrameStore, fit: FitConfig,
                seed: int = 0) -> dict[str, Any]:
    """Fit ``student``'s trainable layers to the clipped teacher labels of ``store``'s records.

    Args:
        z: raw embeddings ``(M, latent)`` of every stored record (the frozen encoder's).
        store: the records (state, labels, done) and their collections.
        fit: the settings. seed: the minibatch / collection order.

    Returns:
        ``train_mse`` (the kept epoch's mean training loss), ``heldout_mse`` (NaN without a split),
        ``best_epoch``, ``epochs_run``, ``train_records``, ``heldout_records``, ``heldout_curve`` (per epoch).
    """
    data = _Data(z, store)
    train, held = split_vehicles(store.collections(), fit.holdout)
    g = torch.Generator().manual_seed(seed)
    opt = torch.optim.Adam(student.trainable(), lr=fit.lr, weight_decay=fit.weight_decay)
    sched = _schedule(opt, fit, fit.epochs * _steps_per_epoch(student, train, fit.batch_size))
    has_held = any(c.size for c in held)
    best: tuple[float, int, float, dict] | None = None
    curve: list[float] = []
    epoch = 0
    for epoch in range(1, fit.epochs + 1):
        student.train()
        loss = (_epoch_sequences(student, data, train, opt, sched, g) if student.is_recurrent
                else _epoch_records(student, data, train, fit, opt, sched, g))
        student.eval()
        held_mse = (_mse_sequences(student, data, held) if student.is_recurrent
                    else _mse_records(student, data, np.concatenate([c.reshape(-1) for c in held]))) \
            if has_held else float("nan")
        curve.append(held_mse)
        if best is None or not has_held or held_mse < best[0]:
            best = (held_mse, epoch, loss, copy.deepcopy(student.state_dict()))
        elif fit.patience > 0 and epoch - best[1] >= fit.patience:
            break
    assert best is not None
    student.load_state_dict(best[3])
    student.eval()
    return {"train_mse": best[2], "heldout_mse": best[0], "best_epoch": best[1], "epochs_run": epoch,
            "train_records": int(sum(c.size for c in train)), "heldout_records": int(sum(c.size for c in held)),
            "heldout_curve": curve}


def fit_settings(fit: FitConfig) -> dict[str, Any]:
    return asdict(fit)
