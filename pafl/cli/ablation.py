"""``pafl-ablation``: the perception-aware ablation on Racing MW, all four rows of the paper's Table III.

1. Trains and evaluates ``experiment=racing_mw_teacher`` (k_pa = 0.1) and ``experiment=racing_mw_nopa``
   (k_pa = 0) in one ``pafl-train -m`` sweep (``<sweep>/<job>``).
2. Distils a vision student from each teacher's selected (``train.select_from``) or last checkpoint with ``pafl-vision
   experiment=racing_mw_student`` (``<sweep>/<job>_student``): frames, autoencoder, DAgger, evaluation.
3. Writes ``comparison.md`` / ``comparison.json`` in the sweep dir: success and flight time of the two
   teachers and their students beside the paper's Table III.

``--launcher joblib`` (or ``submitit_local``, ``slurm``) trains the two teachers side by side on Hydra's launcher
plugin, each with its share of the cores (:func:`pafl.cli.launch.sweep_overrides`); the students follow one after
the other. ``--profile smoke`` shrinks every budget so that the whole loop runs in about a minute;
``--reuse <sweep dir>`` skips the teachers' training and takes theirs from that dir (one
``<job>/`` run dir per teacher, evaluated by ``train.evaluate=true``); ``--teachers-only`` stops
after step 1.

``--seeds N [--worlds W ...] [--runs R]`` is Table III with statistics instead (:mod:`pafl.eval.table3`): from the
shipped PA and k_pa = 0 teachers of each world (``assets/table1.yaml``), N distillation seeds each, every student
and its teacher flown R times per case (default 50), then ``comparison.json`` / ``comparison.md`` with the mean
success over seeds and its t interval, the pooled flights' Wilson interval, flight time and yaw error, and the same
tables as a wandb (offline) run grouped by the study's folder. Finished seeds are kept: the same ``--out`` resumes.
On a drawn family (``--worlds rooms`` or ``forest``: the shipped teachers of its ``kind: generalise`` manifests) the
students distil by their recipes and fly the family's unseen test layouts (``--runs`` flights per test case, default
1); ``--rows`` may add ``teacher_yaw`` (the hard-wired yaw baseline), the route rows (``state_nonpa_route``,
``teacher_route``, ``teacher_yaw_route``: teachers on walls-only guiding paths, students told that route) and
``--hfov 60 90`` adds a camera per horizontal field of view beside the recipe's.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

JOBS = ("racing_mw_nopa", "racing_mw_teacher")
PROFILES = {
    "full": {"train": [], "vision": []},
    "smoke": {
        "train": ["num_envs=64", "train.max_iterations=3", "algo.num_steps_per_env=16", "eval.runs_per_case=4",
                  "logger=none"],
        "vision": ["student.hidden_dims=[32,32]", "student.collect.num_envs=8", "student.collect.steps=30",
                   "encoder.latent_dim=16", "encoder.channels=[4,8,8]", "encoder.decoder_hidden=[32,64]",
                   "encoder.train.epochs=1", "distill.rounds=1", "distill.steps_per_round=10", "distill.epochs=2",
                   "distill.validate_runs=2", "eval.runs_per_case=2", "eval.plots=false"],
    },
}
# (job, policy) -> the row of the paper's Table III, in its order
PAPER_III = {("racing_mw_nopa", "teacher"): ("non-PA state (teacher)", "100 %", "7.78"),
             ("racing_mw_nopa", "student"): ("non-PA vision (student)", "70 %", "7.66"),
             ("racing_mw_teacher", "teacher"): ("PA state (teacher)", "100 %", "8.52"),
             ("racing_mw_teacher", "student"): ("PA vision (student)", "100 %", "8.34")}


def _bin(name: str) -> str:
    return str(Path(sys.executable).with_name(name))


def train_teachers(sweep_dir: Path, overrides: list[str]) -> None:
    cmd = [_bin("pafl-train"), "-m", "experiment=" + ",".join(JOBS), "train.evaluate=true",
           "train.label=${run_name}", f"hydra.sweep.dir={sweep_dir}", "hydra.sweep.subdir=${run_name}", *overrides]
    print("pafl-ablation:", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)


def distill_students(sweep_dir: Path, overrides: list[str]) -> None:
    from pafl.checkpoints import run_checkpoint

    for job in JOBS:
        ckpt = run_checkpoint(sweep_dir / job)  # the selected one (train.select_from), else the newest
        cmd = [_bin("pafl-vision"), "experiment=racing_mw_student", f"student.teacher={ckpt.resolve()}",
               f"hydra.run.dir={sweep_dir / (job + '_student')}", *overrides]
        print("pafl-ablation:", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)


def comparison(sweep_dir: Path) -> list[dict]:
    """Table III's rows found under ``sweep_dir``: each teacher's ``<job>/eval/results.json`` and each
    student's ``<job>_student/eval/student/results.json``, in the paper's order."""
    rows = []
    for job in JOBS:
        teacher = sweep_dir / job / "eval" / "results.json"
        if teacher.is_file():
            for r in json.loads(teacher.read_text())["cases"]:
                rows.append({**r, "job": job, "policy": "teacher", "job_dir": str(teacher.parent.parent)})
        student = sweep_dir / f"{job}_student" / "eval" / "student" / "results.json"  # pafl-vision's evaluation
        if student.is_file():
            for r in json.loads(student.read_text())["cases"]:
                rows.append({**r, "job": job, "policy": "student", "job_dir": str(student.parents[2])})
    return rows


def comparison_table(rows: list[dict]) -> str:
    """Markdown; "Yaw error" is the median over the flights of each flight's median |yaw − θ_dir| (r_pa's angle)."""
    lines = ["| Policy | Success [%] | Flight time [s] | PMM bound [s] | Yaw error [°] | Paper (Table III) |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        name, ok, t_ref = PAPER_III.get((r.get("job"), r.get("policy")), (r.get("label", ""), "–", "–"))
        t = f"{r['time_mean_s']:.2f} ± {r['time_std_s']:.2f}" if r["time_mean_s"] is not None else "–"
        yaw = r.get("yaw_error_deg_median")
        lines.append(f"| {name} | {100 * r['success_rate']:.0f} | {t} | {r['pmm_bound_s']:.2f} | "
                     f"{'–' if yaw is None else f'{yaw:.0f}'} | {ok}, {t_ref} s |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-ablation", description=__doc__.splitlines()[0])
    ap.add_argument("--profile", choices=sorted(PROFILES), default="full")
    ap.add_argument("--reuse", type=Path, default=None, metavar="SWEEP_DIR",
                    help="take the trained and evaluated teachers from this dir instead of training them")
    ap.add_argument("--teachers-only", action="store_true", help="stop after the teachers (no students)")
    ap.add_argument("--launcher", default=None, metavar="NAME",
                    help="Hydra launcher of the teachers' (with --seeds: the students') sweep: basic (one after "
                         "the other), joblib (side by side on this machine), submitit_local, slurm / submitit_slurm "
                         "(docs/scaling.md)")
    ap.add_argument("--seeds", type=int, default=None, metavar="N",
                    help="Table III with statistics: N distillation seeds per shipped teacher (see above)")
    ap.add_argument("--worlds", nargs="+", default=["racing_mw"], metavar="WORLD",
                    help="with --seeds: the worlds (columns, office, racing, racing_mw)")
    ap.add_argument("--runs", type=int, default=None, help="with --seeds: evaluation flights per case and policy "
                                                           "(default 50 on a Table I world, 1 per test case of a "
                                                           "drawn family)")
    ap.add_argument("--rows", nargs="+", default=["state_nonpa", "teacher_pa"], metavar="ROW",
                    help="with --seeds: the teacher rows to distil from (state_nonpa, teacher_pa; on a drawn family "
                         "also teacher_yaw and the route rows state_nonpa_route, teacher_route, teacher_yaw_route); "
                         "two processes with one row each and the same --out split a study, a last call with both "
                         "aggregates it")
    ap.add_argument("--hfov", nargs="+", type=float, default=None, metavar="DEG",
                    help="with --seeds: also a student per horizontal field of view (degrees, in (0, 180)), beside "
                         "the current camera")
    ap.add_argument("--hfov-rows", nargs="+", default=None, metavar="ROW",
                    help="with --hfov: the rows that get the extra cameras (default: every row of --rows; the "
                         "others keep the current camera only)")
    ap.add_argument("--out", type=Path, default=None, help="with --seeds: the study's folder (default "
                                                            "runs/ablation/seeds_<worlds>)")
    ap.add_argument("--ship", type=Path, default=None, metavar="DIR",
                    help="with --seeds: also copy what the tables came from (each job's evaluations and DAgger "
                         "rounds, the comparison files) into DIR with a study manifest, e.g. assets/table3_unseen")
    ap.add_argument("--manifest", type=Path, default=Path("assets/table1.yaml"),
                    help="with --seeds: the shipped teachers (world -> policy -> run dir)")
    ap.add_argument("overrides", nargs="*", help="extra Hydra overrides for the teachers' training (with --seeds: "
                                                 "for every student's pafl-vision run)")
    args = ap.parse_args(argv)
    profile = PROFILES[args.profile]
    if args.seeds is not None:
        return seeds_study(args, profile)
    from pafl.cli.common import config_dir
    from pafl.cli.launch import check_launcher, sweep_overrides

    try:
        check_launcher(args.launcher, config_dir())  # a missing plugin stops here, before any training
    except ValueError as e:
        raise SystemExit(f"pafl-ablation: error: --launcher {args.launcher}: {e}") from None
    if args.reuse is not None:
        sweep_dir = args.reuse
        missing = [j for j in JOBS if not (sweep_dir / j / "eval" / "results.json").is_file()]
        if missing:
            raise SystemExit(f"pafl-ablation: --reuse {sweep_dir}: no evaluated teacher run for {missing} "
                             f"(expected {sweep_dir}/<job>/eval/results.json)")
    else:
        sweep_dir = Path("runs/ablation") / f"{args.profile}_{time.strftime('%Y-%m-%d_%H-%M-%S')}"
        train_teachers(sweep_dir, [*sweep_overrides(args.launcher, len(JOBS)), *profile["train"], *args.overrides])
    if not args.teachers_only:
        distill_students(sweep_dir, profile["vision"])
    rows = comparison(sweep_dir)
    expected = len(JOBS) * (1 if args.teachers_only else 2)
    if len(rows) < expected:
        raise SystemExit(f"pafl-ablation: expected {expected} evaluated policies under {sweep_dir}, found {len(rows)}")
    (sweep_dir / "comparison.json").write_text(json.dumps(rows, indent=2))
    table = comparison_table(rows)
    (sweep_dir / "comparison.md").write_text(table)
    print(table)
    print(f"pafl-ablation: {sweep_dir}/comparison.md")


def seeds_study(args: argparse.Namespace, profile: dict[str, list[str]]) -> None:
    """``--seeds``: distil N students per shipped teacher and world (one Hydra multirun per world on
    ``--launcher``), then the Table III with intervals."""
    from pafl.cli.common import config_dir
    from pafl.cli.launch import check_launcher
    from pafl.eval import table3
    from pafl.eval.table1 import load_manifest

    drawn = [w for w in args.worlds if w in table3.DRAWN_FAMILIES]
    if drawn and len(drawn) != len(args.worlds):
        raise SystemExit(f"pafl-ablation: error: --worlds: drawn families ({', '.join(drawn)}) and Table I worlds fly "
                         "different layouts; study them in two calls")
    runs = args.runs if args.runs is not None else (1 if drawn else 50)
    if args.seeds < 1 or runs < 1:
        raise SystemExit(f"pafl-ablation: error: --seeds and --runs must be >= 1 (got {args.seeds}, {runs})")
    out = args.out or Path("runs/ablation") / f"seeds_{'_'.join(args.worlds)}"
    try:
        cameras = camera_variants(args.hfov, config_dir()) if args.hfov else None
        manifest = shipped_generalise(Path("assets")) if drawn else load_manifest(args.manifest)
        jobs = table3.plan_jobs(manifest, args.worlds, range(args.seeds), out, args.rows, cameras,
                                camera_rows=args.hfov_rows)
        check_launcher(args.launcher, config_dir())
    except (ValueError, FileNotFoundError) as e:
        raise SystemExit(f"pafl-ablation: error: {e}") from None
    print(f"pafl-ablation: the study in {out}", flush=True)
    rows, per_seed = table3.run_study(jobs, runs, [*profile["vision"], *args.overrides], "pafl-ablation",
                                      args.launcher)
    summary = table3.world_summary(rows)
    (out / "comparison.json").write_text(json.dumps({"rows": rows, "per_seed": per_seed, "summary": summary},
                                                    indent=2))
    table = (table3.markdown(rows) + "\nEvery case pooled, per world (the PA question asked once per world):\n\n"
             + table3.summary_markdown(summary))
    (out / "comparison.md").write_text(table)
    if drawn:  # student success on unseen layouts against the camera's field of view, with intervals
        from pafl.eval import camera_study

        cameras = {j.variant: table3.camera_of(j) for j in jobs}
        camera_study.plot(camera_study.study_rows(rows, cameras), out / "comparison.png",
                          f"{', '.join(drawn)}: students on unseen test layouts ({per_seed[0]['runs']} flights a seed)")
    run_id = table3.log_wandb(out, rows, per_seed, summary)
    if args.ship is not None:
        import subprocess

        from pafl.assets import write_study_manifest

        table3.export_study(jobs, out, args.ship)
        commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
        command = (f"pafl-ablation --seeds {args.seeds} --worlds {' '.join(args.worlds)} --rows {' '.join(args.rows)}"
                   f"{' --hfov ' + ' '.join(f'{h:g}' for h in args.hfov) if args.hfov else ''}"
                   f"{' --hfov-rows ' + ' '.join(args.hfov_rows) if args.hfov and args.hfov_rows else ''}"
                   f" --ship {args.ship}")
        print(f"pafl-ablation: shipped {write_study_manifest(args.ship, command, commit)}")
    print(table)
    print(f"pafl-ablation: {out}/comparison.md; wandb run {run_id} (offline, group {out.name}) under {out}/wandb")


def shipped_generalise(root: Path) -> dict[str, dict[str, Path]]:
    """family -> teacher row -> run dir of the shipped drawn-world policies (``kind: generalise`` manifests)."""
    from pafl.assets import generalise

    return {fam: {row: Path(d) for row, d in rows.items()} for fam, rows in generalise(root).items()}


def camera_variants(hfovs: list[float], configs: str | Path) -> dict[str, tuple[str, ...]]:
    """``--hfov``: the current camera (variant ``""``) and one per horizontal field of view, each as the
    ``sensor.camera.vfov_deg`` that gives it at the default camera's image size; a field of view outside (0, 180)
    degrees stops the study before any work, naming ``--hfov``."""
    import yaml

    from pafl.eval.camera_study import vfov_for

    cam = (yaml.safe_load((Path(configs) / "sensor" / "depth.yaml").read_text()) or {})["camera"]
    out: dict[str, tuple[str, ...]] = {"": ()}
    for h in hfovs:
        if not 0.0 < h < 180.0:
            raise ValueError(f"--hfov {h:g}: a horizontal field of view lies in (0, 180) degrees")
        out[f"hfov{h:g}"] = (f"sensor.camera.vfov_deg={vfov_for(h, int(cam['width']), int(cam['height'])):.4f}",)
    return out


if __name__ == "__main__":
    main()
