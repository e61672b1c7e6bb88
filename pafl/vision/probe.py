"""Which information predicts a teacher's labels? An MLP probe per input set over a distillation run's records.

A vision student can only imitate what its inputs determine. :func:`probe_inputs` fits the same small MLP
(256 x 256 ELU, inputs normalised by the training records' statistics, the clipped teacher labels, MSE) to each
of several input sets of one :class:`~pafl.vision.data.FrameStore` (the records a ``pafl-vision`` run
aggregated over its DAgger rounds: the teacher's own states and the student's) and reports the held-out action
error of each, held out by vehicle as distillation holds out (:func:`pafl.vision.fit.split_vehicles`). For a
teacher observing ``perceive`` (with its path, :class:`pafl.env.observations.PerceiveObservation`) the sets are:

=======================  ==================================================================================
``teacher``              its whole observation (the probe's floor: the labels are a function of it)
``teacher_path``         its first 32 numbers: v, R(q), ω, last action, the route vectors and progress; no rays
``teacher_ranges``       v, R(q), ω, last action, the next target and the rays: the teacher without its path
``student_ranges``       the student's state (v, R(q), ω, last action, next target) and the teacher's rays:
                         a student that perceived what its teacher does, perfectly
``student``              the student's state alone: no vision at all
``student_route``        the student's state with its route (``route``, a floor plan's path; frames recorded
                         since it joined the state): what a student told the route knows without its camera
=======================  ==================================================================================

A vision student's own held-out error (``heldout_mse`` of its last DAgger round) sits beside these: near
``student_ranges``, its camera gives it what the rays give; far below ``teacher_path`` for every set without the
path, the teacher flies by the path more than by what it sees; far below ``student_route``, it must see.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import torch

from pafl.env.observations import PERCEIVE_OWN_DIM, PERCEIVE_PATH_DIM
from pafl.vision.data import FrameStore
from pafl.vision.fit import split_vehicles
from pafl.vision.student import STATE_DIM, STATE_LAYOUT

PATH_PART, OWN_PART = PERCEIVE_PATH_DIM, PERCEIVE_OWN_DIM  # where perceive's path part and rays begin
SETS = ("teacher", "teacher_path", "teacher_ranges", "student_ranges", "student", "student_route")


def input_sets(teacher: torch.Tensor, own: torch.Tensor, observation: Mapping[str, Any]) -> dict[str, torch.Tensor]:
    """The probe's input sets (module docstring) from the stored ``teacher`` and ``student`` fields
    (``student_route`` only where the frames hold the route)."""
    if observation.get("name") != "perceive" or observation.get("path", True) is not True \
            or int(observation.get("nearest", 0) or 0):
        raise ValueError(f"env.observation={dict(observation)!r}: the probe reads a teacher observing 'perceive' "
                         f"with its path and no nearest points")
    routed = own if own.shape[1] == STATE_DIM else None
    own = own[:, :STATE_LAYOUT["next_target"][1]]  # what a student knows without a floor plan (never its route)
    rays = teacher[:, PATH_PART:]
    sets = {"teacher": teacher, "teacher_path": teacher[:, :PATH_PART],
            "teacher_ranges": torch.cat((teacher[:, :OWN_PART], rays), 1),
            "student_ranges": torch.cat((own, rays), 1), "student": own}
    return sets if routed is None else {**sets, "student_route": routed}


def _fit(x: torch.Tensor, y: torch.Tensor, train: torch.Tensor, held: torch.Tensor, epochs: int, seed: int,
         batch: int = 512, lr: float = 1e-3) -> tuple[float, float]:
    g = torch.Generator().manual_seed(seed)
    torch.manual_seed(seed)
    mu, sd = x[train].mean(0), x[train].std(0).clamp_min(1e-3)
    x = (x - mu) / sd
    net = torch.nn.Sequential(torch.nn.Linear(x.shape[1], 256), torch.nn.ELU(), torch.nn.Linear(256, 256),
                              torch.nn.ELU(), torch.nn.Linear(256, y.shape[1]))
    opt = torch.optim.Adam(net.parameters(), lr=lr)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, epochs * (len(train) // batch + 1), eta_min=lr / 20)
    for _ in range(epochs):
        for i in train[torch.randperm(len(train), generator=g)].split(batch):
            loss = torch.nn.functional.mse_loss(net(x[i]), y[i])
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
    with torch.no_grad():
        return (float(torch.nn.functional.mse_loss(net(x[train]), y[train])),
                float(torch.nn.functional.mse_loss(net(x[held]), y[held])))


def probe_inputs(store: FrameStore, observation: Mapping[str, Any], sets: tuple[str, ...] | None = None,
                 epochs: int = 5, holdout: float = 0.1, seed: int = 0) -> dict[str, dict[str, float]]:
    """Per input set (None: every one the store's frames give): ``inputs`` (its width), ``train_mse`` and
    ``heldout_mse`` of the probe (module docstring)."""
    unknown = set(sets or ()) - set(SETS)
    if unknown or sets == ():
        raise ValueError(f"probe sets: unknown {sorted(unknown)} or none given; choose from {list(SETS)}")
    if epochs < 1:
        raise ValueError(f"probe epochs={epochs}: give >= 1")
    every = input_sets(torch.from_numpy(store.load("teacher")), torch.from_numpy(store.load("student")), observation)
    missing = set(sets or ()) - set(every)
    if missing:
        raise ValueError(f"probe sets {sorted(missing)}: {store.root}'s frames hold no route (recorded before it "
                         f"joined the student's state)")
    sets = tuple(every) if sets is None else sets
    y = torch.from_numpy(store.load("teacher_action")).clamp(-1.0, 1.0)
    train, held = split_vehicles(store.collections(), holdout)
    tr = torch.from_numpy(np.concatenate([c.reshape(-1) for c in train]))
    he = torch.from_numpy(np.concatenate([c.reshape(-1) for c in held]))
    if not len(he):
        raise ValueError(f"probe: holdout={holdout} holds no vehicle out of {store.root}")
    out = {}
    for name in sets:
        train_mse, held_mse = _fit(every[name], y, tr, he, epochs, seed)
        out[name] = {"inputs": int(every[name].shape[1]), "train_mse": train_mse, "heldout_mse": held_mse}
    return out
