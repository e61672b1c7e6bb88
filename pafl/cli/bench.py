"""``pafl-bench``: throughput figures as JSON lines ``{"metric", "value", "unit", ...}``.

Figures: env steps/s of the full teacher env (analytic backend, Columns, teacher observations and
reward), dynamics-only steps/s, and the geometry queries. Medians of ``--repeats`` timed blocks
after a warm-up, since this machine is shared and noisy.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import torch


def _median_rate(fn, items_per_call: int, calls: int, repeats: int) -> tuple[float, list[float]]:
    fn()  # warm-up (numba compilation, allocator)
    rates = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        rates.append(items_per_call * calls / (time.perf_counter() - t0))
    return statistics.median(rates), rates


def emit(metric: str, value: float, unit: str, **extra) -> None:
    print(json.dumps({"metric": metric, "value": round(value, 1), "unit": unit, **extra}), flush=True)


def bench_env(num_envs: int, steps: int, repeats: int, world: str) -> None:
    from pafl.cli.common import compose
    from pafl.experiment import build_env

    cfg = compose([f"world={world}", "logger=none"])
    env = build_env(cfg, num_envs=num_envs)
    g = torch.Generator().manual_seed(0)
    actions = env.dyn.hover_action(num_envs) + 0.2 * torch.randn(num_envs, 4, generator=g)
    rate, rates = _median_rate(lambda: env.step(actions), num_envs, steps, repeats)
    emit("env_steps_per_s", rate, "env-steps/s", backend="analytic", world=world, num_envs=num_envs,
         obs="teacher", reward="pa", threads=torch.get_num_threads(), runs=[round(r) for r in rates])
    thrust, rates_cmd = env.dyn.action_to_ctbr(actions)
    rate, rates = _median_rate(lambda: env.dyn.step(thrust, rates_cmd), num_envs, steps, repeats)
    emit("dynamics_steps_per_s", rate, "env-steps/s", backend="analytic", num_envs=num_envs,
         substeps=env.dyn.substeps, runs=[round(r) for r in rates])
    geo = env.world.geometry
    pts = env.dyn.state.pos + torch.randn(num_envs, 3, generator=g)
    rate, _ = _median_rate(lambda: geo.sdf(pts), num_envs, steps, repeats)
    emit("sdf_queries_per_s", rate, "points/s", world=world, primitives=geo.num_primitives)
    ends = pts + 3.0 * torch.randn(num_envs, 3, generator=g)
    rate, _ = _median_rate(lambda: geo.segment_clear(pts, ends, 0.15), num_envs, steps, repeats)
    emit("segment_queries_per_s", rate, "segments/s", world=world, primitives=geo.num_primitives, mean_length_m=4.8)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-bench", description="pafl throughput benchmarks (JSON lines)")
    ap.add_argument("--num-envs", type=int, default=4096)
    ap.add_argument("--steps", type=int, default=50, help="steps per timed block")
    ap.add_argument("--repeats", type=int, default=5, help="timed blocks; the median is reported")
    ap.add_argument("--world", default="columns")
    args = ap.parse_args(argv)
    bench_env(args.num_envs, args.steps, args.repeats, args.world)


if __name__ == "__main__":
    main()
