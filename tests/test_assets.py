"""Every shipped run dir (assets/) still passes the checks pafl-eval makes before flying it: a change of a
config rule or default must not lock out the checkpoints shipped under older settings."""

from __future__ import annotations

from pathlib import Path

import pytest

from pafl.cli.common import load_run_config
from pafl.experiment import eval_settings, train_settings
from pafl.validation import check_values

ROOT = Path(__file__).resolve().parents[1]
RUN_DIRS = sorted(p.parent for p in (ROOT / "assets").rglob("config.yaml"))


def test_there_are_shipped_runs():
    assert len(RUN_DIRS) >= 10


@pytest.mark.parametrize("run_dir", RUN_DIRS, ids=lambda p: str(p.relative_to(ROOT / "assets")))
def test_shipped_config_passes_the_evaluation_checks(run_dir):
    cfg = load_run_config(run_dir)
    check_values(cfg)
    train_settings(cfg), eval_settings(cfg)  # the strict reads of the train and eval sections
    assert any(run_dir.glob("model_*.pt")), f"{run_dir}: no checkpoint beside its config.yaml"
