"""Teacher training with rsl-rl's OnPolicyRunner (PPO), from a plain config dict."""

from __future__ import annotations

import copy
import json
import random
import sys
from pathlib import Path
from typing import Any

import numpy as np
import torch
import yaml

from pafl.checkpoints import (  # noqa: F401  (run_checkpoint, resume_checkpoint: pafl.training's names for them)
    SELECTION_FILE,
    iteration_of,
    latest_checkpoint,
    resume_checkpoint,
    run_checkpoint,
    run_checkpoints,
)
from pafl.experiment import build_env, eval_settings, train_settings, validate
from pafl.registry import check_keys
from pafl.runner import runner_config

VALIDATION_SEED_OFFSET = 5000  # validation starts: seed + 5000; evaluation: seed + 1000 + case


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


def validation_envs(cfg: dict[str, Any], world=None) -> dict[int, Any]:
    """One evaluation env per evaluated case (``eval.cases``), ``train.validate_runs`` vehicles (else
    ``eval.runs_per_case``) on *validation* starts: seed ``seed + 5000``, never the evaluation's
    ``seed + 1000 + case``."""
    from pafl.eval.flights import evaluation_env
    from pafl.experiment import build_world, eval_cases

    vcfg = copy.deepcopy(cfg)
    vcfg["seed"] = int(cfg["seed"]) + VALIDATION_SEED_OFFSET
    vcfg["eval"] = {**(cfg.get("eval") or {}), "start": None}  # validation always flies from the case starts
    world = world or build_world(cfg, str(cfg["device"]))
    runs = int(train_settings(cfg).validate_runs or eval_settings(cfg).runs_per_case)
    return {c: evaluation_env(vcfg, c, runs, world=world) for c in eval_cases(cfg, world)}


def validation_bounds(cfg: dict[str, Any], cases, world=None) -> dict[int, float]:
    """The PMM bound (s) of each validated case, as the evaluation tables give it (the quad's ``a_max``)."""
    from pafl.dynamics.base import QuadParams
    from pafl.eval.pmm import pmm_bound_for_case
    from pafl.experiment import build_world

    world = world or build_world(cfg, str(cfg["device"]))
    quad = QuadParams.from_dict(dict(cfg["quad"]))
    return {c: pmm_bound_for_case(world, world.case(c), quad) for c in cases}


def score_policy(envs: dict[int, Any], policy, bounds: dict[int, float] | None = None) -> dict[str, Any]:
    """Fly ``policy`` once from every env's starts: overall and per-case success, mean time of successes
    (overall and per case, ``case_times_s``: None where a case had none) and, with the cases' PMM ``bounds``,
    each case's mean time over its bound (``case_time_over_pmm``)."""
    from pafl.eval.flights import fly_case

    per_case = {c: fly_case(env, policy) for c, env in envs.items()}
    runs = sum(len(fl) for fl in per_case.values())
    case_times = {c: [f.time_s for f in fl if f.success] for c, fl in per_case.items()}
    times = [t for ts in case_times.values() for t in ts]
    case_mean = {c: (sum(t) / len(t) if t else None) for c, t in case_times.items()}
    record = {"success_rate": len(times) / runs, "runs": runs,
              "time_mean_s": sum(times) / len(times) if times else None,
              "cases": {str(c): sum(f.success for f in fl) / len(fl) for c, fl in per_case.items()},
              "case_times_s": {str(c): t for c, t in case_mean.items()}}
    if bounds is not None:
        record["case_time_over_pmm"] = {str(c): (t / bounds[c] if t is not None else None)
                                        for c, t in case_mean.items()}
    return record


def score_bank(env, policy, bounds: torch.Tensor) -> dict[str, Any]:
    """Fly ``policy`` once from every vehicle of a bank env (:func:`pafl.eval.flights.bank_env`): the record of
    :func:`score_policy`, its ``cases`` the case kinds (a case's index within its layout) pooled over the layouts,
    ``case_time_over_pmm`` the mean over a kind's successful flights of each flight's time over its case's bound."""
    from pafl.eval.flights import bank_cases, fly_case

    flights = fly_case(env, policy)
    slot = bank_cases(env)
    group = [env.world.case_group[s] for s in slot.tolist()]
    ratio = [f.time_s / float(bounds[s]) for f, s in zip(flights, slot.tolist())]
    record = {"success_rate": sum(f.success for f in flights) / len(flights), "runs": len(flights),
              "time_mean_s": _mean([f.time_s for f in flights if f.success]), "cases": {}, "case_times_s": {},
              "case_time_over_pmm": {}, "layouts": env.world.count}
    for k in sorted(set(group)):
        mine = [i for i, g in enumerate(group) if g == k]
        won = [i for i in mine if flights[i].success]
        record["cases"][str(k)] = len(won) / len(mine)
        record["case_times_s"][str(k)] = _mean([flights[i].time_s for i in won])
        record["case_time_over_pmm"][str(k)] = _mean([ratio[i] for i in won])
    return record


def _mean(v: list[float]) -> float | None:
    return sum(v) / len(v) if v else None


def make_validator(cfg: dict[str, Any]):
    """The :class:`~pafl.runner.PaflRunner` validator of a training config; None with ``train.validate_runs: 0``.
    A drawn world validates on its ``val`` layouts (never the training or test seeds), every case
    ``train.validate_runs`` times."""
    if train_settings(cfg).validate_runs in (0, None):
        return None
    from pafl.dynamics.base import QuadParams
    from pafl.eval.flights import bank_env
    from pafl.eval.pmm import case_bounds
    from pafl.experiment import build_world
    from pafl.worlds.bank import bank_of, split_config

    world = build_world(cfg, str(cfg["device"]))
    if bank_of(world) is not None:
        vcfg = split_config(cfg, "val")
        vcfg["seed"] = int(cfg["seed"]) + VALIDATION_SEED_OFFSET
        val = build_world(vcfg, str(cfg["device"]))
        env = bank_env(vcfg, val, int(train_settings(cfg).validate_runs), seed_offset=0)
        bounds = case_bounds(val, QuadParams.from_dict(dict(cfg["quad"])))
        return lambda policy: score_bank(env, policy, bounds)
    envs = validation_envs(cfg, world)
    bounds = validation_bounds(cfg, envs, world)
    return lambda policy: score_policy(envs, policy, bounds)


def make_anneal(cfg: dict[str, Any]):
    """``train.anneal`` -> :class:`~pafl.runner.Anneal` (None when absent); its ``iterations`` default to
    ``train.max_iterations``."""
    from pafl.runner import Anneal

    train = train_settings(cfg)
    if not train.anneal:
        return None
    spec = dict(train.anneal)
    if spec.get("iterations") is None:
        spec["iterations"] = int(train.max_iterations)
    check_keys(spec, ("iterations", "desired_kl", "entropy_coef", "restart"), "train.anneal", ValueError)
    return Anneal(**spec)


def make_stop_when(cfg: dict[str, Any]):
    """``train.stop_when`` -> :class:`~pafl.runner.StopWhen` (None when absent, or with a warning when validation
    is off: the rule reads the validation history)."""
    from pafl.runner import StopWhen

    train = train_settings(cfg)
    if not train.stop_when:
        return None
    spec = dict(train.stop_when)
    check_keys(spec, ("success", "checkpoints", "time_over_pmm"), "train.stop_when", ValueError)
    if "success" not in spec:
        raise ValueError("train.stop_when: give success (e.g. {success: 1.0, checkpoints: 5})")
    rule = StopWhen(**spec)
    if train.validate_runs in (0, None):
        print("pafl: warning: train.stop_when is ignored with train.validate_runs=0 (it reads the validation "
              "history): training runs its train.max_iterations", file=sys.stderr)
        return None
    return rule


def select_checkpoint(cfg: dict[str, Any], run_dir: str | Path, from_iteration: int, progress: bool = True) -> Path:
    """Fly each saved checkpoint from ``from_iteration`` on (and always the newest) on *validation* starts and
    keep the best: highest success over the validation runs per evaluated case, then the lowest mean
    flight time. Writes ``<run_dir>/selection.json`` (every candidate's score) and returns the choice.

    A safety net, not the method: training validates every saved checkpoint deterministically (``Eval/*``,
    ``validation.json``), and the stabilised experiments keep neighbouring checkpoints within a few points.
    Why it exists: a PPO teacher's deterministic policy can differ a lot between neighbouring checkpoints
    (Racing MW PA teacher before stabilisation: 25-100 % over iterations 2000-2998,
    its selection.json, in git history at 41dcc0e) while its stochastic training success stays 84-100 %.
    """
    from tqdm import tqdm

    from pafl.eval.evaluate import load_policy

    run_dir = Path(run_dir)
    ckpts = run_checkpoints(run_dir)
    if not ckpts:
        raise FileNotFoundError(f"select: no model_<it>.pt in {run_dir}")
    candidates = [f for f in ckpts if iteration_of(f) >= from_iteration] or [ckpts[-1]]
    if candidates[-1] != ckpts[-1]:
        candidates.append(ckpts[-1])
    envs = validation_envs(cfg)
    scores = []
    for f in tqdm(candidates, desc=f"select {run_dir.name}", disable=not progress):
        r = score_policy(envs, load_policy(cfg, f, next(iter(envs.values()))))
        scores.append({"checkpoint": f.name, "iteration": iteration_of(f), "success_rate": r["success_rate"],
                       "time_mean_s": r["time_mean_s"]})
    best = max(scores, key=lambda r: (r["success_rate"], -(r["time_mean_s"] or float("inf")), r["iteration"]))
    (run_dir / SELECTION_FILE).write_text(json.dumps(
        {"checkpoint": best["checkpoint"], "from_iteration": from_iteration,
         "validation_seed": int(cfg["seed"]) + VALIDATION_SEED_OFFSET,
         "runs_per_case": next(iter(envs.values())).num_envs, "cases": list(envs),
         "candidates": scores}, indent=2))
    return run_dir / best["checkpoint"]


def check_fresh_run_dir(run_dir: Path, resume_ckpt: Path | None) -> None:
    """Refuse a run dir that already holds another run's checkpoints.

    The kept checkpoint is the run dir's newest ``model_<it>.pt`` and validation records are appended to its
    ``validation.json``, so an earlier run's files left there would be taken for this run's (an older run that
    reached iteration 874 would outrank this one's 674). Continuing a run in place is allowed: resuming from a
    checkpoint of this same dir (after a crash, the newest that loads).
    """
    from pafl.checkpoints import run_checkpoints

    found = run_checkpoints(run_dir) if run_dir.is_dir() else []
    if not found:
        return
    if resume_ckpt is not None and Path(resume_ckpt).resolve().parent == run_dir.resolve():
        return
    names = ", ".join(f.name for f in found[:3]) + (f" and {len(found) - 3} more" if len(found) > 3 else "")
    raise ValueError(f"hydra.run.dir: {run_dir} already holds checkpoints of another run ({names}); train into a "
                     f"fresh dir, remove them, or continue that run in place with train.resume={found[-1]}")


def train(cfg: dict[str, Any], run_dir: str | Path) -> Path | None:
    """Train a teacher; writes ``config.yaml`` and checkpoints to ``run_dir``; returns the last checkpoint, or
    with ``train.select_from`` the one :func:`select_checkpoint` chose. Under torchrun every process trains
    (:mod:`pafl.distributed`) and rank 0 alone writes, selects, evaluates and returns; the others return None."""
    from pafl import distributed
    from pafl.runner import PaflRunner

    world = distributed.world_from_env()  # torchrun's processes; one process otherwise
    distributed.check(cfg, world)
    local = distributed.rank_config(cfg, world)  # this process's device (cuda:<LOCAL_RANK>) and seed
    run_dir = Path(run_dir)
    settings = train_settings(cfg)
    resume = settings.resume
    validate(local)
    resume_ckpt = resume_checkpoint(resume) if resume else None  # fail on a missing or damaged checkpoint now
    stop_when = make_stop_when(cfg)
    if stop_when is not None and world.is_distributed:
        if world.is_main:
            print("pafl: warning: train.stop_when is ignored under torchrun (rank 0 alone validates, and cannot "
                  "stop the other ranks): training runs its train.max_iterations", file=sys.stderr)
        stop_when = None
    check_fresh_run_dir(run_dir, resume_ckpt)
    run_dir.mkdir(parents=True, exist_ok=True)
    if world.is_main:  # rank 0 alone writes the run dir
        (run_dir / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    seed_everything(int(local["seed"]))
    env = build_env(local)
    starts = env.dyn.state.pos[:2].clone()
    runner = PaflRunner(env, runner_config(cfg, str(cfg["run_name"])), log_dir=str(run_dir),
                        device=str(local["device"]), validator=make_validator(cfg) if world.is_main else None,
                        anneal=make_anneal(cfg), stop_when=stop_when, resume_state=bool(settings.resume_state))
    if resume_ckpt is not None:
        runner.load(str(resume_ckpt))
    runner.learn(int(settings.max_iterations), init_at_random_ep_len=bool(settings.init_at_random_ep_len))
    distributed.finish(runner, world, run_dir, int(local["seed"]), starts)  # distributed.json; no-op in one process
    if not world.is_main:
        return None
    ckpt = latest_checkpoint(run_dir)
    if settings.select_from is not None:
        ckpt = select_checkpoint(cfg, run_dir, int(settings.select_from))
        print(f"pafl-train: selected {ckpt.name} on validation starts ({run_dir / SELECTION_FILE})")
    if settings.evaluate:
        from pafl.eval.evaluate import evaluate, log_to_wandb

        rows = evaluate(cfg, ckpt, run_dir / "eval", label=settings.label or str(cfg["run_name"]))
        print((run_dir / "eval" / "table.md").read_text())
        if (cfg.get("logger") or {}).get("type") == "wandb":
            import wandb

            if wandb.run is not None:
                wandb.run.finish()
            log_to_wandb(run_dir, rows, cfg, ckpt)
    return ckpt
