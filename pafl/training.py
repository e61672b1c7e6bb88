"""Teacher training with rsl-rl's OnPolicyRunner (PPO), from a plain config dict."""

from __future__ import annotations

import copy
import random
from pathlib import Path
from typing import Any

import numpy as np
import torch
import yaml

from pafl.experiment import build_env, validate
from pafl.logging import runner_logger_cfg


def seed_everything(seed: int) -> None:
    random.seed(seed)
    np.random.seed(seed)
    torch.manual_seed(seed)


def runner_config(cfg: dict[str, Any], run_name: str) -> dict[str, Any]:
    """pafl's config -> the dict rsl-rl's runner takes (a deep copy: the runner writes into it)."""
    algo = copy.deepcopy(cfg["algo"])
    algo["run_name"] = run_name
    algo["logger"] = runner_logger_cfg(cfg.get("logger", {"type": "none"}))
    return algo


def latest_checkpoint(path: str | Path) -> Path:
    """A checkpoint file, or the newest ``model_<it>.pt`` of a run dir."""
    p = Path(path)
    if p.is_file():
        return p
    if p.is_dir():
        ckpts = sorted(p.glob("model_*.pt"), key=lambda f: int(f.stem.split("_")[1]))
        if ckpts:
            return ckpts[-1]
        raise FileNotFoundError(f"checkpoint: no model_<it>.pt in run dir {p}")
    raise FileNotFoundError(f"checkpoint {p} does not exist")


def train(cfg: dict[str, Any], run_dir: str | Path) -> Path:
    """Train a teacher; writes ``config.yaml`` and checkpoints to ``run_dir``; returns the last checkpoint."""
    from rsl_rl.runners import OnPolicyRunner

    run_dir = Path(run_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    resume = cfg["train"].get("resume")
    resume_ckpt = latest_checkpoint(resume) if resume else None  # fail on a missing checkpoint now
    validate(cfg)
    (run_dir / "config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    seed_everything(int(cfg["seed"]))
    env = build_env(cfg)
    runner = OnPolicyRunner(env, runner_config(cfg, str(cfg.get("run_name", "run"))), log_dir=str(run_dir),
                            device=str(cfg["device"]))
    if resume_ckpt is not None:
        runner.load(str(resume_ckpt))
    runner.learn(int(cfg["train"]["max_iterations"]), init_at_random_ep_len=bool(cfg["train"]["init_at_random_ep_len"]))
    ckpt = latest_checkpoint(run_dir)
    if cfg["train"].get("evaluate", False):
        from pafl.eval.evaluate import evaluate, log_to_wandb

        label = cfg["train"].get("label") or "teacher"
        rows = evaluate(cfg, ckpt, run_dir / "eval", label=label)
        print((run_dir / "eval" / "table.md").read_text())
        if cfg.get("logger", {}).get("type") == "wandb":
            import wandb

            if wandb.run is not None:
                wandb.run.finish()
            log_to_wandb(run_dir, rows)
    return ckpt
