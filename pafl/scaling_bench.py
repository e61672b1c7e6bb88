"""Scale-out benchmarks behind ``pafl-bench --only launcher`` and ``pafl-bench --only device``.

``launcher``: the same two small trainings (seeds 0 and 1) as one ``pafl-train -m`` sweep run one after the
other (Hydra's basic launcher: each job with every core, torch's default; and each job on one thread) and side
by side (``hydra/launcher=joblib``, two workers, each job with its share of the cores), in turn, ``--repeats``
times; the median wall-clock of each and the ratios side-by-side / one-after-the-other. The machine's load
average is printed beside them: the figure means little on a busy machine.

``device``: on ``--device`` (cpu or cuda) at ``--num-envs``: full teacher env steps/s, host syncs per env step
(:func:`count_host_syncs`), one PPO iteration of the Table I teacher's settings split into collection and
update, and the torch depth camera's frames/s.
"""

from __future__ import annotations

import collections
import os
import statistics
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path

import torch

from pafl.bench import BenchArgs, emit, median_rate, ppo_iteration_times
from pafl.compose import compose
from pafl.experiment import build_env
from pafl.registry import BENCHMARKS
from pafl.runner import PaflRunner, runner_config
from pafl.sensors.depth import CameraConfig, DepthCamera

OPT_IN = ("launcher", "device")  # minutes of trainings, or a device run: `pafl-bench` runs them only when named
# the fixed small training both modes of the launcher benchmark run (per job): long enough (about 15 s of PPO per
# job on one core) that the training, not the process start-up (imports, config, envs: ~3 s), is what is timed;
# with 256 envs x 16 steps x 12 iterations each job was mostly start-up and the ratio read 0.92
LAUNCHER_TRAINING = ["experiment=columns_teacher", "logger=none", "num_envs=1024", "algo.num_steps_per_env=32",
                     "train.max_iterations=16", "train.validate_runs=0", "algo.save_interval=1000", "seed=0,1"]


def _sweep_seconds(sweep_dir: Path, launcher: list[str], threads: int | None = None) -> float:
    cmd = [str(Path(sys.executable).with_name("pafl-train")), "-m", *LAUNCHER_TRAINING, *launcher,
           f"hydra.sweep.dir={sweep_dir}"]
    env = {k: v for k, v in os.environ.items() if k != "OMP_NUM_THREADS"}  # each launcher sets its own threads
    if threads is not None:
        env["OMP_NUM_THREADS"] = str(threads)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    dt = time.perf_counter() - t0
    done = sorted(p.parent.name for p in sweep_dir.glob("*/model_*.pt"))
    if len(set(done)) != 2:
        raise RuntimeError(f"launcher benchmark: expected 2 finished jobs in {sweep_dir}, found {done}")
    return dt


@BENCHMARKS.register("launcher")
def bench_launcher(args: BenchArgs) -> None:
    """Two small trainings one after the other vs side by side on the joblib launcher (median of ``repeats``)."""
    load0 = os.getloadavg()
    seq, seq1, par = [], [], []
    with tempfile.TemporaryDirectory(prefix="pafl-bench-launcher-") as tmp:
        for i in range(args.repeats):
            seq.append(_sweep_seconds(Path(tmp, f"seq{i}"), []))
            seq1.append(_sweep_seconds(Path(tmp, f"seq1t{i}"), [], threads=1))
            par.append(_sweep_seconds(Path(tmp, f"par{i}"), ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"]))
    same = {"jobs": 2, "training": LAUNCHER_TRAINING, "cpus": os.cpu_count(),
            "loadavg_1min_before_after": [round(load0[0], 2), round(os.getloadavg()[0], 2)]}
    med = {name: statistics.median(t) for name, t in (("seq", seq), ("seq1", seq1), ("par", par))}
    emit("launcher_sequential_s", med["seq"], "s", runs=[round(t, 1) for t in seq], threads="torch default", **same)
    emit("launcher_sequential_1thread_s", med["seq1"], "s", runs=[round(t, 1) for t in seq1], threads=1, **same)
    emit("launcher_joblib_s", med["par"], "s", runs=[round(t, 1) for t in par], threads="cores // n_jobs", **same)
    short = {**same, "training": None}
    emit("launcher_joblib_over_sequential", med["par"] / med["seq"], "x", **short)
    emit("launcher_joblib_over_sequential_1thread", med["par"] / med["seq1"], "x", **short)


HOST_SYNC_METHODS = ("item", "tolist", "cpu", "numpy", "__bool__", "__int__", "__float__", "nonzero")


def count_host_syncs(fn, calls: int) -> dict[str, float]:
    """Calls per ``fn()`` of the tensor methods that copy device data to the host (``item``, ``tolist``, ``cpu``,
    ``numpy``, ``nonzero``, and ``bool``/``int``/``float`` of a tensor, as in ``if mask.any():``), keyed
    ``"<method> <file>:<line>"`` by pafl call site. On a CUDA device each one waits for the GPU."""
    counts: collections.Counter = collections.Counter()
    saved = {m: getattr(torch.Tensor, m) for m in HOST_SYNC_METHODS}

    def wrap(method, f):
        def counted(self, *a, **k):
            site = next((fr for fr in reversed(traceback.extract_stack(limit=6)[:-1]) if "/pafl/" in fr.filename),
                        None)
            where = f"{site.filename.split('/pafl/')[-1]}:{site.lineno}" if site else "?"
            counts[f"{method} {where}"] += 1
            return f(self, *a, **k)
        return counted

    try:
        for m, f in saved.items():
            setattr(torch.Tensor, m, wrap(m, f))
        for _ in range(calls):
            fn()
    finally:
        for m, f in saved.items():
            setattr(torch.Tensor, m, f)
    return {k: v / calls for k, v in counts.most_common()}


def _sync(device: str) -> None:
    if device.startswith("cuda"):
        torch.cuda.synchronize()


@BENCHMARKS.register("device")
def bench_device(args: BenchArgs) -> None:
    """The teacher env, one PPO iteration and the torch depth camera on ``--device`` at ``--num-envs``."""
    dev, n = args.device, args.num_envs
    cfg = compose(["experiment=columns_teacher", "logger=none", f"device={dev}", f"num_envs={n}"])
    env = build_env(cfg)
    same = {"device": dev, "gpu": torch.cuda.get_device_name() if dev.startswith("cuda") else None,
            "num_envs": n, "threads": torch.get_num_threads()}
    g = torch.Generator(device=dev).manual_seed(0)
    actions = env.dyn.hover_action(n) + 0.2 * torch.randn(n, 4, generator=g, device=dev)

    def step():
        env.step(actions)
        _sync(dev)

    rate, runs = median_rate(step, n, args.steps, args.repeats)
    emit("device_env_steps_per_s", rate, "env-steps/s", **same, runs=[round(r) for r in runs])
    geo = env.world.geometry
    for fast in ((True, False) if dev == "cpu" else (geo.fast,)):  # on the CPU also the torch kernels CUDA runs
        geo.fast = fast
        syncs = count_host_syncs(lambda: env.step(actions), args.steps)
        emit("device_host_syncs_per_step", sum(syncs.values()), "syncs/step", **same,
             kernels="numba" if fast and dev == "cpu" else "torch", sites={k: round(v, 2) for k, v in syncs.items()})
    geo.fast = True

    runner = PaflRunner(env, runner_config(cfg, "bench"), log_dir=None, device=dev)
    steps = int(cfg["algo"]["num_steps_per_env"])
    collect, update = ppo_iteration_times(runner, env, steps, args.repeats // 2, sync=lambda: _sync(dev))
    emit("device_ppo_iteration_s", collect + update, "s", **same, steps_per_env=steps,
         collection_s=round(collect, 3), update_s=round(update, 3),
         samples_per_s=round(n * steps / (collect + update)))

    cams = min(n, 1024)
    cam = DepthCamera(env.world.geometry, CameraConfig(), backend="torch")
    pos, quat = env.dyn.state.pos[:cams], env.dyn.state.quat[:cams]

    def render():
        cam.render(pos, quat, noise=False)
        _sync(dev)

    rate, _ = median_rate(render, cams, max(1, args.steps // 10), args.repeats)
    emit("device_depth_torch_frames_per_s", rate, "frames/s", **{**same, "num_envs": cams},
         width=cam.cam.width, height=cam.cam.height)
