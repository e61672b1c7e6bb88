"""``pafl-train experiment=<name> [overrides]``: train a PPO teacher; the run dir is Hydra's.

``pafl-train recipe=<world>/<row> [overrides]``: train a recipe's stages in order (:mod:`pafl.cli.recipe`)."""

from __future__ import annotations

import sys
from typing import Any

from pafl.cli.common import hydra_main
from pafl.cli.recipe import main as recipe_main
from pafl.training import train


def _train(cfg: dict[str, Any], run_dir: str) -> None:
    ckpt = train(cfg, run_dir)
    if ckpt is not None:  # None on torchrun's ranks other than 0, which write nothing
        print(f"pafl-train: done; kept checkpoint {ckpt} (train.select_from's choice, else the last)")


_train_main = hydra_main("pafl-train", _train)


def main() -> None:
    if any(a.startswith("recipe=") for a in sys.argv[1:]):
        recipe_main(sys.argv[1:])
    else:
        _train_main()

if __name__ == "__main__":
    main()
