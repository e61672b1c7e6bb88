"""The PPO iteration profile (pafl.train_profile): every part timed, the parts adding up to what the runner logs,
every patched method restored; and training reruns bit-identical at a fixed seed and thread count."""

from __future__ import annotations

import copy

import torch

from pafl.runner import PaflRunner
from pafl.train_profile import COLLECTION_PARTS, UPDATE_PARTS, IterationProfile, median_parts, profile_iterations
from pafl.training import runner_config
from tests.helpers import composed

SMALL = ("experiment=columns_teacher", "logger=none", "num_envs=32", "algo.num_steps_per_env=8",
         "train.validate_runs=0")


def _runner(*extra: str, seed: int = 0) -> PaflRunner:
    from pafl.experiment import build_env

    cfg = copy.deepcopy(composed(*SMALL, *extra))
    torch.manual_seed(seed)
    return PaflRunner(build_env(cfg), runner_config(cfg, "t"), log_dir=None)


def test_profile_times_every_part_and_adds_up():
    runner = _runner()
    parts = median_parts(profile_iterations(runner, 2))
    assert set(COLLECTION_PARTS) | set(UPDATE_PARTS) <= set(parts)
    for k in ("env_step", "actor_forward", "critic_forward", "storage", "minibatch_gather", "backward", "optimiser",
              "kl_schedule", "normaliser_update", "returns", "forward_loss"):
        assert parts[k] > 0.0, k
    assert parts["obs_normalisers"] < parts["actor_forward"] + parts["critic_forward"]
    assert parts["iteration"] == parts["collection"] + parts["update"]
    for name, keys in (("collection", COLLECTION_PARTS), ("update", UPDATE_PARTS)):
        assert abs(sum(parts[k] for k in keys) - parts[name]) < 0.05 * parts[name] + 1e-3, name


def test_profile_restores_what_it_wraps():
    runner = _runner()
    alg, env = runner.alg, runner.env
    before = (type(runner.logger).log, torch.Tensor.backward, torch.nn.utils.clip_grad_norm_)
    pairs = ((env, "step"), (alg, "act"), (alg, "update"), (alg, "compute_returns"), (alg.actor, "forward"),
             (alg.storage, "mini_batch_generator"), (alg.optimizer, "zero_grad"))
    own = [name in vars(obj) and vars(obj)[name] for obj, name in pairs]  # PaflRunner's annealed update is its own
    with IterationProfile(runner):
        runner.learn(1)
    assert [name in vars(obj) and vars(obj)[name] for obj, name in pairs] == own
    assert (type(runner.logger).log, torch.Tensor.backward, torch.nn.utils.clip_grad_norm_) == before


def test_training_reruns_bit_identical_at_a_fixed_seed_and_thread_count():
    def weights() -> dict[str, torch.Tensor]:
        runner = _runner()
        runner.learn(3)
        return {**runner.alg.actor.state_dict(), **{f"c.{k}": v for k, v in runner.alg.critic.state_dict().items()}}

    a, b = weights(), weights()
    assert a.keys() == b.keys() and all(torch.equal(a[k], b[k]) for k in a)
