"""Where one PPO iteration spends its time: timers around the parts of rsl-rl's own learning loop.

:class:`IterationProfile` wraps, for the duration of a ``with`` block, the methods one iteration of
:meth:`rsl_rl.runners.OnPolicyRunner.learn` calls (on the runner's own objects; ``Tensor.backward`` and
``torch.nn.utils.clip_grad_norm_`` on the class/module, restored on exit) and adds up the seconds spent in each.
What it times is the real loop (``runner.learn(1)``, with its NaN checks and logger bookkeeping), so the parts add
up to what training pays. Timers cost about a microsecond per call; on a CUDA device nothing waits for the
GPU, so the split is only meaningful on the CPU.

Parts (seconds per iteration), collection: ``env_step``; ``actor_forward`` and ``critic_forward`` (each with its
observation normaliser; ``obs_normalisers`` is their normalisers' share); ``act_other`` (sampling, log-prob,
distribution parameters); ``storage`` (``process_env_step``: time-out bootstrapping and the copy into the rollout
buffer); ``loop_other`` (the runner's NaN check, device moves, logger bookkeeping). Update: ``returns`` (last
value + GAE); ``minibatch_gather``; ``forward_loss`` (actor and critic forward on the minibatch, losses: the
rest of the update); ``backward``; ``optimiser`` (zero_grad, gradient clipping, Adam step); ``kl_schedule``
(KL of the old and new distributions, learning-rate adaptation); ``normaliser_update``.
"""

from __future__ import annotations

import contextlib
import resource
import statistics
import time
import types
from collections import defaultdict
from collections.abc import Callable, Iterator
from typing import Any

import torch

COLLECTION_PARTS = ("env_step", "actor_forward", "critic_forward", "act_other", "storage", "loop_other")
UPDATE_PARTS = ("returns", "minibatch_gather", "forward_loss", "backward", "optimiser", "kl_schedule",
                "normaliser_update")


class IterationProfile:
    """Timers on a runner's parts while the block runs; :meth:`parts` gives the seconds per iteration.

    Args:
        runner: an :class:`rsl_rl.runners.OnPolicyRunner` (pafl's included) with an MLP actor and critic.
    """

    def __init__(self, runner) -> None:
        self.runner = runner
        self.t: dict[str, float] = defaultdict(float)
        self.iterations = 0
        self._stack = contextlib.ExitStack()

    # ------------------------------------------------------------------ wrapping
    def _timed(self, label: str | Callable[[], str], f: Callable) -> Callable:
        t = self.t

        def timed(*a, **k):
            t0 = time.perf_counter()
            try:
                return f(*a, **k)
            finally:
                t[label() if callable(label) else label] += time.perf_counter() - t0
        return timed

    def _patch(self, obj: Any, name: str, label: str | Callable[[], str]) -> None:
        """Replace ``obj.name`` by a timed call of it until the block ends (restoring the instance, class or
        module attribute as it was)."""
        old = getattr(obj, name)
        own = isinstance(obj, (type, types.ModuleType)) or name in vars(obj)
        setattr(obj, name, self._timed(label, old))
        self._stack.callback(*((setattr, obj, name, old) if own else (delattr, obj, name)))

    def _gen(self, f: Callable[..., Iterator]) -> Callable[..., Iterator]:
        t = self.t

        def timed_generator(*a, **k):
            it = f(*a, **k)
            while True:
                t0 = time.perf_counter()
                try:
                    batch = next(it)
                except StopIteration:
                    t["minibatch_gather"] += time.perf_counter() - t0
                    return
                t["minibatch_gather"] += time.perf_counter() - t0
                yield batch
        return timed_generator

    def __enter__(self) -> IterationProfile:
        r, alg = self.runner, self.runner.alg
        phase = ["collection"]  # collection | returns | update: where a forward or normaliser call is counted

        def in_phase(name: str) -> Callable[[], str]:
            return lambda: name if phase[0] == "collection" else f"{phase[0]}:{name}"

        def phased(name: str, f: Callable) -> Callable:
            def call(*a, **k):
                phase[0] = name
                try:
                    return f(*a, **k)
                finally:
                    phase[0] = "collection"
            return call

        self._patch(r.env, "step", "env_step")
        self._patch(alg, "act", "act")
        for name in ("actor", "critic"):
            model = getattr(alg, name)
            self._patch(model, "forward", in_phase(f"{name}_forward"))
            self._patch(model.obs_normalizer, "forward", in_phase("obs_normalisers"))
            self._patch(model, "update_normalization", "normaliser_update")
        self._patch(alg, "process_env_step", "storage")
        for name in ("compute_returns", "update"):
            old, own = getattr(alg, name), name in vars(alg)
            setattr(alg, name, self._timed(name, phased("returns" if name == "compute_returns" else name, old)))
            self._stack.callback(*((setattr, alg, name, old) if own else (delattr, alg, name)))
        alg.storage.mini_batch_generator = self._gen(alg.storage.mini_batch_generator)
        self._stack.callback(delattr, alg.storage, "mini_batch_generator")
        self._patch(alg.actor, "get_kl_divergence", "kl_schedule")
        self._patch(alg.optimizer, "step", "optimiser")
        self._patch(alg.optimizer, "zero_grad", "optimiser")
        self._patch(torch.nn.utils, "clip_grad_norm_", "optimiser")
        self._patch(torch.Tensor, "backward", "backward")
        cls = type(r.logger)  # on the class: PaflRunner.learn wraps and then deletes the instance's own
        log = cls.log

        def logged(logger, *a, **k):
            if logger is r.logger:
                self.t["collection"] += k["collect_time"]
                self.t["learn"] += k["learn_time"]
                self.iterations += 1
            return log(logger, *a, **k)
        cls.log = logged
        self._stack.callback(setattr, cls, "log", log)
        return self

    def __exit__(self, *exc) -> None:
        self._stack.close()

    # ------------------------------------------------------------------ results
    def parts(self) -> dict[str, float]:
        """Seconds per iteration of every part, of ``collection`` and ``update`` (returns + PPO epochs, what the
        runner logs as learn time) and ``iteration``, over the iterations timed."""
        t, n = self.t, max(1, self.iterations)
        out = {"iteration": t["collection"] + t["learn"], "collection": t["collection"], "update": t["learn"]}
        out.update({"env_step": t["env_step"], "actor_forward": t["actor_forward"],
                    "critic_forward": t["critic_forward"], "obs_normalisers": t["obs_normalisers"],
                    "act_other": t["act"] - t["actor_forward"] - t["critic_forward"], "storage": t["storage"],
                    "loop_other": t["collection"] - t["env_step"] - t["act"] - t["storage"]})
        inner = ("minibatch_gather", "backward", "optimiser", "kl_schedule", "normaliser_update")
        out.update({"returns": t["compute_returns"], **{k: t[k] for k in inner},
                    "forward_loss": t["update"] - sum(t[k] for k in inner)})
        return {k: v / n for k, v in out.items()}


def profile_iterations(runner, iterations: int) -> list[dict[str, float]]:
    """Run ``iterations`` iterations of ``runner.learn`` one at a time, each profiled: the parts of each, and the
    process's minor page faults during it (``minor_faults``; large temporaries the allocator maps anew fault)."""
    runs = []
    for _ in range(iterations):
        faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
        with IterationProfile(runner) as prof:
            runner.learn(1)
        runs.append({**prof.parts(), "minor_faults": resource.getrusage(resource.RUSAGE_SELF).ru_minflt - faults})
    return runs


def median_parts(runs: list[dict[str, float]]) -> dict[str, float]:
    """Per-part median over profiled iterations (the parts' medians need not add up to the total's exactly)."""
    return {k: statistics.median(r[k] for r in runs) for k in runs[0]}
