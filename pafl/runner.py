"""pafl's rsl-rl runner: :class:`OnPolicyRunner` plus deterministic validation at every checkpoint.

rsl-rl logs the *stochastic* policy's episodes; what evaluation flies is the deterministic mean. The two
can differ a lot between neighbouring checkpoints (docs/results.md), so every time the runner saves a
checkpoint, :class:`PaflRunner` flies the deterministic policy on fixed validation starts and logs
``Eval/success_rate``, ``Eval/time_mean_s`` (and per case ``Eval/success_case<c>``) to the run's writer
(wandb and tensorboard alike), and appends the record to ``<run dir>/validation.json``.

It also anneals PPO's trust region (``train.anneal``): the adaptive schedule's ``desired_kl`` shrinks
geometrically and the entropy bonus linearly towards their final values over a number of iterations, so
that late updates are small and neighbouring checkpoints fly alike (``Train/desired_kl`` is logged).

With a stopping rule (``train.stop_when``, :class:`StopWhen`) training ends by itself once the last few
validated checkpoints all reach a success rate (the newest on every case), and writes ``<run dir>/stopped.json`` (the
iteration, the wall time since training started): "trains to the bar in N minutes" is one command.

Checkpoints are read as weights only and written atomically (:class:`pafl.checkpoints.SafeCheckpoints`); they
carry the curriculum's and case sampler's state, which a resume takes back. SIGINT or SIGTERM during
:meth:`PaflRunner.learn` stops after the current iteration, saves, closes the logger and raises
:class:`pafl.signals.TrainingInterrupted`.

On the CPU it runs rsl-rl's PPO with the speed-ups of :mod:`pafl.speed` that change no number (the heap kept for
large temporaries, minibatches gathered by ``index_select``); ``tests/test_speed.py`` holds the weights it trains
equal, bit for bit, to those of rsl-rl's own storage.
"""

from __future__ import annotations

import copy
import json
import os
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from rsl_rl.runners import DistillationRunner, OnPolicyRunner

from pafl.checkpoints import SafeCheckpoints
from pafl.distributed import init_cpu_process_group, world_from_env
from pafl.logging import runner_logger_cfg
from pafl.signals import StopOnSignal, StopRequested, TrainingInterrupted
from pafl.speed import keep_heap, use_gather_storage

VALIDATION_FILE = "validation.json"
STOPPED_FILE = "stopped.json"

# (policy) -> {"success_rate": float, "time_mean_s": float | None, "cases": {case: success_rate}}
Validator = Callable[[Callable[[Any], Any]], dict[str, Any]]


class Anneal:
    """PPO's step size over training: ``desired_kl`` from the algorithm's value to ``desired_kl`` geometrically,
    ``entropy_coef`` to ``entropy_coef`` linearly, over ``iterations`` (then held).

    Args:
        iterations: length of the schedule, in PPO iterations from iteration 0 (``restart``: from the iteration
            the run starts at).
        desired_kl: final KL target of the adaptive learning-rate schedule (None: unchanged).
        entropy_coef: final entropy bonus (None: unchanged).
        restart: a resumed run anneals over its own iterations, from the algorithm's settings again, instead of
            going on where the schedule stood at the resumed iteration (past its end, for a run resumed from a
            finished one: every update at the final KL target, no entropy bonus).
    """

    def __init__(self, iterations: int, desired_kl: float | None = None, entropy_coef: float | None = None,
                 restart: bool = False):
        if iterations < 1:
            raise ValueError(f"train.anneal.iterations={iterations} must be >= 1")
        if desired_kl is not None and desired_kl <= 0:
            raise ValueError(f"train.anneal.desired_kl={desired_kl} must be positive")
        if entropy_coef is not None and entropy_coef < 0:
            raise ValueError(f"train.anneal.entropy_coef={entropy_coef} must be >= 0")
        self.iterations, self.kl_end, self.ent_end = iterations, desired_kl, entropy_coef
        self.restart, self.origin = restart, 0

    def start_from(self, alg) -> None:
        self.kl_start, self.ent_start = alg.desired_kl, alg.entropy_coef

    def begin(self, it: int) -> None:
        """Training starts (or resumes) at iteration ``it``: with ``restart`` the schedule counts from there."""
        if self.restart:
            self.origin = it

    def apply(self, alg, it: int) -> None:
        f = min(1.0, max(0.0, (it - self.origin) / self.iterations))
        if self.kl_end is not None and self.kl_start:
            alg.desired_kl = self.kl_start * (self.kl_end / self.kl_start) ** f
        if self.ent_end is not None:
            alg.entropy_coef = self.ent_start + (self.ent_end - self.ent_start) * f


class SafeOnPolicyRunner(SafeCheckpoints, OnPolicyRunner):
    """rsl-rl's on-policy runner with weights-only loads and atomic saves (what evaluation loads through)."""


class PaflDistillationRunner(SafeCheckpoints, DistillationRunner):
    """rsl-rl's distillation runner with weights-only loads (the teacher checkpoint) and atomic saves."""


class StopWhen:
    """Stop training once the last ``checkpoints`` validations each reach ``success`` overall and the newest
    reaches it on every validated case: Table I's bar read on validation starts (the kept checkpoint >= the
    rate on each case, its neighbours within ``1 - success`` of it). Asking every case of every one of the
    last checkpoints instead is a much stricter rule than the bar: at a true 97 % per case, 20 flights per
    case, 4 cases and 5 checkpoints it passes about 1 time in 12.

    With ``time_over_pmm``, the newest must also fly every case in at most that multiple of the case's PMM
    bound (mean over its successful validation flights; the record's ``case_time_over_pmm``): Table I's time bar
    (1.25) read the same way.

    Args:
        success: the success rate to reach, in (0, 1].
        checkpoints: how many consecutive validated checkpoints must reach it overall (>= 1).
        time_over_pmm: the largest mean flight time per case over its PMM bound (> 1), or None: no time bar.
    """

    def __init__(self, success: float, checkpoints: int = 5, time_over_pmm: float | None = None):
        if not 0.0 < success <= 1.0:
            raise ValueError(f"train.stop_when.success={success} must be in (0, 1]")
        if checkpoints < 1:
            raise ValueError(f"train.stop_when.checkpoints={checkpoints} must be >= 1")
        if time_over_pmm is not None and not time_over_pmm > 1.0:
            raise ValueError(f"train.stop_when.time_over_pmm={time_over_pmm} must be > 1 (the PMM bound is a lower "
                             "bound on the flight time) or null")
        self.success, self.checkpoints = float(success), int(checkpoints)
        self.time_over_pmm = None if time_over_pmm is None else float(time_over_pmm)

    def reached(self, history: list[dict[str, Any]]) -> bool:
        """Whether the newest ``checkpoints`` records of a validation history (by iteration) all reach the rate
        overall and the newest of them on each of its cases (and, with ``time_over_pmm``, flies each fast enough)."""
        recs = sorted(history, key=lambda r: r["iteration"])[-self.checkpoints:]
        return (len(recs) == self.checkpoints and all(r["success_rate"] >= self.success for r in recs)
                and worst_case(recs[-1]) >= self.success and self._fast_enough(recs[-1]))

    def _fast_enough(self, record: dict[str, Any]) -> bool:
        if self.time_over_pmm is None:
            return True
        ratios = record.get("case_time_over_pmm")
        if not ratios:
            raise ValueError("train.stop_when.time_over_pmm: the validation record has no case_time_over_pmm "
                             "(a history written before it was recorded)")
        return all(r is not None and r <= self.time_over_pmm for r in ratios.values())

    def first_reached(self, history: list[dict[str, Any]]) -> int | None:
        """The first iteration of a whole validation history at which the rule holds (None: never): where a run
        trained on past it would have stopped."""
        recs = sorted(history, key=lambda r: r["iteration"])
        return next((recs[i]["iteration"] for i in range(len(recs)) if self.reached(recs[:i + 1])), None)

    def as_dict(self) -> dict[str, Any]:
        out = {"success": self.success, "checkpoints": self.checkpoints}
        if self.time_over_pmm is not None:
            out["time_over_pmm"] = self.time_over_pmm
        return out

    def describe(self) -> str:
        time = (f", each case in <= {self.time_over_pmm:g} x its PMM bound" if self.time_over_pmm is not None
                else "")
        return (f"the last {self.checkpoints} checkpoints validated >= {100 * self.success:g} %, the newest on "
                f"every case{time}")


def worst_case(record: dict[str, Any]) -> float:
    """A validation record's worst case (its overall success where it has no cases)."""
    cases = record.get("cases") or {}
    return min(cases.values()) if cases else float(record["success_rate"])


class _Reached(Exception):
    """Raised out of rsl-rl's loop by :meth:`PaflRunner.save` when the stopping rule is met at ``iteration``."""

    def __init__(self, iteration: int) -> None:
        super().__init__(iteration)
        self.iteration = iteration


class PaflRunner(SafeOnPolicyRunner):
    """rsl-rl's on-policy runner with a validation hook on every save, the env's curriculum state in each
    checkpoint, and a clean stop on SIGINT/SIGTERM.

    Args:
        validator: flies a deterministic policy and scores it (:func:`pafl.training.make_validator`);
            None validates nothing.
        anneal: PPO step-size schedule (:class:`Anneal`); None keeps the algorithm's settings.
        stop_when: stopping rule on the validation history (:class:`StopWhen`); None trains every iteration.
        resume_state: a loaded checkpoint gives the curriculum and case sampler their saved state; False: they
            start fresh (a policy trained on with new guiding paths meets them with a fresh share of path starts).
        Others as :class:`rsl_rl.runners.OnPolicyRunner`.
    """

    def __init__(self, env, train_cfg: dict, log_dir: str | None = None, device: str = "cpu",
                 validator: Validator | None = None, anneal: Anneal | None = None,
                 stop_when: StopWhen | None = None, resume_state: bool = True) -> None:
        keep_heap()  # no page faults on PPO's large temporaries (pafl.speed; allocation only, same numbers)
        super().__init__(env, train_cfg, log_dir=log_dir, device=device)
        use_gather_storage(self.alg)  # minibatches by index_select: the same batches, bit for bit
        self.resume_state = resume_state
        self.validator = validator
        if stop_when is not None and validator is None:
            raise ValueError("train.stop_when needs validation: set train.validate_runs > 0")
        self.stop_when = stop_when
        self.stopped: dict[str, Any] | None = None  # the stopping rule's record, once it ended a run
        self._learning_since: float | None = None
        self._validated: set[int] = set()
        self.anneal = anneal
        if anneal is not None:
            anneal.start_from(self.alg)
            update = self.alg.update

            def annealed_update():
                anneal.apply(self.alg, self.current_learning_iteration)
                if self.logger.writer is not None:
                    self.logger.writer.add_scalar("Train/desired_kl", self.alg.desired_kl,
                                                  self.current_learning_iteration)
                return update()

            self.alg.update = annealed_update

    def _configure_multi_gpu(self) -> None:
        """Under torchrun on the CPU: rsl-rl's data-parallel setup on a gloo process group (its own wants
        NCCL on ``cuda:<LOCAL_RANK>``, which it keeps for CUDA devices). See :mod:`pafl.distributed`."""
        world = world_from_env()
        if not world.is_distributed or str(self.device).startswith("cuda"):
            super()._configure_multi_gpu()
            return
        self.gpu_world_size, self.is_distributed = world.world_size, True
        self.gpu_local_rank, self.gpu_global_rank = world.local_rank, world.rank
        self.cfg["multi_gpu"] = {"global_rank": world.rank, "local_rank": world.local_rank,
                                 "world_size": world.world_size}
        init_cpu_process_group(world)

    def save(self, path: str, infos: dict | None = None) -> None:
        super().save(path, infos)
        it = self.current_learning_iteration
        if self.validator is None or it in self._validated or self.logger.log_dir is None:
            return
        self._validated.add(it)
        # seconds of this learn() call when the checkpoint was saved (training and earlier validations), so a
        # run's validation success can be read against wall time (docs/speed.md)
        wall = None if self._learning_since is None else round(time.monotonic() - self._learning_since, 1)
        record = self.validate()
        record = {"iteration": it, "checkpoint": Path(path).name, "wall_s": wall, **record}
        f = Path(self.logger.log_dir) / VALIDATION_FILE
        history = json.loads(f.read_text()) if f.is_file() else []
        history = [r for r in history if r["iteration"] != it] + [record]
        tmp = f.with_name(f".{f.name}.{os.getpid()}.tmp")
        tmp.write_text(json.dumps(history, indent=1))
        tmp.replace(f)
        w = self.logger.writer
        if w is not None:
            w.add_scalar("Eval/success_rate", record["success_rate"], it)
            if record.get("time_mean_s") is not None:
                w.add_scalar("Eval/time_mean_s", record["time_mean_s"], it)
            for c, rate in record.get("cases", {}).items():
                w.add_scalar(f"Eval/success_case{c}", rate, it)
            for c, ratio in (record.get("case_time_over_pmm") or {}).items():
                if ratio is not None:
                    w.add_scalar(f"Eval/time_over_pmm_case{c}", ratio, it)
        if self.stop_when is not None and self._learning_since is not None and self.stop_when.reached(history):
            raise _Reached(it)

    def learn(self, num_learning_iterations: int, init_at_random_ep_len: bool = False) -> None:
        """rsl-rl's learning loop; a SIGINT/SIGTERM stops it after the iteration in progress, with a checkpoint
        of that iteration and the logger closed (:class:`~pafl.signals.TrainingInterrupted`)."""
        log = self.logger.log

        def log_then_check(*args, **kwargs):
            log(*args, **kwargs)
            stop.check()

        with StopOnSignal() as stop:
            self.logger.log = log_then_check  # called once per iteration, after the update
            self._learning_since = time.monotonic()
            if self.anneal is not None:
                self.anneal.begin(self.current_learning_iteration)
            try:
                super().learn(num_learning_iterations, init_at_random_ep_len=init_at_random_ep_len)
            except StopRequested as s:
                raise self._stop(s.signum) from None
            except _Reached as r:
                self._finish_reached(r.iteration)
            finally:
                del self.logger.log
                self._learning_since = None

    def _finish_reached(self, it: int) -> None:
        """The stopping rule held at the checkpoint of iteration ``it`` (saved and validated): close the logger
        and write ``stopped.json``."""
        wall = time.monotonic() - self._learning_since
        self.stopped = {"iteration": it, "checkpoint": f"model_{it}.pt", "wall_s": round(wall, 1),
                        "rule": self.stop_when.as_dict()}
        if self.logger.writer is not None:
            self.logger.stop_logging_writer()
        if self.logger.log_dir is not None:
            (Path(self.logger.log_dir) / STOPPED_FILE).write_text(json.dumps(self.stopped, indent=1))
        print(f"pafl-train: stopped at iteration {it} after {wall / 60:.1f} min: {self.stop_when.describe()}")
        sys.stdout.flush()

    def _stop(self, signum: int) -> TrainingInterrupted:
        """Save the iteration just finished (without validating it) and close the logger."""
        it, path = self.current_learning_iteration, None
        if self.logger.writer is not None and self.logger.log_dir is not None:
            path = os.path.join(self.logger.log_dir, f"model_{it}.pt")
            SafeCheckpoints.save(self, path)
            self.logger.stop_logging_writer()
        sys.stdout.flush()
        return TrainingInterrupted(signum, path, it)

    def checkpoint_infos(self) -> dict[str, Any]:
        env = self.env
        return {name: {"class": type(obj).__name__, "state": obj.state_dict()}
                for name, obj in (("curriculum", getattr(env, "curriculum", None)),
                                  ("case_sampler", getattr(env, "case_sampler", None)))
                if hasattr(obj, "state_dict")}

    def restore_infos(self, infos: dict[str, Any]) -> None:
        """Give the env's curriculum and case sampler their saved state; a different strategy than the one
        saved (a resume that changes the curriculum) starts fresh, with a warning; with ``resume_state`` False
        both start fresh."""
        if not self.resume_state:
            return
        for name in ("curriculum", "case_sampler"):
            obj, saved = getattr(self.env, name, None), infos.get(name)
            if obj is None or not isinstance(saved, dict):
                continue
            if saved.get("class") != type(obj).__name__:
                print(f"pafl: warning: the checkpoint's {name} is {saved.get('class')}, this run's "
                      f"{type(obj).__name__}: it starts fresh", file=sys.stderr)
                continue
            try:
                obj.load_state_dict(saved.get("state") or {})
            except ValueError as e:
                print(f"pafl: warning: {name} starts fresh: {e}", file=sys.stderr)

    def validate(self) -> dict[str, Any]:
        """Fly the current deterministic policy through the validator, then return to training mode."""
        policy = self.get_inference_policy(device=self.device)
        try:
            return self.validator(policy)
        finally:
            self.alg.train_mode()


def load_validation(run_dir: str | Path) -> list[dict[str, Any]]:
    """The validation records of a run, by iteration ([] when it validated nothing)."""
    f = Path(run_dir) / VALIDATION_FILE
    return sorted(json.loads(f.read_text()), key=lambda r: r["iteration"]) if f.is_file() else []


def checkpoint_spread(run_dir: str | Path, last: int = 5) -> dict[str, Any] | None:
    """Spread of deterministic validation success over the ``last`` validated checkpoints of a run: max - min in
    percentage points, with the iterations and rates it was read from (None without validation records)."""
    recs = load_validation(run_dir)[-last:]
    sel = Path(run_dir) / "selection.json"
    if not recs and sel.is_file():  # a run from before validation.json: its checkpoint selection's candidates
        recs = sorted(json.loads(sel.read_text())["candidates"], key=lambda r: r["iteration"])[-last:]
    if not recs:
        return None
    rates = [r["success_rate"] for r in recs]
    return {"spread_pts": round(100 * (max(rates) - min(rates)), 1), "iterations": [r["iteration"] for r in recs],
            "success_rates": rates, "runs": recs[-1].get("runs")}


def runner_config(cfg: dict[str, Any], run_name: str) -> dict[str, Any]:
    """pafl's config -> the dict rsl-rl's runner takes (a deep copy: the runner writes into it)."""
    algo = copy.deepcopy(cfg["algo"])
    algo["run_name"] = run_name
    algo["logger"] = runner_logger_cfg(cfg.get("logger"))  # None: the logger "none"
    return algo
