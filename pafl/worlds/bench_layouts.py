"""``pafl-bench --only layouts``: what drawn worlds cost, side by side in one run.

At ``--num-envs``: teacher env steps/s on one map (Columns) against a bank of drawn forests of the same kind
(``world=drawn_forest``, its first 64 training layouts) with the same observation, and the perceiving
observation's cost on top; then depth frames/s (64 x 48, at most 256 envs) on Columns against the bank, each env
rendering its own layout. Each pair is timed in alternating blocks (A, B, A, B, ...) so that a busy machine slows
both alike; the figures are medians over ``--repeats`` blocks, the ratios ratios of medians.
"""

from __future__ import annotations

import statistics
import time

import torch

from pafl.bench import BenchArgs, emit
from pafl.registry import BENCHMARKS

BANK = ("world=drawn_forest", "world.splits.train=[0,64]", "world.splits.val=[100000,1]",
        "world.splits.test=[200000,1]")
DEPTH_ENVS = 256


def alternating(fns: dict[str, callable], items: int, calls: int, repeats: int) -> dict[str, list[float]]:
    """Items/s of each function, timed in alternating blocks of ``calls`` calls (after one warm-up call each)."""
    for fn in fns.values():
        fn()
    out = {k: [] for k in fns}
    for _ in range(repeats):
        for k, fn in fns.items():
            t0 = time.perf_counter()
            for _ in range(calls):
                fn()
            out[k].append(items * calls / (time.perf_counter() - t0))
    return out


@BENCHMARKS.register("layouts")
def bench_layouts(args: BenchArgs) -> None:
    """Env steps/s and depth frames/s, one map against a bank of drawn layouts (see the module docstring)."""
    from pafl.experiment import build_env
    from pafl.sensors.depth import DepthCamera

    n = args.num_envs
    base = ["logger=none", "env.cases=all", "curriculum=none", *args.overrides]
    envs = {"map": build_env(args.config(["world=columns", *base]), num_envs=n),
            "layouts": build_env(args.config([*BANK, *base]), num_envs=n),
            "layouts_perceive": build_env(args.config([*BANK, *base, "env.observation={name: perceive}"]), num_envs=n)}
    g = torch.Generator().manual_seed(0)
    actions = envs["map"].dyn.hover_action(n) + 0.2 * torch.randn(n, 4, generator=g)
    rates = alternating({k: (lambda e=e: e.step(actions)) for k, e in envs.items()}, n, args.steps, args.repeats)
    med = {k: statistics.median(v) for k, v in rates.items()}
    for k, v in rates.items():
        emit("env_steps_per_s", med[k], "env-steps/s", world=k, num_envs=n, obs_dim=envs[k].num_obs,
             threads=torch.get_num_threads(), runs=[round(r) for r in v])
    for key, num in (("env_layouts_over_map", "layouts"), ("env_perceive_over_map", "layouts_perceive")):
        r = med[num] / med["map"]
        emit(key, r, "ratio", ratio=round(r, 3), num_envs=n, obs="state" if num == "layouts" else "perceive vs state")
    m = min(n, DEPTH_ENVS)
    cams = {k: DepthCamera(envs[k].world.geometry) for k in ("map", "layouts")}
    pos, quat = envs["layouts"].dyn.state.pos[:m], envs["layouts"].dyn.state.quat[:m]
    lay = envs["layouts"].layout[:m]
    frames = alternating({"map": lambda: cams["map"].render(pos, quat),  # the same poses in both
                          "layouts": lambda: cams["layouts"].render(pos, quat, layout=lay)},
                         m, max(1, args.steps // 5), args.repeats)
    fmed = {k: statistics.median(v) for k, v in frames.items()}
    for k, v in frames.items():
        emit("depth_frames_per_s", fmed[k], "frames/s", world=k, envs=m, runs=[round(r) for r in v])
    r = fmed["layouts"] / fmed["map"]
    emit("depth_layouts_over_map", r, "ratio", ratio=round(r, 3), envs=m)
