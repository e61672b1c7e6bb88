"""Data-parallel PPO under ``torchrun``: which process this is, its device and seed, and the run's record.

``torchrun --nproc_per_node=N pafl-train ...`` starts N copies of the same training. Each reads its place
from torchrun's variables (``WORLD_SIZE``, ``RANK``, ``LOCAL_RANK``, ``LOCAL_WORLD_SIZE``), steps its own
env of ``num_envs`` vehicles, and rsl-rl's PPO all-reduces the gradients (and the observation
normaliser's statistics), so that every process keeps the same parameters and one PPO update learns from
``N x num_envs x algo.num_steps_per_env`` samples. On CUDA rsl-rl's own path runs (NCCL on
``cuda:<LOCAL_RANK>``); on the CPU :class:`pafl.runner.PaflRunner` starts a gloo process group instead.

Rank 0 is the main process: it alone writes the run dir (config, checkpoints, logs, validation,
evaluation) and ``distributed.json`` (:func:`finish`); every rank seeds torch and its env with
``seed + RANK_SEED_STRIDE * rank``, so rank 0 reproduces a single-process run and the others fly other
starts.
"""

from __future__ import annotations

import copy
import json
import os
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import torch
import torch.distributed as dist

DISTRIBUTED_FILE = "distributed.json"
RANK_SEED_STRIDE = 100_003  # rank r seeds with seed + r * stride: far from seed sweeps and eval's +1000/+5000


@dataclass(frozen=True)
class World:
    """This process's place among torchrun's processes (1 process, rank 0, when not under torchrun)."""

    world_size: int = 1
    rank: int = 0
    local_rank: int = 0
    local_world_size: int = 1

    @property
    def is_distributed(self) -> bool:
        return self.world_size > 1

    @property
    def is_main(self) -> bool:
        return self.rank == 0


def world_from_env(env: Mapping[str, str] | None = None) -> World:
    """torchrun's ``WORLD_SIZE``, ``RANK``, ``LOCAL_RANK``, ``LOCAL_WORLD_SIZE`` (defaults: one process)."""
    env = os.environ if env is None else env
    size = int(env.get("WORLD_SIZE", "1"))
    return World(size, int(env.get("RANK", "0")), int(env.get("LOCAL_RANK", "0")),
                 int(env.get("LOCAL_WORLD_SIZE", str(size))))


def check(cfg: Mapping[str, Any], world: World, cuda_devices: int | None = None) -> None:
    """Reject a distributed setting that cannot work, before any process group or env exists.

    Every rank computes the same answer from the same config, so all of them stop together.

    Raises:
        ValueError: naming the config key (``device``, ``num_envs``) or torchrun's variable at fault.
    """
    if not world.is_distributed:
        return
    if not 0 <= world.rank < world.world_size or not 0 <= world.local_rank < world.local_world_size:
        raise ValueError(f"torchrun: RANK={world.rank}, LOCAL_RANK={world.local_rank} do not fit WORLD_SIZE="
                         f"{world.world_size}, LOCAL_WORLD_SIZE={world.local_world_size}")
    device = str(cfg["device"])
    if device.startswith("cuda"):
        n = torch.cuda.device_count() if cuda_devices is None else cuda_devices
        if device not in ("cuda", f"cuda:{world.local_rank}"):
            raise ValueError(f"device={device}: under torchrun give device=cuda; each process takes cuda:<LOCAL_RANK>")
        if world.local_world_size > n:
            raise ValueError(f"device=cuda: torchrun starts {world.local_world_size} processes on this node but "
                             f"{n} CUDA device(s) are visible; use --nproc_per_node={n} or fewer (or device=cpu)")
    elif device != "cpu":
        raise ValueError(f"device={device}: distributed training runs on cpu (gloo) or cuda (NCCL)")
    num_envs = int(cfg["num_envs"])
    steps = int(cfg["algo"]["num_steps_per_env"])
    mini = int(cfg["algo"]["algorithm"]["num_mini_batches"])
    if (num_envs * steps) % mini:
        raise ValueError(f"num_envs={num_envs} is per process under torchrun (WORLD_SIZE={world.world_size}: "
                         f"{world.world_size * num_envs} vehicles in all): each process's rollout of "
                         f"num_envs x algo.num_steps_per_env = {num_envs * steps} samples must split into "
                         f"algo.algorithm.num_mini_batches={mini} equal mini-batches")


def rank_config(cfg: dict[str, Any], world: World) -> dict[str, Any]:
    """This process's copy of the config: ``device=cuda`` becomes ``cuda:<LOCAL_RANK>``, and ``seed`` (torch
    and the env's generator) becomes ``seed + RANK_SEED_STRIDE * rank``. The config itself when not distributed."""
    if not world.is_distributed:
        return cfg
    out = copy.deepcopy(cfg)
    if str(out["device"]).startswith("cuda"):
        out["device"] = f"cuda:{world.local_rank}"
    out["seed"] = int(cfg["seed"]) + RANK_SEED_STRIDE * world.rank
    return out


def init_cpu_process_group(world: World) -> None:
    """A gloo process group for CPU ranks (rsl-rl's own path initialises NCCL and needs CUDA)."""
    if not dist.is_initialized():
        dist.init_process_group(backend="gloo", rank=world.rank, world_size=world.world_size)


def parameter_spread(modules: list[torch.nn.Module]) -> float:
    """Largest absolute difference of any parameter or buffer between this rank and rank 0 (collective:
    every rank calls it; 0.0 on every rank when all agree)."""
    spread = torch.zeros((), dtype=torch.float64)
    for module in modules:
        for t in module.state_dict().values():
            if not torch.is_floating_point(t):
                continue
            ref = t.detach().clone()
            dist.broadcast(ref, src=0)
            spread = torch.maximum(spread, (t.detach() - ref).abs().max().double().cpu())
    dist.all_reduce(spread, op=dist.ReduceOp.MAX)
    return float(spread)


def finish(runner, world: World, run_dir: str | Path, seed: int, starts: torch.Tensor) -> dict[str, Any] | None:
    """After ``learn``: check that the ranks hold the same parameters, gather each rank's seed and first
    starts, write ``<run_dir>/distributed.json`` on rank 0, and close the process group. Collective.

    Args:
        seed: this rank's seed (:func:`rank_config`). starts: ``(K, 3)`` m, this rank's first start positions.

    Returns:
        The record on rank 0, None elsewhere and when not distributed.
    """
    if not world.is_distributed or not dist.is_initialized():
        return None
    alg = runner.alg
    spread = parameter_spread([alg.actor, alg.critic])
    mine = {"rank": world.rank, "local_rank": world.local_rank, "seed": seed, "device": str(runner.device),
            "first_starts": [[round(float(x), 6) for x in p] for p in starts.cpu()]}
    ranks: list[Any] = [None] * world.world_size
    dist.all_gather_object(ranks, mine)
    record = None
    if world.is_main:
        steps = int(runner.cfg["num_steps_per_env"])
        record = {**asdict(world), "backend": dist.get_backend(), "num_envs_per_rank": runner.env.num_envs,
                  "samples_per_iteration": world.world_size * runner.env.num_envs * steps,
                  "iterations": runner.current_learning_iteration + 1, "max_parameter_spread": spread,
                  "ranks": ranks}
        Path(run_dir, DISTRIBUTED_FILE).write_text(json.dumps(record, indent=1))
    dist.barrier()
    dist.destroy_process_group()
    return record
