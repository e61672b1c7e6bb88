"""``pafl-train experiment=<name> [overrides]``: train a PPO teacher; the run dir is Hydra's."""

from __future__ import annotations

import sys

import hydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig

from pafl.cli.common import config_dir, to_plain


def _main(cfg: DictConfig) -> None:
    from pafl.training import train

    run_dir = HydraConfig.get().runtime.output_dir
    try:
        ckpt = train(to_plain(cfg), run_dir)
    except (KeyError, ValueError, FileNotFoundError, RuntimeError) as e:
        print(f"pafl-train: error: {e}", file=sys.stderr)
        raise SystemExit(2) from None
    print(f"pafl-train: done; last checkpoint {ckpt}")


def main() -> None:
    hydra.main(config_path=config_dir(), config_name="config", version_base="1.3")(_main)()


if __name__ == "__main__":
    main()
