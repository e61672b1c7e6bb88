"""Shared CLI plumbing: where configs live, composing them, and run directories."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf


def config_dir() -> str:
    """``$PAFL_CONFIG_DIR``, else the repository's ``configs/`` beside the package."""
    env = os.environ.get("PAFL_CONFIG_DIR")
    d = Path(env) if env else Path(__file__).resolve().parents[2] / "configs"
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
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir

    with initialize_config_dir(config_dir=config_dir(), version_base="1.3"):
        return to_plain(hydra_compose("config", overrides=list(overrides or [])))


def load_run_config(path: str | Path) -> dict[str, Any]:
    """The resolved config a run saved (``<run dir>/config.yaml``)."""
    p = Path(path)
    f = p / "config.yaml" if p.is_dir() else p
    if not f.is_file():
        raise FileNotFoundError(f"no resolved config at {f}")
    return OmegaConf.to_container(OmegaConf.load(f), resolve=True)


USER_ERRORS = (KeyError, ValueError, FileNotFoundError, RuntimeError)


def hydra_main(prog: str, job: Callable[[dict[str, Any], str], None]) -> Callable[[], None]:
    """A console entry point: compose ``configs/config.yaml`` with the command line (Hydra), run
    ``job(plain config, run dir)``, and turn a user error into one line on stderr and exit code 2."""
    import hydra
    from hydra.core.hydra_config import HydraConfig

    def _task(cfg: DictConfig) -> None:
        try:
            job(to_plain(cfg), HydraConfig.get().runtime.output_dir)
        except USER_ERRORS as e:
            print(f"{prog}: error: {e}", file=sys.stderr)
            raise SystemExit(2) from None

    def main() -> None:
        hydra.main(config_path=config_dir(), config_name="config", version_base="1.3")(_task)()

    return main
