"""Speed-ups of rsl-rl's PPO on the CPU that leave every number it computes unchanged (docs/speed.md).

- :func:`keep_heap`: glibc returns every freed block above its mmap threshold to the kernel and maps it anew on
  the next allocation, so each large temporary of a PPO minibatch (16384 x 128 floats: 8 MB) costs a page fault
  per 4 KB touched again (measured: 9-14 k minor faults per actor+critic forward and backward of one minibatch,
  1.1 k with the heap kept). Allocation only, no arithmetic changes.
- :class:`GatherStorage`: rsl-rl's rollout buffer with the minibatch rows taken by ``index_select`` on each flat
  field instead of advanced indexing of a TensorDict; the same rows from the same permutation (one
  ``torch.randperm`` as rsl-rl draws it), so the same batches bit for bit.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from collections.abc import Generator

import torch
from rsl_rl.storage import RolloutStorage
from tensordict import TensorDict

_M_TRIM_THRESHOLD, _M_MMAP_THRESHOLD = -1, -3  # glibc mallopt parameters (malloc.h)
HEAP_KEEP_BYTES = 1 << 30  # blocks below 1 GiB come from the heap, and the heap is not trimmed below that


def keep_heap(limit: int = HEAP_KEEP_BYTES) -> bool:
    """Keep freed memory in the process (glibc ``mallopt``) so large temporaries do not fault pages in again.

    Process-wide; the resident size stays at its peak. Returns False where the C library is not glibc (nothing
    changed)."""
    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name)
        mallopt = libc.mallopt
    except (OSError, AttributeError, TypeError):
        return False
    return all(bool(mallopt(p, ctypes.c_int(limit))) for p in (_M_MMAP_THRESHOLD, _M_TRIM_THRESHOLD))


class GatherStorage(RolloutStorage):
    """:class:`rsl_rl.storage.RolloutStorage` whose feed-forward minibatches are gathered with ``index_select``.

    Used by :func:`use_gather_storage` on the storage rsl-rl's PPO builds (it adds no state). Recurrent and
    distillation generators are rsl-rl's own.
    """

    def mini_batch_generator(self, num_mini_batches: int, num_epochs: int = 8) -> Generator[RolloutStorage.Batch]:
        if self.training_type != "rl":
            return super().mini_batch_generator(num_mini_batches, num_epochs)
        return self._gathered(num_mini_batches, num_epochs)

    def _gathered(self, num_mini_batches: int, num_epochs: int) -> Generator[RolloutStorage.Batch]:
        batch_size = self.num_envs * self.num_transitions_per_env
        mini = batch_size // num_mini_batches
        # the permutation rsl-rl draws, from the same generator state
        order = torch.randperm(num_mini_batches * mini, requires_grad=False, device=self.device)
        flat = lambda t: t.flatten(0, 1)  # noqa: E731  (views of the contiguous buffers)
        obs = {k: flat(v) for k, v in self.observations.items()}
        fields = {"actions": flat(self.actions), "values": flat(self.values), "returns": flat(self.returns),
                  "old_actions_log_prob": flat(self.actions_log_prob), "advantages": flat(self.advantages)}
        params = tuple(flat(p) for p in self.distribution_params)
        for _ in range(num_epochs):
            for i in range(num_mini_batches):
                idx = order[i * mini:(i + 1) * mini]
                take = lambda t, idx=idx: t.index_select(0, idx)  # noqa: E731
                yield RolloutStorage.Batch(
                    observations=TensorDict({k: take(v) for k, v in obs.items()}, batch_size=[mini],
                                            device=self.device),
                    **{k: take(v) for k, v in fields.items()},
                    old_distribution_params=tuple(take(p) for p in params))


def use_gather_storage(alg) -> None:
    """Give an rsl-rl PPO's rollout storage the gathered minibatches (:class:`GatherStorage`); a storage of
    another class (a plugin's) is left alone."""
    if type(alg.storage) is RolloutStorage:
        alg.storage.__class__ = GatherStorage
