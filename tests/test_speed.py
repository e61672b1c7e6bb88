"""pafl.speed: the CPU speed-ups of PPO change no number: training with the gathered minibatches and the kept heap
ends on the same weights, bit for bit, as rsl-rl's own storage."""

from __future__ import annotations

import copy

import torch
from rsl_rl.storage import RolloutStorage

from pafl.runner import PaflRunner
from pafl.speed import GatherStorage, keep_heap, use_gather_storage
from pafl.training import runner_config
from tests.helpers import composed


def _weights(storage_cls: type) -> dict[str, torch.Tensor]:
    from pafl.experiment import build_env

    cfg = copy.deepcopy(composed("experiment=columns_teacher", "logger=none", "num_envs=32",
                                 "algo.num_steps_per_env=8", "train.validate_runs=0"))
    torch.manual_seed(0)
    runner = PaflRunner(build_env(cfg), runner_config(cfg, "t"), log_dir=None)
    runner.alg.storage.__class__ = storage_cls
    runner.learn(3)
    alg = runner.alg
    return {**alg.actor.state_dict(), **{f"critic.{k}": v for k, v in alg.critic.state_dict().items()}}


def test_gathered_minibatches_train_bit_identical_to_rsl_rl_storage():
    a, b = _weights(RolloutStorage), _weights(GatherStorage)
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)


def test_pafl_runner_uses_the_gathered_storage_and_leaves_others_alone():
    class Other(RolloutStorage):
        pass

    class Alg:
        storage = object.__new__(Other)

    use_gather_storage(Alg)
    assert type(Alg.storage) is Other
    Alg.storage = object.__new__(RolloutStorage)
    use_gather_storage(Alg)
    assert type(Alg.storage) is GatherStorage


def test_keep_heap_on_glibc():
    assert keep_heap() is True
