"""Shared by the trust tests: running the CLIs, tiny budgets, and hostile files."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import torch

BIN = Path(sys.executable).parent
REPO = Path(__file__).resolve().parents[2]
TINY = ["experiment=columns_teacher", "logger=none", "num_envs=16", "algo.num_steps_per_env=8",
        "train.max_iterations=2", "algo.save_interval=1", "train.validate_runs=0"]


def cli_env(**extra: str) -> dict[str, str]:
    return {**os.environ, "WANDB_MODE": "offline", "PAFL_CONFIG_DIR": str(REPO / "configs"), "OMP_NUM_THREADS": "1",
            **extra}


def run(cmd: list[str], cwd: Path, check: bool = True, **env: str) -> subprocess.CompletedProcess:
    p = subprocess.run(cmd, cwd=cwd, env=cli_env(**env), capture_output=True, text=True, timeout=300)
    if check and p.returncode != 0:
        raise AssertionError(f"{cmd} failed ({p.returncode}):\n{p.stdout[-3000:]}\n{p.stderr[-3000:]}")
    return p


def train(cwd: Path, run_dir: Path, *overrides: str, check: bool = True) -> subprocess.CompletedProcess:
    return run([str(BIN / "pafl-train"), *TINY, *overrides, f"hydra.run.dir={run_dir}"], cwd=cwd, check=check)


class Payload:
    """Unpickling this runs ``touch <marker>``: what a hostile checkpoint would do with a shell."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        return (os.system, (f"touch {self.marker}",))


def malicious_copy(checkpoint: Path, out: Path, marker: Path) -> Path:
    """``checkpoint`` with a payload in its ``infos`` (the rest loads as weights), written to ``out``."""
    state = torch.load(checkpoint, weights_only=True)
    if "infos" in state:
        state["infos"] = {"note": Payload(marker)}
    else:
        state["info"] = {"note": Payload(marker)}
    torch.save(state, out)
    return out


def visible_lines(text: str) -> list[str]:
    """The non-empty lines a terminal would show: a progress bar erased with ``\r`` leaves nothing."""
    return [s for ln in text.split("\n") if (s := ln.split("\r")[-1]).strip()]


def error_lines(stderr: str) -> list[str]:
    """The lines a CLI left on stderr, less warnings."""
    return [ln for ln in visible_lines(stderr) if "warning" not in ln.lower()]
