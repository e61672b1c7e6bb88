"""The guard interface: a watcher that latches per env and an override of the policy's action."""

from __future__ import annotations

import torch

from pafl.dynamics import QuadParams, QuadState
from pafl.registry import GUARDS
from pafl.worlds import World

REASONS = ("tilt", "low", "contact", "bounds")  # bit i of a reason mask is REASONS[i]


class Guard:
    """Watches the state; once an env's watcher fires, the guard flies that env until its reset.

    Args:
        quad: the nominal vehicle model (what the guard believes it flies). world: obstacles and bounds.
        num_envs: batch size. device: torch device.
    """

    def __init__(self, quad: QuadParams, world: World, num_envs: int, device: str | torch.device = "cpu"):
        self.quad, self.world, self.num_envs = quad, world, num_envs
        self.device = torch.device(device)
        self.active = torch.zeros(num_envs, dtype=torch.bool, device=self.device)
        self.reason = torch.zeros(num_envs, dtype=torch.long, device=self.device)  # mask at take-over
        # at take-over: the braking room to spare on the guard's own model (m, :meth:`assess`);
        # > 0 means braking could still stop short of what lay ahead (NaN: not assessed)
        self.margin = torch.full((num_envs,), float("nan"), device=self.device)

    @property
    def enabled(self) -> bool:
        return True

    def reset(self, ids: torch.Tensor) -> None:
        """Hand envs ``ids`` back to the policy (new episodes)."""
        self.active[ids] = False
        self.reason[ids] = 0
        self.margin[ids] = float("nan")

    def __call__(self, state: QuadState, action: torch.Tensor,
                 goal: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """The action ``(N, 4)`` to apply and the override mask ``(N,)`` (envs the guard flies now).

        ``action`` is what reaches the vehicle from the policy (after any transfer delay); where the guard
        flies, its own command replaces it undelayed (it is the onboard safety controller). ``goal``
        ``(N, 3)``: the goal position of envs whose next target is the goal, NaN rows elsewhere (None:
        unknown); the watcher uses it not to fire on an arrival.
        """
        reason = self.watch(state, goal)
        new = (reason != 0) & ~self.active
        if new.any():
            self.reason[new] = reason[new]
            self.active |= new
            self.take_over(state, new)
        if not self.active.any():
            return action, self.active.clone()
        return torch.where(self.active[:, None], self.recover(state), action), self.active.clone()

    def watch(self, state: QuadState, goal: torch.Tensor | None = None) -> torch.Tensor:
        """``(N,)`` reason mask, bit ``i`` for ``REASONS[i]``; 0 where the state is safe."""
        return torch.zeros(self.num_envs, dtype=torch.long, device=self.device)

    def take_over(self, state: QuadState, new: torch.Tensor) -> None:
        """Called once for the envs ``new`` ``(N,)`` bool that the guard takes over in this step; sets ``margin``."""
        self.margin[new] = self.assess(state, new)

    def assess(self, state: QuadState, ids: torch.Tensor | None = None) -> torch.Tensor:
        """The braking room to spare of envs ``ids`` (bool ``(N,)``; None: all), m: > 0 where braking now, on this
        guard's vehicle model, could still stop short of obstacles and the flight volume's faces; NaN: not
        assessed. Evaluation asks a guard built on the flown vehicle which crashes were preventable."""
        n = self.num_envs if ids is None else int(ids.sum())
        return torch.full((n,), float("nan"), device=self.device)

    def recover(self, state: QuadState) -> torch.Tensor:
        """``(N, 4)`` normalised CTBR actions of the recovery controller."""
        raise NotImplementedError

    @staticmethod
    def reasons(mask: int) -> list[str]:
        return [r for i, r in enumerate(REASONS) if mask >> i & 1]


@GUARDS.register("none")
class NoGuard(Guard):
    """Never takes over."""

    @property
    def enabled(self) -> bool:
        return False

    def __call__(self, state: QuadState, action: torch.Tensor,
                 goal: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        return action, self.active


def build_guard(section: dict | None, quad: QuadParams, world: World, num_envs: int,
                device: str | torch.device = "cpu") -> Guard:
    """The guard of a ``guard`` config section (``{"name": ..., **params}``; None: the entry ``none``)."""
    return GUARDS.build_section(section, "guard", quad=quad, world=world, num_envs=num_envs, device=device)
