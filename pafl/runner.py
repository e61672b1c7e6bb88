"""pafl's rsl-rl runner: :class:`OnPolicyRunner` plus deterministic validation at every checkpoint.

rsl-rl logs the *stochastic* policy's episodes; what evaluation flies is the deterministic mean. The two
can differ a lot between neighbouring checkpoints (docs/results.md), so every time the runner saves a
checkpoint, :class:`PaflRunner` flies the deterministic policy on fixed validation starts and logs
``Eval/success_rate``, ``Eval/time_mean_s`` (and per case ``Eval/success_case<c>``) to the run's writer
(wandb and tensorboard alike), and appends the record to ``<run dir>/validation.json``.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

from rsl_rl.runners import OnPolicyRunner

VALIDATION_FILE = "validation.json"

# (policy) -> {"success_rate": float, "time_mean_s": float | None, "cases": {case: success_rate}}
Validator = Callable[[Callable[[Any], Any]], dict[str, Any]]


class PaflRunner(OnPolicyRunner):
    """rsl-rl's on-policy runner with a validation hook on every save.

    Args:
        validator: flies a deterministic policy and scores it (:func:`pafl.training.make_validator`);
            None validates nothing.
        Others as :class:`rsl_rl.runners.OnPolicyRunner`.
    """

    def __init__(self, env, train_cfg: dict, log_dir: str | None = None, device: str = "cpu",
                 validator: Validator | None = None) -> None:
        super().__init__(env, train_cfg, log_dir=log_dir, device=device)
        self.validator = validator
        self._validated: set[int] = set()

    def save(self, path: str, infos: dict | None = None) -> None:
        super().save(path, infos)
        it = self.current_learning_iteration
        if self.validator is None or it in self._validated or self.logger.log_dir is None:
            return
        self._validated.add(it)
        record = self.validate()
        record = {"iteration": it, "checkpoint": Path(path).name, **record}
        f = Path(self.logger.log_dir) / VALIDATION_FILE
        history = json.loads(f.read_text()) if f.is_file() else []
        history = [r for r in history if r["iteration"] != it] + [record]
        f.write_text(json.dumps(history, indent=1))
        w = self.logger.writer
        if w is not None:
            w.add_scalar("Eval/success_rate", record["success_rate"], it)
            if record.get("time_mean_s") is not None:
                w.add_scalar("Eval/time_mean_s", record["time_mean_s"], it)
            for c, rate in record.get("cases", {}).items():
                w.add_scalar(f"Eval/success_case{c}", rate, it)

    def validate(self) -> dict[str, Any]:
        """Fly the current deterministic policy through the validator, then return to training mode."""
        policy = self.get_inference_policy(device=self.device)
        try:
            return self.validator(policy)
        finally:
            self.alg.train_mode()


def load_validation(run_dir: str | Path) -> list[dict[str, Any]]:
    """The validation records of a run, by iteration ([] when it validated nothing)."""
    f = Path(run_dir) / VALIDATION_FILE
    return sorted(json.loads(f.read_text()), key=lambda r: r["iteration"]) if f.is_file() else []
