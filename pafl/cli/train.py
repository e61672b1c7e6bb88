"""``pafl-train experiment=<name> [overrides]``: train a PPO teacher; the run dir is Hydra's."""

from __future__ import annotations

from typing import Any

from pafl.cli.common import hydra_main


def _train(cfg: dict[str, Any], run_dir: str) -> None:
    from pafl.training import train

    ckpt = train(cfg, run_dir)
    if ckpt is not None:  # None on torchrun's ranks other than 0, which write nothing
        print(f"pafl-train: done; kept checkpoint {ckpt} (train.select_from's choice, else the last)")


main = hydra_main("pafl-train", _train)

if __name__ == "__main__":
    main()
