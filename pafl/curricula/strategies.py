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

    def episode_ends(self, fraction: torch.Tensor, success: torch.Tensor, slot: torch.Tensor | None = None) -> None:
        """Every episode that just ended, wherever it started: its progress fraction s(p) / path length ``(M,)``
        at the end, its outcome ``(M,)`` bool and case slot ``(M,)``. The env calls it where a strategy has it
        (a plugin written before it existed need not)."""


@CURRICULA.register("none")
class NoCurriculum(Curriculum):
    """Every episode starts around the case start."""


@CURRICULA.register("path_point")
class PathPoint(Curriculum):
    """Every episode starts at one point of the guiding path, ``fraction`` of its length along it, facing along
    it and moving along its tangent at ``speed`` m/s (0: at hover).

    Why: a diagnosis, not a training curriculum: where a policy fails from the case start, flights from a chosen
    point show whether it fails on a stretch itself or only on how it arrives there (``eval.start``,
    docs/configs.md). The start is exact (no spread), so a deterministic policy flies every run alike.
    """

    def __init__(self, fraction: float = 0.0, speed: float = 0.0):
        if not 0.0 <= fraction < 1.0:
            raise ValueError(f"path_point: fraction={fraction} must be in [0, 1) of the path length")
        if not speed >= 0.0:
            raise ValueError(f"path_point: speed={speed} must be >= 0 m/s")
        self.fraction, self.speed = float(fraction), float(speed)

    def along_path(self, n, generator, device, slot=None):
        return torch.ones(n, dtype=torch.bool, device=device), torch.full((n,), self.fraction, device=device)

    def along_path_speed(self, n, generator, device, slot=None):
        return torch.full((n,), self.speed, device=device) if self.speed > 0.0 else None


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
        focus: share of path starts drawn just before where recent failed episodes ended (the rest uniformly
            along the path). Why: on a long track one hard stretch holds learning back (Racing MW's split-S,
            where flights from the case start left the arena or missed the gate below for 500 iterations)
            while uniform starts put a few per cent of resets there; focused starts put many there, and
            follow the failures as they move on. 0 (the default) draws nothing more.
        focus_lead: a focused start lies a path fraction drawn in [0, focus_lead) before a failure's end.
        focus_memory: failures remembered per case (the newest).
        clearance: m; a path start whose point lies nearer than this to an obstacle of its layout starts from
            its case start instead (the env checks it with the world's SDF). Why: a guiding path that keeps
            clear of the floor and roof only (``world.route_around=structure``) crosses columns and furniture,
            and a start inside one is a crash no policy can avoid. 0 (the default) checks nothing, as paths
            planned around every obstacle keep their own clearance.
    """

    def __init__(self, fraction: float = 0.5, decay: float = 0.5, min_fraction: float = 0.05,
                 success_to_advance: float = 0.7, window: int = 2000, max_progress: float = 0.9,
                 speed: float = 0.0, focus: float = 0.0, focus_lead: float = 0.05, focus_memory: int = 1000,
                 clearance: float = 0.0):
        if not 0.0 <= min_fraction <= fraction <= 1.0 or not 0.0 < decay <= 1.0:
            raise ValueError("path_starts: need 0 <= min_fraction <= fraction <= 1 and 0 < decay <= 1")
        if not speed >= 0.0:
            raise ValueError(f"path_starts: speed={speed} must be >= 0 m/s")
        if not 0.0 <= focus <= 1.0 or not 0.0 <= focus_lead < 1.0 or not focus_memory >= 1:
            raise ValueError(f"path_starts: need 0 <= focus={focus} <= 1, 0 <= focus_lead={focus_lead} < 1 and "
                             f"focus_memory={focus_memory} >= 1")
        self.focus, self.focus_lead, self.focus_memory = float(focus), float(focus_lead), int(focus_memory)
        self.fraction, self.decay, self.min_fraction = fraction, decay, min_fraction
        self.success_to_advance, self.window, self.max_progress = success_to_advance, window, max_progress
        if not clearance >= 0.0:
            raise ValueError(f"path_starts: clearance={clearance} must be >= 0 m")
        self.speed, self.clearance = float(speed), float(clearance)
        self.setup(1)

    def setup(self, num_cases: int) -> None:
        super().setup(num_cases)
        self.fractions = [self.fraction] * num_cases
        self._seen, self._won, self._advances = [0] * num_cases, [0] * num_cases, [0] * num_cases
        self._failures: list[list[float]] = [[] for _ in range(num_cases)]  # end fractions, oldest first

    @property
    def advances(self) -> int:
        return sum(self._advances)

    def along_path(self, n, generator, device, slot=None):
        u = torch.rand(n, generator=generator, device=device)
        frac = torch.rand(n, generator=generator, device=device) * self.max_progress
        share = torch.tensor(self.fractions, device=device)[slot if slot is not None else 0]
        if self.focus > 0.0:  # drawn only when focused, so a run without it keeps its random stream
            frac = self._focused(frac, generator, slot)
        return u < share, frac

    def _focused(self, frac: torch.Tensor, generator: torch.Generator, slot: torch.Tensor | None) -> torch.Tensor:
        """``frac`` with a ``focus`` share replaced by a remembered failure's end minus a lead (cases with no
        failure remembered keep their uniform draws)."""
        n, device = frac.numel(), frac.device
        pick = torch.rand(n, generator=generator, device=device)
        which = torch.rand(n, generator=generator, device=device)
        lead = torch.rand(n, generator=generator, device=device) * self.focus_lead
        slots = slot if slot is not None else torch.zeros(n, dtype=torch.long, device=device)
        out = frac.clone()
        for c, ends in enumerate(self._failures):
            mine = (slots == c) & (pick < self.focus)
            if not ends or not mine.any():
                continue
            table = torch.tensor(ends, device=device)
            i = (which[mine] * len(ends)).long().clamp(max=len(ends) - 1)
            out[mine] = (table[i] - lead[mine]).clamp(0.0, self.max_progress * (1 - 1e-6))
        return out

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

    def episode_ends(self, fraction, success, slot=None):
        if self.focus == 0.0:
            return
        failed = ~success
        ends = fraction[failed].tolist()
        slots = slot[failed].tolist() if slot is not None else [0] * len(ends)
        for f, c in zip(ends, slots):
            self._failures[c].append(float(f))
        for c in set(slots):
            del self._failures[c][: max(0, len(self._failures[c]) - self.focus_memory)]

    def state_dict(self):
        return {"fractions": list(self.fractions), "seen": list(self._seen), "won": list(self._won),
                "advances": list(self._advances), "failures": [list(f) for f in self._failures]}

    def load_state_dict(self, state):
        state = {"failures": [[] for _ in range(self.num_cases)], **state}  # saved before focus existed: none
        if sorted(state) != ["advances", "failures", "fractions", "seen", "won"] or any(
                len(v) != self.num_cases for v in state.values()):
            raise ValueError(f"path_starts: a saved state for {len(state.get('fractions', []))} case(s) and keys "
                             f"{sorted(state)} does not fit this env's {self.num_cases} case(s)")
        self.fractions = [float(f) for f in state["fractions"]]
        self._seen, self._won = [int(v) for v in state["seen"]], [int(v) for v in state["won"]]
        self._advances = [int(v) for v in state["advances"]]
        self._failures = [[float(f) for f in ends][-self.focus_memory:] for ends in state["failures"]]

    def state(self):
        out = {"Curriculum/path_start_fraction": sum(self.fractions) / self.num_cases,
               "Curriculum/advances": float(self.advances)}
        if self.num_cases > 1:
            out.update({f"Curriculum/path_start_fraction_case{c}": f for c, f in enumerate(self.fractions)})
        if self.focus > 0.0:  # where along the path the remembered failures ended (what focused starts aim at)
            ends = sorted(f for case in self._failures for f in case)
            if ends:
                out["Curriculum/failure_fraction_median"] = ends[len(ends) // 2]
        return out
