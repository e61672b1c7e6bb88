"""Curriculum strategies.

A curriculum decides, for envs being reset, which start from the case start (the task that is
evaluated) and which from a state along the guiding path, and updates itself from the measured
success of episodes that started at the case start.
"""

from __future__ import annotations

import torch

from pafl.registry import CURRICULA


class NoState:
    """What a component without state to log or resume answers (curricula and case samplers share it)."""

    def state(self) -> dict[str, float]:
        """Scalars to log under ``Curriculum/``."""
        return {}

    def state_dict(self) -> dict[str, list]:
        """What a resumed run needs to go on where this one stopped (saved in checkpoints); plain lists."""
        return {}

    def load_state_dict(self, state: dict[str, list]) -> None:
        """Take back :meth:`state_dict` (after ``setup``); a state of another shape raises ValueError."""
        if state:
            raise ValueError(f"{type(self).__name__} keeps no state; got {sorted(state)}")


class Curriculum(NoState):
    """Interface: ``along_path`` picks resets that start along the path; ``update`` sees outcomes.

    A multi-case env calls :meth:`setup` with its number of cases and passes each reset's and outcome's case
    slot (0..num_cases-1), so a strategy may keep its state per case.
    """

    num_cases: int = 1

    def setup(self, num_cases: int) -> None:
        self.num_cases = num_cases

    def along_path(self, n: int, generator: torch.Generator, device: torch.device,
                   slot: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor]:
        """For ``n`` resets (of case slots ``slot`` ``(n,)``): a mask ``(n,)`` of those that start along the
        path, and their path fraction ``(n,)`` in [0, 1)."""
        return torch.zeros(n, dtype=torch.bool, device=device), torch.zeros(n, device=device)

    def along_path_speed(self, n: int, generator: torch.Generator, device: torch.device,
                         slot: torch.Tensor | None = None) -> torch.Tensor | None:
        """Speeds ``(n,)`` m/s along the path tangent for ``n`` resets that start along the path (case slots
        ``slot``), or None: at hover (the default; nothing is drawn, so the env's random stream is unchanged)."""
        return None

    def update(self, success: torch.Tensor, slot: torch.Tensor | None = None) -> None:
        """Outcomes ``(M,)`` bool of episodes that started at the case start and just ended (their case slots
        ``slot`` ``(M,)``)."""


@CURRICULA.register("none")
class NoCurriculum(Curriculum):
    """Every episode starts around the case start."""


@CURRICULA.register("path_starts")
class PathStarts(Curriculum):
    """Start a share of episodes at random points along the guiding path, facing along it: at hover, or
    (``speed`` > 0) already flying along the path tangent.

    The share begins at ``fraction`` and is multiplied by ``decay`` each time the success rate of
    episodes from the case start, over the last ``window`` of them, reaches ``success_to_advance``;
    it never goes below ``min_fraction``. Long tracks (Racing MW) learn their later gates early.
    In a multi-case env every case keeps its own share, window and advances.

    Args:
        fraction: initial share of resets along the path.
        decay: factor applied to the share at each advance.
        min_fraction: floor of the share.
        success_to_advance: success rate that triggers an advance.
        window: episodes from the case start per measurement.
        max_progress: starts are drawn in [0, max_progress) of the path length.
        speed: a path start moves along the path tangent at a speed drawn uniformly in [0, speed) m/s (0: at
            hover). Why: a policy that arrives at a turn fast from the case start meets states its hover starts
            never showed it (the Office teachers that overshoot the door before case 1's goal); moving starts
            put it there at every speed, so braking before the turn is learned where it is needed.
    """

    def __init__(self, fraction: float = 0.5, decay: float = 0.5, min_fraction: float = 0.05,
                 success_to_advance: float = 0.7, window: int = 2000, max_progress: float = 0.9,
                 speed: float = 0.0):
        if not 0.0 <= min_fraction <= fraction <= 1.0 or not 0.0 < decay <= 1.0:
            raise ValueError("path_starts: need 0 <= min_fraction <= fraction <= 1 and 0 < decay <= 1")
        if not speed >= 0.0:
            raise ValueError(f"path_starts: speed={speed} must be >= 0 m/s")
        self.fraction, self.decay, self.min_fraction = fraction, decay, min_fraction
        self.success_to_advance, self.window, self.max_progress = success_to_advance, window, max_progress
        self.speed = float(speed)
        self.setup(1)

    def setup(self, num_cases: int) -> None:
        super().setup(num_cases)
        self.fractions = [self.fraction] * num_cases
        self._seen, self._won, self._advances = [0] * num_cases, [0] * num_cases, [0] * num_cases

    @property
    def advances(self) -> int:
        return sum(self._advances)

    def along_path(self, n, generator, device, slot=None):
        u = torch.rand(n, generator=generator, device=device)
        frac = torch.rand(n, generator=generator, device=device) * self.max_progress
        share = torch.tensor(self.fractions, device=device)[slot if slot is not None else 0]
        return u < share, frac

    def along_path_speed(self, n, generator, device, slot=None):
        if self.speed == 0.0:
            return None
        return torch.rand(n, generator=generator, device=device) * self.speed

    def update(self, success: torch.Tensor, slot: torch.Tensor | None = None) -> None:
        slots = slot.tolist() if slot is not None else [0] * int(success.numel())
        for c in set(slots):
            won = success[slot == c] if slot is not None else success
            self._seen[c] += int(won.numel())
            self._won[c] += int(won.sum())
            if self._seen[c] >= self.window:
                if self._won[c] / self._seen[c] >= self.success_to_advance and self.fractions[c] > self.min_fraction:
                    self.fractions[c] = max(self.min_fraction, self.fractions[c] * self.decay)
                    self._advances[c] += 1
                self._seen[c], self._won[c] = 0, 0

    def state_dict(self):
        return {"fractions": list(self.fractions), "seen": list(self._seen), "won": list(self._won),
                "advances": list(self._advances)}

    def load_state_dict(self, state):
        if sorted(state) != ["advances", "fractions", "seen", "won"] or any(len(v) != self.num_cases
                                                                            for v in state.values()):
            raise ValueError(f"path_starts: a saved state for {len(state.get('fractions', []))} case(s) and keys "
                             f"{sorted(state)} does not fit this env's {self.num_cases} case(s)")
        self.fractions = [float(f) for f in state["fractions"]]
        self._seen, self._won = [int(v) for v in state["seen"]], [int(v) for v in state["won"]]
        self._advances = [int(v) for v in state["advances"]]

    def state(self):
        out = {"Curriculum/path_start_fraction": sum(self.fractions) / self.num_cases,
               "Curriculum/advances": float(self.advances)}
        if self.num_cases > 1:
            out.update({f"Curriculum/path_start_fraction_case{c}": f for c, f in enumerate(self.fractions)})
        return out
