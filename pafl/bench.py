"""Benchmarks behind ``pafl-bench``: each prints JSON lines through :func:`emit`."""

from __future__ import annotations

import json
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import torch

from pafl.registry import BENCHMARKS
from pafl.runner import PaflRunner, runner_config
from pafl.train_profile import COLLECTION_PARTS, UPDATE_PARTS, median_parts, profile_iterations


@dataclass(frozen=True)
class BenchArgs:
    num_envs: int = 4096
    steps: int = 50
    repeats: int = 5
    world: str = "columns"
    experiment: str | None = None  # train: the experiment whose settings are timed
    overrides: tuple[str, ...] = ()  # train: Hydra overrides on top of the experiment
    device: str = "cpu"  # device: where the env, PPO and the torch camera run (cpu, cuda)
    # overrides -> composed config: pafl-bench hands in its Hydra compose, so that the library below the CLI
    # imports neither the CLI nor Hydra
    compose: Callable[[list[str]], dict[str, Any]] | None = field(default=None, repr=False, compare=False)

    def config(self, overrides: list[str]) -> dict[str, Any]:
        """The composed config of ``overrides`` (through :attr:`compose`)."""
        if self.compose is None:
            raise ValueError("BenchArgs.compose: give the function that composes a config from overrides")
        return self.compose(overrides)


def median_rate(fn: Callable[[], object], items_per_call: int, calls: int, repeats: int) -> tuple[float, list[float]]:
    """Items per second of ``fn``: median over ``repeats`` blocks of ``calls`` calls, after one warm-up call."""
    fn()
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        rates.append(items_per_call * calls / (time.perf_counter() - t0))
    return statistics.median(rates), rates


def emit(metric: str, value: float, unit: str, **extra) -> None:
    print(json.dumps({"metric": metric, "value": round(value, 1), "unit": unit, **extra}), flush=True)


@BENCHMARKS.register("env")
def bench_env(args: BenchArgs) -> None:
    """Full teacher env (analytic backend, teacher observations and the PA reward), then its parts; ``--set``
    overrides apply (``--set +dynamics.kernel=numba``: the numba dynamics kernel)."""
    from pafl.experiment import build_env

    n = args.num_envs
    env = build_env(args.config([f"world={args.world}", "logger=none", *args.overrides]), num_envs=n)
    g = torch.Generator().manual_seed(0)
    actions = env.dyn.hover_action(n) + 0.2 * torch.randn(n, 4, generator=g)
    rate, rates = median_rate(lambda: env.step(actions), n, args.steps, args.repeats)
    emit("env_steps_per_s", rate, "env-steps/s", backend="analytic", world=args.world, num_envs=n,
         obs="teacher", reward="pa", threads=torch.get_num_threads(), kernel=getattr(env.dyn, "kernel", None),
         overrides=list(args.overrides), runs=[round(r) for r in rates])
    thrust, rates_cmd = env.dyn.action_to_ctbr(actions)
    rate, rates = median_rate(lambda: env.dyn.step(thrust, rates_cmd), n, args.steps, args.repeats)
    emit("dynamics_steps_per_s", rate, "env-steps/s", backend="analytic", num_envs=n,
         substeps=env.dyn.substeps, runs=[round(r) for r in rates])
    geo = env.world.geometry
    pts = env.dyn.state.pos + torch.randn(n, 3, generator=g)
    rate, _ = median_rate(lambda: geo.sdf(pts), n, args.steps, args.repeats)
    emit("sdf_queries_per_s", rate, "points/s", world=args.world, primitives=geo.num_primitives)
    ends = pts + 3.0 * torch.randn(n, 3, generator=g)
    rate, _ = median_rate(lambda: geo.segment_clear(pts, ends, 0.15), n, args.steps, args.repeats)
    emit("segment_queries_per_s", rate, "segments/s", world=args.world, primitives=geo.num_primitives)


BACKENDS_MAX_ENVS = 64  # PyBullet steps bodies one Python call at a time: 4096 would take minutes


@BENCHMARKS.register("backends")
def bench_backends(args: BenchArgs) -> None:
    """Analytic and PyBullet side by side on the same work: same world, num_envs (at most 64) and actions;
    full teacher env steps, then the dynamics alone, and the analytic / PyBullet ratio of each."""
    from pafl.experiment import build_env

    n = min(args.num_envs, BACKENDS_MAX_ENVS)
    cfg = args.config([f"world={args.world}", "logger=none"])
    g = torch.Generator().manual_seed(0)
    envs = {name: build_env(cfg, num_envs=n, dynamics_name=name) for name in ("analytic", "pybullet")}
    actions = envs["analytic"].dyn.hover_action(n) + 0.2 * torch.randn(n, 4, generator=g)
    same = {"world": args.world, "num_envs": n, "requested_num_envs": args.num_envs}
    for metric, step in (("env_steps_per_s", lambda e: e.step(actions)),
                         ("dynamics_steps_per_s", lambda e: e.dyn.step(*e.dyn.action_to_ctbr(actions)))):
        rate = {}
        for name, env in envs.items():
            env.reset()
            rate[name], runs = median_rate(lambda env=env, step=step: step(env), n, args.steps, args.repeats)
            emit(metric, rate[name], "env-steps/s", backend=name, substeps=env.dyn.substeps, **same,
                 runs=[round(r) for r in runs])
        emit(f"{metric}_ratio_analytic_over_pybullet", rate["analytic"] / rate["pybullet"], "x", **same)


def ppo_iteration_times(runner, env, steps: int, repeats: int, sync: Callable[[], None] = lambda: None
                        ) -> tuple[float, float]:
    """Median seconds of one PPO iteration's collection (``steps`` policy acts, env steps and storage) and update
    (returns + PPO epochs), over ``repeats`` iterations after one warm-up; ``sync`` waits for the device."""
    obs = env.get_observations()
    runner.alg.train_mode()

    def iteration() -> tuple[float, float]:
        nonlocal obs
        t0 = time.perf_counter()
        with torch.inference_mode():
            for _ in range(steps):
                obs, rew, dones, extras = env.step(runner.alg.act(obs))
                runner.alg.process_env_step(obs, rew, dones, extras)
            sync()
            t1 = time.perf_counter()
            runner.alg.compute_returns(obs)
        runner.alg.update()
        sync()
        return t1 - t0, time.perf_counter() - t1

    iteration()
    times = [iteration() for _ in range(max(1, repeats))]
    return statistics.median(t[0] for t in times), statistics.median(t[1] for t in times)


def env_only_seconds(env, steps: int, generator: torch.Generator) -> float:
    """Seconds of ``steps`` env steps alone (hover actions plus noise), under inference mode as in collection."""
    n = env.num_envs
    actions = env.dyn.hover_action(n) + 0.2 * torch.randn(n, 4, generator=generator).to(env.device)
    t0 = time.perf_counter()
    with torch.inference_mode():
        for _ in range(steps):
            env.step(actions)
    return time.perf_counter() - t0


@BENCHMARKS.register("train")
def bench_train(args: BenchArgs) -> None:
    """One PPO iteration at an experiment's settings (``--experiment``, default columns_teacher; its
    num_envs and algo), split as rsl-rl's runner splits it: collection (policy act + env step + storage)
    and update (returns + PPO epochs). Median over ``repeats`` iterations of the runner's own loop
    (``runner.learn(1)``) after one warm-up, each profiled part by part (:mod:`pafl.train_profile`) and each beside a
    block of as many env steps alone at the same num_envs (interleaved, so that load on a shared machine hits both
    alike): ``train_iteration_breakdown`` holds the per-part medians, the update's share, collection env-steps/s
    over env-only env-steps/s and the minor page faults per iteration."""
    from pafl.experiment import build_env

    exp = args.experiment or "columns_teacher"
    cfg = args.config([f"experiment={exp}", "logger=none", *args.overrides])
    env = build_env(cfg)
    runner = PaflRunner(env, runner_config(cfg, "bench"), log_dir=None, device=str(cfg["device"]))
    steps = int(cfg["algo"]["num_steps_per_env"])
    g = torch.Generator().manual_seed(0)
    profile_iterations(runner, 1)  # warm-up
    runs, env_only = [], []
    for _ in range(max(1, args.repeats)):
        runs += profile_iterations(runner, 1)
        env_only.append(env_only_seconds(env, steps, g))
    parts = median_parts(runs)
    collect, update = parts["collection"], parts["update"]
    n = env.num_envs * steps
    algo = cfg["algo"]["algorithm"]
    same = {"experiment": exp, "num_envs": env.num_envs, "steps_per_env": steps, "threads": torch.get_num_threads(),
            "epochs": algo["num_learning_epochs"], "mini_batches": algo["num_mini_batches"],
            "activation": cfg["algo"]["actor"]["activation"], "overrides": list(args.overrides)}
    emit("train_collection_env_steps_per_s", n / collect, "env-steps/s", seconds=round(collect, 3), **same)
    emit("train_update_samples_per_s", n * algo["num_learning_epochs"] / update, "samples/s",
         seconds=round(update, 3), **same)
    emit("train_seconds_per_iteration", collect + update, "s", update_share=round(update / (collect + update), 3),
         **same)
    env_s = statistics.median(env_only)
    ms = lambda keys: {k: round(1e3 * parts[k], 1) for k in keys}  # noqa: E731
    emit("train_iteration_breakdown", parts["iteration"], "s", **same,
         update_share=round(parts["update"] / parts["iteration"], 3),
         collection_ms=round(1e3 * parts["collection"], 1), update_ms=round(1e3 * parts["update"], 1),
         collection_parts_ms=ms(COLLECTION_PARTS), obs_normalisers_ms=round(1e3 * parts["obs_normalisers"], 1),
         update_parts_ms=ms(UPDATE_PARTS), env_only_ms=round(1e3 * env_s, 1),
         collection_over_env_only=round(env_s / parts["collection"], 3), minor_faults=round(parts["minor_faults"]),
         runs_s=[round(r["iteration"], 3) for r in runs])
