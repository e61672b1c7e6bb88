"""Composing pafl's configs outside a Hydra app, and reading back the config a run saved.

The one library module that runs Hydra's compose (with :mod:`pafl.plugin_configs`, which puts plugins' config
groups on Hydra's search path): the console commands (``pafl-train`` and the rest), the tests and the library's
tools that build from an experiment name (``pafl-bench``'s device benchmark, Table III's sweeps) compose here.
Below it the library takes the plain dict :func:`compose` returns.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from hydra import compose as hydra_compose
from hydra import initialize_config_dir
from omegaconf import DictConfig, OmegaConf

from pafl import plugin_configs


def config_dir() -> str:
    """``$PAFL_CONFIG_DIR``, else the repository's ``configs/`` beside the package."""
    env = os.environ.get("PAFL_CONFIG_DIR")
    d = Path(env) if env else Path(__file__).resolve().parents[1] / "configs"
    if not (d / "config.yaml").is_file():
        raise FileNotFoundError(f"no configs/config.yaml under {d}; set PAFL_CONFIG_DIR to the configs folder")
    return str(d)


def to_plain(cfg: DictConfig) -> dict[str, Any]:
    """Resolved plain dict without Hydra's own node."""
    d = OmegaConf.to_container(cfg, resolve=True)
    d.pop("hydra", None)
    return d


def compose(overrides: list[str] | None = None) -> dict[str, Any]:
    """Compose ``configs/config.yaml`` with overrides, outside a Hydra app (tests, tools)."""
    plugin_configs.register()  # plugins' config groups (reward=<plugin option>, experiment=<plugin experiment>)
    with initialize_config_dir(config_dir=config_dir(), version_base="1.3"):
        return to_plain(hydra_compose("config", overrides=list(overrides or [])))


def load_run_config(path: str | Path) -> dict[str, Any]:
    """The resolved config a run saved (``<run dir>/config.yaml``)."""
    p = Path(path)
    f = p / "config.yaml" if p.is_dir() else p
    if not f.is_file():
        raise FileNotFoundError(f"no resolved config at {f}")
    return OmegaConf.to_container(OmegaConf.load(f), resolve=True)


def sweep_overrides(launcher: str | None, jobs: int, cpus: int | None = None) -> list[str]:
    """Hydra overrides that run a sweep of ``jobs`` jobs on ``launcher`` (None or ``basic``: one after another)
    with at most one job per core and the cores shared out: joblib's ``n_jobs`` and submitit_local's
    ``cpus_per_task`` set here; ``slurm`` / ``submitit_slurm`` take their own settings (one node per job)."""
    if launcher in (None, "basic"):
        return []
    cpus = cpus or os.cpu_count() or 1
    parallel = max(1, min(jobs, cpus))
    over = [f"hydra/launcher={launcher}"]
    if launcher == "joblib":
        over.append(f"hydra.launcher.n_jobs={parallel}")
    elif launcher == "submitit_local":
        over.append(f"hydra.launcher.cpus_per_task={max(1, cpus // parallel)}")
    return over
