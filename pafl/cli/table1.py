"""``pafl-table1``: Table I from the shipped checkpoints (``assets/table1.yaml``): every case of every world,
20 runs per case from uniform starts, written to ``<out>/table1.json`` and ``<out>/table1.md``.

``--train`` first retrains every listed teacher from its recipe (``configs/recipe/<world>/<policy>.yaml``, each
row's stages in order: :mod:`pafl.cli.recipe`; hours on a laptop) into ``<out>/train/<world>/<policy>``, one row
after the other, and builds the table from each recipe's last run. Every recipe is composed and checked before the
first trains; a row whose recipe finished before is not trained again.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from pafl.cli.common import USER_ERRORS, report_error

MANIFEST = Path(__file__).resolve().parents[2] / "assets" / "table1.yaml"
TEACHER_POLICIES = ("teacher_pa", "state_nonpa")  # the rows --train retrains (students come from pafl-vision)


def retrain(manifest: dict, out: Path, train_stage=None) -> dict:
    """Train each teacher of the manifest again from its recipe (``recipe=<world>/<policy>``), one row after the
    other into ``<out>/train/<world>/<policy>``; returns the manifest pointing at each recipe's last run.
    ``train_stage``: :func:`pafl.cli.recipe.run_recipe`'s (tests pass a fake)."""
    from pafl.cli.common import config_dir
    from pafl.cli.recipe import run_recipe, stage_configs
    from pafl.recipes import load_recipe, recipe_file

    fresh = {world: dict(policies) for world, policies in manifest.items()}
    rows = [(w, p) for w, ps in manifest.items() for p in ps if p in TEACHER_POLICIES]
    recipes = {row: load_recipe(recipe_file(f"{row[0]}/{row[1]}", config_dir()), f"{row[0]}/{row[1]}")
               for row in rows}
    configs = {row: stage_configs(recipe) for row, recipe in recipes.items()}  # every row checked before any trains
    for (world, policy), recipe in recipes.items():
        extra = {} if train_stage is None else {"train_stage": train_stage}
        print(f"pafl-table1: pafl-train recipe={recipe.name} hydra.run.dir={out / 'train' / world / policy}",
              flush=True)
        fresh[world][policy] = run_recipe(recipe, out / "train" / world / policy, configs=configs[(world, policy)],
                                          **extra)
    return fresh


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
    ap.add_argument("--train", action="store_true", help="retrain every teacher from its recipe first (hours)")
    ap.add_argument("--no-classical", action="store_true",
                    help="leave out the classical row (planner + tracking controller, policy=classical)")
    ap.add_argument("--classical-safe", action="store_true",
                    help="also the classical row at the smallest time scale reaching 95 %% success per case (slow)")
    ap.add_argument("--workers", type=int, default=min(4, os.cpu_count() or 1),
                    help="processes planning and flying the classical row's cases at once (default: the cores, "
                         "at most 4)")
    args = ap.parse_args(argv)
    try:
        from pafl.eval.table1 import build_table, load_manifest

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
            manifest = retrain(manifest, out)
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
