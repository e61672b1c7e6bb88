"""``pafl-camera-study``: PA and k_pa = 0 vision students over a grid of camera field of view and mount pitch.

Usage: ``pafl-camera-study [--world racing_mw] [--hfov 60 90 120] [--pitch 0 45] [--seeds 1] [--runs 50]
[--out runs/camera_study] [--docs docs] [--profile smoke] [pafl-vision overrides ...]``. For every setting it
distils ``--seeds`` students from each shipped teacher of the world (``assets/table1.yaml``: ``teacher_pa`` and
``state_nonpa``) with that camera, flies each ``--runs`` times per case beside its teacher, and writes
``camera_study.{md,json,png}`` in ``--out`` (and, with ``--docs``, the table and plot there). Finished students are
kept: the same ``--out`` resumes (:mod:`pafl.eval.camera_study`, docs/vision.md).
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

from pafl.cli.ablation import PROFILES
from pafl.cli.common import config_dir
from pafl.cli.launch import check_launcher
from pafl.eval import camera_study, table3
from pafl.eval.table1 import load_manifest
from pafl.eval.table3 import TEACHER_ROWS


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-camera-study", description=__doc__.splitlines()[0])
    ap.add_argument("--world", default="racing_mw")
    ap.add_argument("--hfov", nargs="+", type=float, default=[60.0, 90.0, 120.0], metavar="DEG",
                    help="horizontal fields of view, degrees (each in (0, 180))")
    ap.add_argument("--pitch", nargs="+", type=float, default=[0.0, 45.0], metavar="DEG",
                    help="camera mount pitch above the body x axis, degrees")
    ap.add_argument("--seeds", type=int, default=1, help="distillation seeds per teacher and setting")
    ap.add_argument("--runs", type=int, default=50, help="evaluation flights per case and policy")
    ap.add_argument("--out", type=Path, default=Path("runs/camera_study"))
    ap.add_argument("--docs", type=Path, default=None, help="also write the table and plot into this folder")
    ap.add_argument("--manifest", type=Path, default=Path("assets/table1.yaml"))
    ap.add_argument("--profile", choices=sorted(PROFILES), default="full", help="smoke: toy budgets (a test)")
    ap.add_argument("--rows", nargs="+", default=list(TEACHER_ROWS), metavar="ROW",
                    help="teacher rows to distil from (state_nonpa, teacher_pa): split the study over processes")
    ap.add_argument("--launcher", default=None, metavar="NAME",
                    help="Hydra launcher of the students' multirun: basic (one after the other), joblib (side by "
                         "side on this machine), submitit_local, slurm (docs/scaling.md)")
    ap.add_argument("overrides", nargs="*", help="extra Hydra overrides for every pafl-vision run")
    args = ap.parse_args(argv)

    try:
        if args.seeds < 1 or args.runs < 1:
            raise ValueError(f"--seeds and --runs must be >= 1 (got {args.seeds}, {args.runs})")
        jobs = camera_study.plan_study(load_manifest(args.manifest), args.world, args.hfov, args.pitch,
                                       range(args.seeds), args.out, rows=args.rows)
        check_launcher(args.launcher, config_dir())
    except (ValueError, FileNotFoundError) as e:
        raise SystemExit(f"pafl-camera-study: error: {e}") from None
    print(f"pafl-camera-study: the study in {args.out}", flush=True)
    rows, per_seed = table3.run_study(jobs, args.runs, [*PROFILES[args.profile]["vision"], *args.overrides],
                                      "pafl-camera-study", args.launcher)
    srows = camera_study.study_rows(rows, camera_study.settings(args.hfov, args.pitch))
    out = args.out
    (out / "camera_study.json").write_text(json.dumps({"settings": srows, "rows": rows, "per_seed": per_seed},
                                                      indent=2))
    table = camera_study.markdown(srows)
    (out / "camera_study.md").write_text(table)
    png = camera_study.plot(srows, out / "camera_study.png",
                            f"{args.world}: students by camera ({args.seeds} seed(s), {args.runs} runs per case)")
    if args.docs is not None:
        args.docs.mkdir(parents=True, exist_ok=True)
        shutil.copy2(out / "camera_study.md", args.docs / f"camera_study_{args.world}.md")
        shutil.copy2(png, args.docs / f"camera_study_{args.world}.png")
    print(table)
    print(f"pafl-camera-study: {out}/camera_study.md, {png}")


if __name__ == "__main__":
    main()
