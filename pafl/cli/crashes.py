"""``python -m pafl.cli.crashes RUN [--split val] [--runs 1] [--out JSON]``: fly a policy of a drawn world on every
case of a held-out split and say what its crashes hit and whether its camera had that surface in view before
(:mod:`pafl.eval.crashes`). RUN: a run dir or checkpoint (a vision student's, or a teacher's: its config's camera
is the one judged). Tune on ``val``; ``test`` is for the figures of a shipped policy."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from pafl.checkpoints import run_checkpoint
from pafl.cli.common import USER_ERRORS, report_error
from pafl.compose import load_run_config
from pafl.eval import crashes
from pafl.eval import generalise as gen
from pafl.eval.evaluate import student_or_teacher
from pafl.sensors.camera import CameraConfig


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m pafl.cli.crashes", description=__doc__.splitlines()[0])
    ap.add_argument("run", help="a run dir or checkpoint of a policy trained on a drawn world")
    ap.add_argument("--split", default="val", choices=("val", "test"))
    ap.add_argument("--runs", type=int, default=1, help="flights per case")
    ap.add_argument("--layouts", type=int, default=None, help="the split's first N layouts (default: all)")
    ap.add_argument("--out", default=None, help="write the summary and every crash as JSON here")
    args = ap.parse_args(argv)
    try:
        if args.runs < 1:
            raise ValueError(f"--runs {args.runs}: give >= 1")
        ckpt = run_checkpoint(args.run)
        cfg = load_run_config(ckpt.parent)
        world = cfg.get("world") or {}
        if "splits" not in world:
            raise ValueError(f"{ckpt}: its world ({world.get('name')!r}) is not drawn (no world.splits)")
        bank = gen.heldout_bank(world, count=args.layouts, split=args.split)
        loader, label = student_or_teacher(ckpt, None, "teacher")
        flights, cases = gen.fly_policy(gen.flight_config(cfg, world, args.runs), bank, ckpt, loader, args.runs)
        cam = CameraConfig.from_dict((cfg.get("sensor") or {}).get("camera") or {})
        found = crashes.find_crashes(flights, cases, bank, cam)
    except USER_ERRORS as e:
        raise report_error("crashes", e) from None
    s = crashes.summary(found, len(flights), float(cfg["dynamics"]["dt"]))
    s.update(policy=str(ckpt), label=label, split=args.split, seeds=bank.seed_range, layouts=bank.count)
    print(crashes.markdown(s, f"{label} {ckpt} on the {args.split} layouts ({bank.seed_range})"), end="")
    if args.out:
        out = Path(args.out)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps({**s, "crashes_each": [c.__dict__ for c in found]}, indent=1) + "\n")


if __name__ == "__main__":
    main()
