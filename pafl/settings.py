"""The run's own sections, ``train`` and ``eval``, and the vision pipeline's ``student.collect``: each key's type,
default and rule on its field.

``configs/config.yaml`` (``configs/student/*.yaml`` for ``student.collect``) documents each key and shows these
defaults, held equal to them by ``tests/test_configs.py`` and ``tests/test_registry.py``; :mod:`pafl.validation`
checks a config's values against the rules.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pafl.schema import BOOL, COUNT, INDEX, NONNEG, POS, STR, Rule, optional, ranged

PAPER_POLICIES = ("teacher_pa", "state_nonpa", "student_pa", "student_nonpa", "classical")  # classical: SB-MPC
ANNEAL_KEYS = {"iterations": optional(COUNT), "desired_kl": optional(POS), "entropy_coef": optional(NONNEG),
               "restart": BOOL}
STOP_WHEN_KEYS = {"success": Rule("num", lo=0, lo_open=True, hi=1), "checkpoints": COUNT}


@dataclass(frozen=True)
class TrainConfig:
    """The ``train`` section."""

    max_iterations: int = ranged(1500, COUNT)
    resume: str | None = None
    resume_state: bool = ranged(True, BOOL)
    init_at_random_ep_len: bool = ranged(False, BOOL)
    select_from: int | None = ranged(None, optional(INDEX))
    validate_runs: int | None = ranged(20, optional(INDEX))
    anneal: dict[str, Any] | None = ranged(None, keys=ANNEAL_KEYS)  # keys checked by pafl.training.make_anneal
    stop_when: dict[str, Any] | None = ranged(None, keys=STOP_WHEN_KEYS)  # and by make_stop_when
    evaluate: bool = ranged(False, BOOL)
    label: str | None = ranged("teacher", optional(STR))  # None (runs saved before this default): the run's name


@dataclass(frozen=True)
class EvalConfig:
    """The ``eval`` section."""

    runs_per_case: int = ranged(20, COUNT)
    cases: Any = "all"  # "all" or case indices: pafl.experiment.case_indices checks them against the world
    out_dir: str | None = None
    plots: bool = ranged(True, BOOL)
    paper: str = ranged("teacher_pa", Rule("enum", choices=PAPER_POLICIES))
    start: Any = None  # a path_point curriculum's parameters: checked by that registry entry


@dataclass(frozen=True)
class CollectConfig:
    """``student.collect``: the teacher-flown frames (autoencoder data, distillation round 0).

    Attributes:
        num_envs: vehicles flown at once (also each DAgger round's). steps: control steps (50 Hz);
        records = num_envs x steps. start_spread: m, None: ``env.start_spread``. action_noise: std of Gaussian
        noise on the teacher's flown action (labels stay clean; DART).

    Here, not in :mod:`pafl.vision.pipeline`, so that :mod:`pafl.validation` reads its rules without importing the
    vision package (which imports :mod:`pafl.experiment`, which imports validation).
    """

    num_envs: int = ranged(64, COUNT)
    steps: int = ranged(300, COUNT)
    start_spread: float | None = None
    action_noise: float = 0.0
