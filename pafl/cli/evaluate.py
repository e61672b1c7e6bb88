"""``pafl-eval <checkpoint | run dir> [key=value ...]``: fly a trained policy on every case.

The run's resolved ``config.yaml`` (beside the checkpoint) is the base; ``key=value`` overrides
apply on top (OmegaConf dotlist), e.g. ``eval.runs_per_case=50 eval.cases=[0] world.file=racing``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from omegaconf import OmegaConf


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-eval", description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint", help="model_<it>.pt, or a run dir (its newest checkpoint)")
    ap.add_argument("overrides", nargs="*", help="key=value overrides of the run's config")
    ap.add_argument("--out", default=None, help="output folder (default: <run dir>/eval)")
    ap.add_argument("--label", default="teacher", help="policy label in the table")
    ap.add_argument("--no-wandb", action="store_true", help="do not add results to the run's wandb run")
    args = ap.parse_intermixed_args(argv)
    try:
        from pafl.cli.common import load_run_config
        from pafl.eval.evaluate import evaluate, log_to_wandb
        from pafl.training import latest_checkpoint

        ckpt = latest_checkpoint(args.checkpoint)
        run_dir = ckpt.parent
        cfg = OmegaConf.merge(OmegaConf.create(load_run_config(run_dir)), OmegaConf.from_dotlist(args.overrides))
        cfg = OmegaConf.to_container(cfg, resolve=True)
        out = Path(args.out or cfg.get("eval", {}).get("out_dir") or run_dir / "eval")
        rows = evaluate(cfg, ckpt, out, label=args.label)
    except (KeyError, ValueError, FileNotFoundError, RuntimeError) as e:
        print(f"pafl-eval: error: {e}", file=sys.stderr)
        raise SystemExit(2) from None
    print((out / "table.md").read_text())
    print(f"pafl-eval: results in {out}/results.json, table in {out}/table.md")
    if not args.no_wandb and cfg.get("logger", {}).get("type") == "wandb" and log_to_wandb(run_dir, rows):
        print(f"pafl-eval: table and plots added to the wandb run in {run_dir}/wandb")


if __name__ == "__main__":
    main()
