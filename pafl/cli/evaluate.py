"""``pafl-eval <checkpoint | run dir> [key=value ...]``: fly a trained policy on every case.

The run's resolved ``config.yaml`` (beside the checkpoint) is the base; ``key=value`` overrides
apply on top (OmegaConf dotlist), e.g. ``eval.runs_per_case=50 eval.cases=[0] world.file=racing``.
``--preset group=option`` first replaces a whole section with ``configs/<group>/<option>.yaml``, e.g.
``--preset dynamics=pybullet --preset transfer=hitl --preset guard=recovery`` (docs/transfer.md).
``pafl-eval --policy classical [group=option key=value ...]`` flies a non-learned policy instead (no checkpoint):
``configs/config.yaml`` composed with ``policy=classical`` and the Hydra overrides, e.g. ``world=office``;
``--find-scale`` then searches its safe time scale per case (docs/classical.md).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from omegaconf import OmegaConf

from pafl.classical.evaluation import evaluate_classical, safe_time_scale
from pafl.cli.common import USER_ERRORS, compose, config_dir, load_run_config, print_table, report_error
from pafl.eval.evaluate import evaluate, log_to_wandb, markdown_table
from pafl.experiment import eval_settings
from pafl.training import run_checkpoint, select_checkpoint
from pafl.validation import check_values
from pafl.vision.strip import depth_strip
from pafl.vision.student import is_student_checkpoint


def apply_presets(cfg: dict, presets: list[str]) -> dict:
    """Replace ``cfg[group]`` by ``configs/<group>/<option>.yaml`` for each ``group=option`` (in place)."""
    for item in presets:
        group, sep, option = item.partition("=")
        if not sep or not group or not option or "/" in group + option:
            raise ValueError(f"--preset {item!r}: write group=option, e.g. dynamics=pybullet")
        folder = Path(config_dir()) / group
        f = folder / f"{option}.yaml"
        if not f.is_file():
            have = sorted(p.stem for p in folder.glob("*.yaml")) if folder.is_dir() else []
            raise FileNotFoundError(f"--preset {item}: no {f}; options of '{group}': {', '.join(have) or '(none)'}")
        if "@package _global_" in f.read_text():
            raise ValueError(f"--preset {item}: {f} is a global-package file; spell its keys as overrides")
        cfg[group] = OmegaConf.to_container(OmegaConf.load(f), resolve=True)
    return cfg


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-eval", description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint", nargs="?",
                    help="model_<it>.pt, or a run dir (its selected checkpoint, else its newest)")
    ap.add_argument("overrides", nargs="*", help="key=value overrides of the run's config")
    ap.add_argument("--out", default=None, help="output folder (default: <run dir>/eval)")
    ap.add_argument("--label", default="teacher", help="policy label in the table")
    ap.add_argument("--no-wandb", action="store_true", help="do not add results to the run's wandb run")
    ap.add_argument("--select-from", type=int, default=None, metavar="IT",
                    help="with a run dir: first choose its best checkpoint from iteration IT on validation starts "
                         "(writes <run dir>/selection.json; pafl.training.select_checkpoint)")
    ap.add_argument("--preset", action="append", default=[], metavar="GROUP=OPTION",
                    help="replace a config section by configs/GROUP/OPTION.yaml before the overrides (repeatable)")
    ap.add_argument("--policy", default=None, metavar="NAME",
                    help="fly the non-learned policy configs/policy/NAME.yaml (e.g. classical) instead of a checkpoint")
    ap.add_argument("--find-scale", action="store_true",
                    help="with --policy classical: per case, the smallest time scale reaching 95 %% success")
    ap.add_argument("--depth-strip", action="store_true",
                    help="with a vision student: also write <out>/<world>_case<c>_depth_strip.png, the depth frames "
                         "of one flight per evaluated case with the student's actions (pafl.vision.strip)")
    args = ap.parse_intermixed_args(argv)
    if args.policy is not None:
        return _fly_non_learned(args)
    if args.checkpoint is None:
        ap.error("give a checkpoint or run dir, or --policy NAME")
    try:
        ckpt = run_checkpoint(args.checkpoint)
        run_dir = ckpt.parent
        base = apply_presets(load_run_config(run_dir), args.preset)
        cfg = OmegaConf.merge(OmegaConf.create(base), OmegaConf.from_dotlist(args.overrides))
        cfg = OmegaConf.to_container(cfg, resolve=True)
        check_values(cfg)  # every value checked before anything is flown
        warn_path_changes(base, cfg, ckpt)
        if args.select_from is not None:
            if not Path(args.checkpoint).is_dir():
                raise ValueError("--select-from needs a run dir, not a checkpoint file")
            ckpt = select_checkpoint(cfg, run_dir, args.select_from)
            print(f"pafl-eval: selected {ckpt.name} on validation starts ({run_dir}/selection.json)")
        out = Path(args.out or eval_settings(cfg).out_dir or run_dir / "eval")
        rows = evaluate(cfg, ckpt, out, label=args.label)
        strips = _depth_strips(cfg, ckpt, out, [int(r["case"]) for r in rows]) if args.depth_strip else []
    except USER_ERRORS as e:
        raise report_error("pafl-eval", e) from None
    print_table(out / "table.md", f"pafl-eval: results in {out}/results.json, table in {out}/table.md")
    for p in strips:
        print(f"pafl-eval: depth strip {p}")
    if not args.no_wandb and cfg.get("logger", {}).get("type") == "wandb":
        eval_id = log_to_wandb(run_dir, rows, cfg, ckpt)
        if eval_id:
            print(f"pafl-eval: metrics, table, plots and flight GIFs in wandb run {eval_id} (job_type eval, grouped "
                  f"with its training run) under {run_dir}/wandb")


def path_changes(trained: dict, flown: dict) -> list[str]:
    """The ``path.*`` keys whose values differ between a run's config and the one it is flown with, as
    ``key: old -> new``."""
    old, new = ({k: v for k, v in (c.get("path") or {}).items() if not (k in ("per_case", "via") and not v)}
                for c in (trained, flown))  # an empty per_case or via is the same as none (runs before they existed)
    return [f"path.{k}: {old.get(k)} -> {new.get(k)}" for k in sorted(set(old) | set(new)) if old.get(k) != new.get(k)]


def warn_path_changes(trained: dict, flown: dict, ckpt: Path) -> None:
    """Warn (stderr) when a PPO teacher is flown on guiding paths planned with other ``path.*`` settings than it
    trained on: a state teacher sees no obstacles, only its state and gamma(t) on the path, so it flies the line of
    its own paths and crashes on others (docs/results.md, "Office's guiding paths"). Students see depth, not the
    path: no warning for them."""
    changed = path_changes(trained, flown)
    if changed and not is_student_checkpoint(ckpt):
        print(f"pafl-eval: warning: {'; '.join(changed)}: this teacher trained on the paths of the run's settings; "
              "it sees no obstacles and follows its guiding path, so other paths may lead it into them",
              file=sys.stderr)


def _depth_strips(cfg: dict, ckpt: Path, out: Path, cases: list[int]) -> list[Path]:
    if not is_student_checkpoint(ckpt):
        raise ValueError(f"--depth-strip: {ckpt} is not a vision student (a teacher sees no depth)")
    return [depth_strip(cfg, ckpt, out, c) for c in cases]


def _fly_non_learned(args: argparse.Namespace) -> None:
    """``--policy NAME``: compose the config with ``policy=NAME`` and the overrides (Hydra syntax), fly it."""
    try:
        overrides = [*([args.checkpoint] if args.checkpoint else []), *args.overrides]
        cfg = compose([f"policy={args.policy}", "logger=none", *overrides])

        out = Path(args.out or eval_settings(cfg).out_dir or Path("runs") / args.policy / "eval")
        if args.find_scale:
            rows = safe_time_scale(cfg, out)
            (out / "table.md").write_text(markdown_table(rows))
        else:
            evaluate_classical(cfg, out, label=None if args.label == "teacher" else args.label)
    except USER_ERRORS as e:
        raise report_error("pafl-eval", e) from None
    print_table(out / "table.md", f"pafl-eval: results in {out}, table in {out}/table.md")


if __name__ == "__main__":
    main()
