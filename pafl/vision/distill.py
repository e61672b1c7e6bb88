"""Distillers (registry ``DISTILLERS``): teacher -> vision student.

Each entry is built from ``configs/distill/<name>.yaml`` and run with a :class:`DistillContext`; it
trains ``ctx.student`` in place and returns a history (one dict per round or iteration).

* ``bc``: behaviour cloning on the teacher-flown frames.
* ``dagger``: rounds of rollouts by the mixture ``β_i π* + (1 - β_i) π̂`` (per vehicle and step),
  ``β_i = β0 · decay^(i-1)`` for round ``i >= 1`` (round 0: the teacher-flown frames, β = 1), teacher
  labels, the aggregate of all rounds refit after each.
* ``rsl_distillation``: rsl-rl's ``DistillationRunner`` (the student flies, the teacher labels) with
  :class:`~pafl.vision.rsl_student.RslVisionStudent`.

The loss is the paper's ``‖a_teacher − a_student‖²`` with the teacher's action clipped to the env's
[-1, 1] (the env clips whatever it is given, so the excess carries no information).
"""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from tensordict import TensorDict

from pafl.eval.stats import wilson_interval
from pafl.registry import DISTILLERS
from pafl.vision.autoencoder import depth_to_input
from pafl.vision.data import FrameStore, collect
from pafl.vision.fit import FitConfig, fit_student
from pafl.vision.student import StudentPolicy, save_student


@dataclass
class DistillContext:
    """What a distiller works with.

    Attributes:
        teacher: obs -> ``(N, 4)`` deterministic teacher actions.
        teacher_checkpoint: the PPO checkpoint (rsl-rl's runner loads it itself).
        teacher_actor: the teacher run's ``algo.actor`` config (rsl-rl needs it to match exactly).
        student: encoder frozen, normaliser fitted; trained in place.
        store: the frame store; holds the teacher-flown round 0, distillers append to it.
        make_env: ``(num_envs, seed) -> env`` with the camera attached and no curriculum.
        num_envs: vehicles per collection env.
        run_dir: where a distiller may write (rsl-rl's logs).
        encoder_spec, image_hw: what :func:`save_student` needs.
        seed: base seed. progress: tqdm bars.
        action_noise: std of the noise on the teacher's flown actions in every collection (``student.collect``).
        validation_env: ``(runs, seed) -> env`` the student is validated in, alone, one episode per vehicle (None:
            ``make_env``): on a drawn world, the validation layouts (``world.splits.val``), never the training ones.
    """

    teacher: Callable[[TensorDict], torch.Tensor]
    teacher_checkpoint: Path
    teacher_actor: dict[str, Any]
    student: StudentPolicy
    store: FrameStore
    make_env: Callable[[int, int], Any]
    num_envs: int
    run_dir: Path
    encoder_spec: dict[str, Any]
    image_hw: tuple[int, int]
    seed: int = 0
    progress: bool = True
    action_noise: float = 0.0
    validation_env: Callable[[int, int], Any] | None = None
    _z: dict[str, torch.Tensor] = field(default_factory=dict)

    def embeddings(self, batch_size: int = 2048) -> torch.Tensor:
        """Raw z of every stored record (the encoder is frozen: computed once per shard)."""
        out = []
        for i, sh in enumerate(self.store.shards):
            if sh["name"] not in self._z:
                depth = torch.from_numpy(np.ascontiguousarray(self.store.load("depth", [i])))
                zs = [self.student.embed(depth_to_input(depth[j:j + batch_size], self.student.max_range))
                      for j in range(0, len(depth), batch_size)]
                self._z[sh["name"]] = torch.cat(zs)
            out.append(self._z[sh["name"]])
        return torch.cat(out)


def validate(ctx: DistillContext, runs: int, seed: int) -> tuple[float, int]:
    """Success rate of the student flying alone, one episode each of ``runs`` vehicles from the case start
    (its own seed, apart from the evaluation's; the same seed gives the same starts), and the flights flown
    (``ctx.validation_env`` may fly every case of its layouts: ``runs`` or a few more)."""
    from pafl.eval.flights import fly_case

    flights = fly_case((ctx.validation_env or ctx.make_env)(runs, seed), ctx.student.actor())
    return sum(f.success for f in flights) / max(1, len(flights)), len(flights)


def wilson95(successes: float, n: int) -> list[float]:
    """Wilson's 95 % interval of a success rate ``successes / n``: ``[low, high]``
    (:func:`pafl.eval.stats.wilson_interval` on the nearest whole count)."""
    return list(wilson_interval(round(successes), n))


def _fit(ctx: DistillContext, fit: FitConfig, seed: int) -> dict[str, Any]:
    out = fit_student(ctx.student, ctx.embeddings(), ctx.store, fit, seed)
    return {k: v for k, v in out.items() if k != "heldout_curve"} | {"heldout_curve": [round(v, 6) for v in
                                                                                         out["heldout_curve"]]}


@DISTILLERS.register("none")
def no_distiller() -> None:
    """No distillation (``distill=none``: runs without a vision student)."""
    return None


@DISTILLERS.register("bc")
class BehaviourCloning:
    """Behaviour cloning on teacher rollouts: the teacher-flown frames (plus ``extra_steps`` more).

    Args:
        epochs, batch_size, lr, weight_decay, lr_schedule, min_lr_ratio, holdout, patience: the fit
            (:class:`~pafl.vision.fit.FitConfig`).
        extra_steps: further teacher-flown control steps to collect first (0: round 0 only).
    """

    def __init__(self, epochs: int = 30, batch_size: int = 512, lr: float = 1e-3, weight_decay: float = 0.0,
                 lr_schedule: str = "cosine", min_lr_ratio: float = 0.05, holdout: float = 0.1, patience: int = 0,
                 extra_steps: int = 0) -> None:
        self.fit = FitConfig(int(epochs), int(batch_size), float(lr), float(weight_decay), str(lr_schedule),
                             float(min_lr_ratio), float(holdout), int(patience))
        self.extra_steps = int(extra_steps)

    def run(self, ctx: DistillContext) -> list[dict[str, Any]]:
        stats: dict[str, Any] = {}
        if self.extra_steps > 0:
            env = ctx.make_env(ctx.num_envs, ctx.seed + 1)
            stats = collect(env, ctx.teacher, ctx.store, self.extra_steps, meta={"round": 0, "beta": 1.0},
                            progress=ctx.progress, action_noise=ctx.action_noise)
        fit = _fit(ctx, self.fit, ctx.seed)
        print(f"bc: {len(ctx.store)} records, action mse {fit['train_mse']:.5f} (held-out {fit['heldout_mse']:.5f},"
              f" epoch {fit['best_epoch']})", flush=True)
        return [{"round": 0, "beta": 1.0, "records": len(ctx.store), "action_mse": fit["train_mse"], **fit, **stats}]


@DISTILLERS.register("dagger")
class DAgger:
    """DAgger: student-mixture rollouts, teacher labels, aggregated data, a decaying β.

    Args:
        rounds: rounds after the teacher-flown round 0.
        beta0, decay: ``β_i = beta0 · decay^(i-1)``, the share of teacher actions flown in round ``i``.
        steps_per_round: control steps collected per round (x the collection env's vehicles).
        epochs, batch_size, lr, weight_decay, lr_schedule, min_lr_ratio, holdout, patience: the fit after
            each round (and after round 0) on the aggregate (:class:`~pafl.vision.fit.FitConfig`).
        refit: ``warm`` (each round's fit starts from the last round's weights, a fresh optimiser) or
            ``scratch`` (re-initialised each round, as Ross et al.'s DAgger trains a new policy per round).
        validate_runs: after each fit, the student flies this many episodes alone, from the same starts
            every round (so rounds differ only by their weights); the best round's weights are kept
            (ties go to the later round). 0: the last round is kept.
    """

    def __init__(self, rounds: int = 6, beta0: float = 0.5, decay: float = 0.5, steps_per_round: int = 200,
                 epochs: int = 30, batch_size: int = 512, lr: float = 1e-3, weight_decay: float = 0.0,
                 lr_schedule: str = "cosine", min_lr_ratio: float = 0.05, holdout: float = 0.1, patience: int = 0,
                 refit: str = "warm", validate_runs: int = 64) -> None:
        if not (0.0 <= beta0 <= 1.0 and 0.0 <= decay <= 1.0):
            raise ValueError(f"dagger: beta0 and decay must lie in [0, 1] (got {beta0}, {decay})")
        if refit not in ("warm", "scratch"):
            raise ValueError(f"distill.refit: 'warm' or 'scratch' (got {refit!r})")
        self.rounds, self.beta0, self.decay = int(rounds), float(beta0), float(decay)
        self.steps_per_round = int(steps_per_round)
        self.fit = FitConfig(int(epochs), int(batch_size), float(lr), float(weight_decay), str(lr_schedule),
                             float(min_lr_ratio), float(holdout), int(patience))
        self.refit, self.validate_runs = refit, int(validate_runs)

    def betas(self) -> list[float]:
        """``[β_1, ..., β_rounds]``."""
        return [self.beta0 * self.decay ** (i - 1) for i in range(1, self.rounds + 1)]

    def _round(self, ctx: DistillContext, i: int, beta: float) -> dict[str, Any]:
        """Collect round ``i`` (not round 0: the pipeline's teacher frames), refit, validate: the history row."""
        stats: dict[str, Any] = {"beta": beta}
        if i > 0:
            env = ctx.make_env(ctx.num_envs, ctx.seed + 100 * i)
            g = torch.Generator(device=env.device).manual_seed(ctx.seed + i)
            stats = collect(env, ctx.teacher, ctx.store, self.steps_per_round, student=ctx.student.actor(),
                            beta=beta, generator=g, meta={"round": i, "beta": beta}, progress=ctx.progress,
                            action_noise=ctx.action_noise)
            if self.refit == "scratch":
                ctx.student.reset_head(ctx.seed + i)
        fit = _fit(ctx, self.fit, ctx.seed + i)
        row = {"round": i, **stats, "aggregate_records": len(ctx.store), "action_mse": fit["train_mse"], **fit}
        if self.validate_runs > 0:
            rate, flown = validate(ctx, self.validate_runs, ctx.seed + 500)
            row |= {"validation_success": rate, "validation_runs": flown,
                    "validation_ci95": wilson95(rate * flown, flown)}
        return row

    def run(self, ctx: DistillContext) -> list[dict[str, Any]]:
        history: list[dict[str, Any]] = []
        best: tuple[float, int, dict] | None = None
        for i, beta in enumerate([1.0, *self.betas()]):
            row = self._round(ctx, i, beta)
            msg = (f"dagger round {i}: beta {beta:.3f}, {len(ctx.store)} records, action mse {row['action_mse']:.5f}"
                   f" (held-out {row['heldout_mse']:.5f}, epoch {row['best_epoch']}/{row['epochs_run']})"
                   + (f", mixture rollouts {row['success_rate']:.2f} success over {row['episodes']} episodes"
                      if i > 0 else ""))
            if "validation_success" in row:
                msg += f", student alone {row['validation_success']:.2f} over {row['validation_runs']} runs"
                if best is None or row["validation_success"] >= best[0]:
                    best = (row["validation_success"], i, copy.deepcopy(ctx.student.state_dict()))
            history.append(row)
            print(msg, flush=True)
            write_validation(ctx.run_dir, history, None)
        if best is not None:
            ctx.student.load_state_dict(best[2])
            history.append({"round": self.rounds, "kept_round": best[1], "validation_success": best[0]})
            print(f"dagger: kept round {best[1]} (student alone {best[0]:.2f})", flush=True)
        write_validation(ctx.run_dir, history, best[1] if best is not None else None)
        return history


def write_validation(run_dir: Path, history: list[dict[str, Any]], kept: int | None) -> Path:
    """``<run_dir>/distill/validation.json``: each round's validation success (and its Wilson interval),
    held-out and training loss, and the spread (max − min, points) of the last three rounds' success."""
    rows = [{k: r.get(k) for k in ("round", "beta", "validation_success", "validation_runs", "validation_ci95",
                                   "heldout_mse", "train_mse", "best_epoch", "epochs_run", "aggregate_records")}
            for r in history if "kept_round" not in r]
    rates = [r["validation_success"] for r in rows if r["validation_success"] is not None]
    spread = 100.0 * (max(rates[-3:]) - min(rates[-3:])) if len(rates) >= 3 else None
    out = Path(run_dir) / "distill" / "validation.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps({"rounds": rows, "kept_round": kept, "last3_spread_points": spread}, indent=2))
    return out


@DISTILLERS.register("rsl_distillation")
class RslDistillation:
    """rsl-rl's DistillationRunner with the custom student :class:`~pafl.vision.rsl_student.RslVisionStudent`.

    Args:
        iterations: runner iterations (each ``num_envs x num_steps_per_env`` student-flown steps).
        num_steps_per_env, num_learning_epochs, gradient_length, learning_rate, max_grad_norm, loss_type:
            rsl-rl's ``Distillation`` settings.
        init_std: the fixed std of the student's exploration noise while collecting.
        bc_epochs: behaviour-cloning epochs on the teacher-flown frames before the runner (0: none).
    """

    def __init__(self, iterations: int = 50, num_steps_per_env: int = 32, num_learning_epochs: int = 1,
                 gradient_length: int = 8, learning_rate: float = 1e-3, max_grad_norm: float = 1.0,
                 loss_type: str = "mse", init_std: float = 0.05, bc_epochs: int = 10) -> None:
        self.iterations, self.bc_epochs, self.init_std = int(iterations), int(bc_epochs), float(init_std)
        self.algorithm = {"class_name": "Distillation", "num_learning_epochs": int(num_learning_epochs),
                          "gradient_length": int(gradient_length), "learning_rate": float(learning_rate),
                          "max_grad_norm": float(max_grad_norm), "loss_type": str(loss_type)}
        self.num_steps_per_env = int(num_steps_per_env)

    def runner_config(self, init_checkpoint: Path, teacher_actor: dict[str, Any],
                      recurrent: bool = False) -> dict[str, Any]:
        return {"num_steps_per_env": self.num_steps_per_env, "save_interval": max(1, self.iterations),
                "run_name": "rsl_distillation", "logger": "tensorboard",
                "obs_groups": {"student": ["depth", "student"], "teacher": ["teacher"]},
                "algorithm": copy.deepcopy(self.algorithm),
                "student": {"class_name": "pafl.vision.rsl_student:"
                                          + ("RslRecurrentVisionStudent" if recurrent else "RslVisionStudent"),
                            "init_checkpoint": str(init_checkpoint),
                            "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": self.init_std,
                                                 "std_type": "scalar", "learn_std": False}},
                "teacher": copy.deepcopy(teacher_actor)}

    def run(self, ctx: DistillContext) -> list[dict[str, Any]]:
        from pafl.runner import PaflDistillationRunner

        history: list[dict[str, Any]] = []
        if self.bc_epochs > 0:
            fit = _fit(ctx, FitConfig(epochs=self.bc_epochs), ctx.seed)
            history.append({"round": 0, "beta": 1.0, "records": len(ctx.store), "action_mse": fit["train_mse"], **fit})
        log_dir = ctx.run_dir / "rsl_distillation"
        init = save_student(ctx.student, log_dir / "init_student.pt", ctx.encoder_spec, *ctx.image_hw)
        env = ctx.make_env(ctx.num_envs, ctx.seed + 1)
        runner = PaflDistillationRunner(env, self.runner_config(init, ctx.teacher_actor, ctx.student.is_recurrent),
                                        log_dir=str(log_dir), device=str(env.device))
        runner.load(str(ctx.teacher_checkpoint), map_location=str(env.device))
        runner.learn(self.iterations)
        ctx.student.load_state_dict(runner.alg.get_policy().to_student().state_dict())
        history.append({"round": 1, "beta": 0.0, "iterations": self.iterations, "runner_dir": str(log_dir)})
        return history
