"""``pafl-table1``: Table I from the shipped checkpoints (``assets/table1.yaml``): every case of every world,
20 runs per case from uniform starts, written to ``<out>/table1.json`` and ``<out>/table1.md``.

``--train`` first retrains every listed teacher from its experiment (``pafl-train -m experiment=<world>_teacher,
<world>_nopa,...``: one after the other, hours on a laptop; ``--launcher joblib|submitit_local|slurm`` side by
side or on a cluster), then, where an experiment has later stages (``<experiment>_stable``, ``<experiment>_fast``,
``<experiment>_again``: Office and Racing k_pa = 0 have a ``_fast``, Office an ``_again`` too; the Columns rows are
one stage each on per-case guiding paths, ``columns_teacher_paths`` and ``columns_nopa_paths``, the Racing MW PA row
``racing_mw_teacher_focus`` then its ``_fast``, the Racing MW k_pa = 0 row ``racing_mw_nopa_miss``, its ``_fast``,
its ``_again``), trains each
on in that order from the run before's kept checkpoint, and builds the table from the last runs.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

from pafl.cli.common import USER_ERRORS, report_error

MANIFEST = Path(__file__).resolve().parents[2] / "assets" / "table1.yaml"
# which experiment retrains which manifest entry, and where a world's shipped row comes from another experiment
EXPERIMENTS = {"teacher_pa": "{world}_teacher", "state_nonpa": "{world}_nopa"}
WORLD_EXPERIMENTS = {("columns", "teacher_pa"): "columns_teacher_paths",  # one stage: both bars
                     ("columns", "state_nonpa"): "columns_nopa_paths",  # the same, k_pa = 0
                     ("office", "teacher_pa"): "office_teacher_routes",  # door routes; then _fast, _again twice
                     ("office", "state_nonpa"): "office_nopa_routes",  # k_pa = 0, case 1 on a door route too
                     ("racing_mw", "teacher_pa"): "racing_mw_teacher_focus",  # then racing_mw_teacher_focus_fast
                     ("racing_mw", "state_nonpa"): "racing_mw_nopa_miss"}  # then its _fast, then its _again
# later stages where an experiment has them, in this order (racing_mw_teacher -> racing_mw_teacher_stable,
# office_teacher -> _fast -> _again, racing_mw_nopa_miss -> _fast -> _again): each trained on from the stage
# before's kept checkpoint; the table reads the last
LATER_STAGES = ("{experiment}_stable", "{experiment}_fast", "{experiment}_again")
# stages the shipped chain ran more than once, each run from the one before (the Office door-route chains ran their
# _again stage twice); every other stage runs once
STAGE_RUNS = {"office_teacher_doors_again": 2, "office_nopa_doors_again": 2,
              "office_teacher_routes_again": 2, "office_nopa_routes_again": 2}


def retrain(manifest: dict, out: Path, launcher: str | None = None) -> dict:
    """Train each teacher of the manifest again, as one ``pafl-train -m`` sweep on ``launcher`` (None: one after
    the other; :func:`pafl.cli.launch.sweep_overrides`); returns the manifest pointing at the new runs
    (``<out>/train/<experiment>``: each experiment's ``run_name`` is its name)."""
    from pafl.cli.launch import sweep_overrides

    fresh: dict = {}
    exps = []
    for world, policies in manifest.items():
        for policy, run in policies.items():
            if policy not in EXPERIMENTS:
                fresh.setdefault(world, {})[policy] = run  # students: pafl-vision, not retrained here
                continue
            exps.append(WORLD_EXPERIMENTS.get((world, policy), EXPERIMENTS[policy]).format(world=world))
            fresh.setdefault(world, {})[policy] = out / "train" / exps[-1]
    if exps:
        cmd = [str(Path(sys.executable).with_name("pafl-train")), "-m", "experiment=" + ",".join(exps),
               f"hydra.sweep.dir={out / 'train'}", "hydra.sweep.subdir=${run_name}",
               *sweep_overrides(launcher, len(exps))]
        print("pafl-table1:", " ".join(cmd), flush=True)
        subprocess.run(cmd, check=True)
    return _later_stages(fresh, out)


def _later_stages(manifest: dict, out: Path) -> dict:
    """Train on each fresh run whose experiment has later stages (:data:`LATER_STAGES`), one after the other (each
    resumes the kept checkpoint of the run before it; a stage of :data:`STAGE_RUNS` runs that many times, into
    ``<stage>1``, ``<stage>2``, ...); returns the manifest pointing at the last stages' runs."""
    from pafl.checkpoints import run_checkpoint
    from pafl.cli.common import config_dir

    train_dir = out / "train"
    for policies in manifest.values():
        for policy, run in policies.items():
            run = Path(run)
            if run.parent != train_dir:
                continue
            experiment = run.name
            for stage in (s.format(experiment=experiment) for s in LATER_STAGES):
                if not (Path(config_dir()) / "experiment" / f"{stage}.yaml").is_file():
                    continue
                times = STAGE_RUNS.get(stage, 1)
                for k in range(times):
                    run_dir = train_dir / (stage if times == 1 else f"{stage}{k + 1}")
                    cmd = [str(Path(sys.executable).with_name("pafl-train")), f"experiment={stage}",
                           f"train.resume={run_checkpoint(run)}", f"hydra.run.dir={run_dir}"]
                    print("pafl-table1:", " ".join(cmd), flush=True)
                    subprocess.run(cmd, check=True)
                    run = run_dir
            policies[policy] = run
    return manifest


TABLE_WORLDS = ("columns", "office", "racing", "racing_mw")


def _classical_case(world: str, case: int, runs: int, plots: bool, safe: bool, out: Path) -> list[dict]:
    """The classical rows of one case of ``world`` (a job of :func:`classical_rows`' process pool)."""
    from pafl.classical import PlanError
    from pafl.classical.evaluation import classical_overrides, evaluate_classical, safe_time_scale
    from pafl.cli.common import compose
    from pafl.eval.table1 import table_rows

    cfg = compose([f"world={world}", "quad=planner", "logger=none", f"eval.runs_per_case={runs}",
                   f"eval.plots={str(plots).lower()}", f"eval.cases=[{case}]", *classical_overrides(world)])
    rows: list[dict] = []
    try:
        rows += table_rows(world, "classical", evaluate_classical(cfg, out / f"case{case}"))
        if safe:
            found = safe_time_scale(cfg, out / f"case{case}_safe")
            for r, f in zip(table_rows(world, "classical_safe", found), found):
                r["time_scale"] = f.get("safe_time_scale")
                rows.append(r)
    except PlanError as e:  # no collision-free plan: the row says so instead of a number
        print(f"pafl-table1: classical {world} case {case}: {e}", file=sys.stderr)
        rows.append({"world": world, "case": case, "policy": "classical", "success_rate": 0.0, "runs": 0,
                     "success_ci95": [0.0, 1.0], "time_mean_s": None, "time_std_s": None,
                     "pmm_bound_s": None, "paper_success_pct": None, "paper_time_s": None,
                     "plan_error": str(e)})
    return rows


def _one_thread() -> None:
    import torch

    torch.set_num_threads(1)


def classical_rows(runs: int, plots: bool, safe: bool, workers: int = 1):
    """``extra`` for :func:`pafl.eval.table1.build_table`: the classical policy on every case of a world (and, with
    ``safe``, at its smallest time scale reaching 95 % per case). With ``workers`` > 1 the cases are planned and
    flown in that many processes at once (one torch thread each): the planner (IPOPT) runs on one core, and it is
    most of ``make table1``'s time. Each case's flights draw from its own seed, so the rows do not depend on it."""
    from pafl.cli.common import compose
    from pafl.experiment import build_world

    def extra(world: str, out: Path) -> list[dict]:
        cases = list(range(len(build_world(compose([f"world={world}"])).cases)))
        jobs = [(world, c, runs, plots, safe, out) for c in cases]
        n = min(workers, len(cases))
        if n <= 1:
            parts = [_classical_case(*job) for job in jobs]
        else:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            with ProcessPoolExecutor(n, mp_context=multiprocessing.get_context("spawn"),
                                     initializer=_one_thread) as pool:
                parts = list(pool.map(_classical_case, *zip(*jobs)))
        return [r for part in parts for r in part]

    return extra


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-table1", description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="runs/table1", help="output folder (table1.json, table1.md, per-policy eval)")
    ap.add_argument("--manifest", default=str(MANIFEST), help="world -> policy -> run dir (YAML)")
    ap.add_argument("--runs", type=int, default=20, help="runs per case")
    ap.add_argument("--worlds", nargs="*", default=None, help="only these worlds of the manifest")
    ap.add_argument("--policies", nargs="*", default=None, help="only these policies (e.g. teacher_pa)")
    ap.add_argument("--plots", action="store_true", help="also write the trajectory plots of every case")
    ap.add_argument("--train", action="store_true", help="retrain every teacher first (hours)")
    ap.add_argument("--no-classical", action="store_true",
                    help="leave out the classical row (planner + tracking controller, policy=classical)")
    ap.add_argument("--classical-safe", action="store_true",
                    help="also the classical row at the smallest time scale reaching 95 %% success per case (slow)")
    ap.add_argument("--workers", type=int, default=min(4, os.cpu_count() or 1),
                    help="processes planning and flying the classical row's cases at once (default: the cores, "
                         "at most 4)")
    ap.add_argument("--launcher", default=None, metavar="NAME",
                    help="with --train: Hydra launcher of the teachers' sweep (joblib, submitit_local, slurm; "
                         "docs/scaling.md); default one after the other")
    args = ap.parse_args(argv)
    try:
        from pafl.cli.common import config_dir
        from pafl.cli.launch import check_launcher
        from pafl.eval.table1 import build_table, load_manifest

        check_launcher(args.launcher, config_dir())

        if args.runs < 1:
            raise ValueError(f"--runs={args.runs}: need at least 1 run per case")
        if args.workers < 1:
            raise ValueError(f"--workers={args.workers}: need at least 1 process")
        manifest = load_manifest(args.manifest)
        if args.worlds:
            unknown = set(args.worlds) - set(manifest)
            if unknown:
                raise ValueError(f"--worlds: {sorted(unknown)} not in {args.manifest} (has {sorted(manifest)})")
            manifest = {w: manifest[w] for w in args.worlds}
        if args.policies:
            manifest = {w: {p: r for p, r in ps.items() if p in args.policies} for w, ps in manifest.items()}
        out = Path(args.out)
        if args.train:
            manifest = retrain(manifest, out, args.launcher)
        extra = None
        if not args.no_classical and (not args.policies or "classical" in args.policies):
            for w in args.worlds or TABLE_WORLDS:  # the classical row needs no checkpoint: every world
                manifest.setdefault(w, {})
            extra = classical_rows(args.runs, args.plots, args.classical_safe, args.workers)
        rows = build_table(manifest, out, runs=args.runs, plots=args.plots, extra=extra)
    except USER_ERRORS as e:
        raise report_error("pafl-table1", e) from None
    print((out / "table1.md").read_text())
    print(f"pafl-table1: {len(rows)} rows in {out}/table1.json and {out}/table1.md")


if __name__ == "__main__":
    main()
