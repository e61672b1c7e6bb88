"""pafl.distributed: torchrun's variables, the checks that stop a distributed run before it starts, and each
rank's device and seed."""

from __future__ import annotations

import pytest

from pafl import distributed
from pafl.distributed import RANK_SEED_STRIDE, World
from tests.helpers import composed

TWO = World(world_size=2, rank=1, local_rank=1, local_world_size=2)


def _cfg(**over):
    import copy

    cfg = copy.deepcopy(composed("experiment=columns_teacher", "logger=none", "num_envs=16",
                                 "algo.num_steps_per_env=8"))
    cfg.update(over)
    return cfg


def test_world_from_torchrun_variables():
    w = distributed.world_from_env({"WORLD_SIZE": "4", "RANK": "3", "LOCAL_RANK": "1", "LOCAL_WORLD_SIZE": "2"})
    assert (w.world_size, w.rank, w.local_rank, w.local_world_size) == (4, 3, 1, 2)
    assert w.is_distributed and not w.is_main
    one = distributed.world_from_env({})
    assert not one.is_distributed and one.is_main


def test_rank_config_moves_seed_and_cuda_device_and_leaves_rank_0_alone():
    cfg = _cfg(seed=3, device="cuda")
    local = distributed.rank_config(cfg, TWO)
    assert local["seed"] == 3 + RANK_SEED_STRIDE and local["device"] == "cuda:1"
    assert cfg["seed"] == 3 and cfg["device"] == "cuda"  # the caller's config is untouched
    zero = distributed.rank_config(cfg, World(2, 0, 0, 2))
    assert zero["seed"] == 3 and zero["device"] == "cuda:0"
    assert distributed.rank_config(cfg, World()) is cfg  # one process: the config as it is


def test_cuda_without_enough_devices_names_the_key():
    with pytest.raises(ValueError, match=r"device=cuda: torchrun starts 2 processes on this node but 0 CUDA"):
        distributed.check(_cfg(device="cuda"), TWO, cuda_devices=0)
    distributed.check(_cfg(device="cuda"), TWO, cuda_devices=2)
    with pytest.raises(ValueError, match=r"device=cuda:0: under torchrun give device=cuda"):
        distributed.check(_cfg(device="cuda:0"), TWO, cuda_devices=2)


def test_rollout_that_does_not_split_into_mini_batches_names_num_envs():
    cfg = _cfg(num_envs=15)
    cfg["algo"]["num_steps_per_env"] = 5  # 75 samples per rank, 4 mini-batches
    with pytest.raises(ValueError, match=r"num_envs=15 is per process under torchrun \(WORLD_SIZE=2: 30 vehicles"):
        distributed.check(cfg, TWO)
    distributed.check(cfg, World())  # one process: rsl-rl's own business


def test_ranks_that_do_not_fit_the_world_are_refused():
    with pytest.raises(ValueError, match="RANK=2, LOCAL_RANK=0 do not fit WORLD_SIZE=2"):
        distributed.check(_cfg(), World(2, 2, 0, 2))
