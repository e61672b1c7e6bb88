"""Case samplers: which of a multi-case env's cases (``env.cases``) each reset flies.

A sampler draws a case per reset and may learn from outcomes. ``uniform`` is the default; ``balanced``
draws the cases that fail more often more often, so that one policy does not learn the easy cases first
and forget the hard one.
"""

from __future__ import annotations

import torch

from pafl.curricula.strategies import NoState
from pafl.registry import CASE_SAMPLERS


class CaseSampler(NoState):
    """Interface: :meth:`setup` once with the number of cases, :meth:`sample` per reset, :meth:`update` with
    the outcomes of finished episodes."""

    num_cases: int = 1

    def setup(self, num_cases: int, device: torch.device) -> None:
        self.num_cases = num_cases

    def sample(self, n: int, generator: torch.Generator, device: torch.device) -> torch.Tensor:
        """``(n,)`` long: a case slot (0..num_cases-1, an index into ``env.cases``) per reset."""
        raise NotImplementedError

    def update(self, slot: torch.Tensor, success: torch.Tensor) -> None:
        """``slot`` ``(M,)`` long and ``success`` ``(M,)`` bool of episodes that started at their case start."""


@CASE_SAMPLERS.register("uniform")
class UniformCases(CaseSampler):
    """Every case equally likely at every reset."""

    def sample(self, n, generator, device):
        return torch.randint(self.num_cases, (n,), generator=generator, device=device)


@CASE_SAMPLERS.register("balanced")
class BalancedCases(CaseSampler):
    """Draw case ``c`` with probability ∝ ``floor + (1 - success_c)``, ``success_c`` an exponential moving
    average (weight ``ema`` per finished episode batch) of the success from that case's start.

    Args:
        floor: weight every case keeps when it always succeeds (> 0 keeps solved cases in the mix).
        ema: weight of the newest batch of outcomes in the moving average, in (0, 1].
    """

    def __init__(self, floor: float = 0.5, ema: float = 0.05):
        if floor <= 0.0 or not 0.0 < ema <= 1.0:
            raise ValueError(f"balanced case sampler: need floor > 0 (got {floor}) and 0 < ema <= 1 (got {ema})")
        self.floor, self.ema = floor, ema

    def setup(self, num_cases, device):
        super().setup(num_cases, device)
        self.success = torch.zeros(num_cases, device=device)

    def sample(self, n, generator, device):
        w = self.floor + (1.0 - self.success)
        return torch.multinomial(w, n, replacement=True, generator=generator)

    def update(self, slot, success):
        if not len(slot):
            return
        won = torch.zeros_like(self.success).index_add_(0, slot, success.float())
        seen = torch.zeros_like(self.success).index_add_(0, slot, torch.ones_like(success, dtype=torch.float))
        had = seen > 0
        self.success[had] = (1 - self.ema) * self.success[had] + self.ema * won[had] / seen[had]

    def state_dict(self):
        return {"success": self.success.tolist()}

    def load_state_dict(self, state):
        if sorted(state) != ["success"] or len(state["success"]) != self.num_cases:
            raise ValueError(f"balanced: a saved state {sorted(state)} does not fit this env's "
                             f"{self.num_cases} case(s)")
        self.success = torch.tensor(state["success"], dtype=self.success.dtype, device=self.success.device)

    def state(self):
        return {f"Curriculum/case{c}_success_ema": float(v) for c, v in enumerate(self.success)}
