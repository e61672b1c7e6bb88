"""Log writers for rsl-rl's runner, registered by ``logger.type`` (:data:`pafl.registry.LOGGERS`): none, tensorboard,
and wandb that knows pafl's config."""

from __future__ import annotations

import json
import os
from pathlib import Path

import yaml
from rsl_rl.utils.wandb_log_writer import WandbLogWriter

from pafl.registry import LOGGERS


class NullWriter:
    """Writes nothing (the runner still saves checkpoints)."""

    def __init__(self, log_dir: str, **_: object) -> None:
        self.log_dir = log_dir

    def add_scalar(self, *args, **kwargs) -> None:  # noqa: D102
        pass

    def flush(self) -> None:  # noqa: D102
        pass

    def close(self) -> None:  # noqa: D102
        pass


class PaflWandbWriter(WandbLogWriter):
    """rsl-rl's wandb writer, offline unless ``WANDB_MODE`` says otherwise, files in the run dir,
    the run id kept in ``<run dir>/wandb_run.json`` so that ``pafl-eval`` adds its tables to it."""

    def __init__(self, log_dir: str, project_name: str, mode: str = "offline") -> None:
        os.environ["WANDB_MODE"] = mode  # the config says; offline by default
        os.environ.setdefault("WANDB_DIR", log_dir)
        os.environ.setdefault("WANDB_SILENT", "true")
        super().__init__(log_dir, project_name)
        import wandb

        Path(log_dir, "wandb_run.json").write_text(json.dumps({"id": wandb.run.id, "project": project_name,
                                                               "name": wandb.run.name}))

    def store_config(self, env_cfg, train_cfg: dict) -> None:
        """rsl-rl's ``train_cfg`` and ``env_cfg``, and pafl's whole resolved config (``<run dir>/config.yaml``:
        world, quad, reward weights, curriculum, seed, ...) under ``pafl``."""
        import wandb

        super().store_config(env_cfg, train_cfg)
        f = Path(self.log_dir) / "config.yaml"
        if f.is_file():
            wandb.config.update({"pafl": yaml.safe_load(f.read_text())}, allow_val_change=True)


@LOGGERS.register("wandb")
def wandb_logger(project: str = "pafl", mode: str = "offline") -> dict:
    """Weights & Biases through :class:`PaflWandbWriter` (offline by default: no account needed)."""
    return {"class_name": "pafl.logging:PaflWandbWriter", "project_name": project, "mode": mode}


@LOGGERS.register("tensorboard")
def tensorboard_logger() -> str:
    """rsl-rl's own TensorBoard writer (event files in the run dir)."""
    return "tensorboard"


@LOGGERS.register("none")
def no_logger() -> dict:
    """No logging service (:class:`NullWriter`); checkpoints and the resolved config are still written."""
    return {"class_name": "pafl.logging:NullWriter"}


def runner_logger_cfg(logger: dict | None) -> dict | str:
    """pafl's ``logger`` config (``{type: <registered logger>, **params}``; None: ``none``) -> rsl-rl's
    ``cfg["logger"]``."""
    return LOGGERS.build_section(logger, "logger", key="type")
