"""Table I: every case of every world, flown by every shipped policy, beside the paper's figures.

The shipped policies are listed in ``assets/table1.yaml`` (world -> policy -> run dir); each run dir holds
its resolved ``config.yaml`` and checkpoint (the selected one where ``selection.json`` says). Policy names
are the paper's CSV columns: ``state_nonpa``, ``teacher_pa``, ``student_pa``, ``student_nonpa``;
non-learned rows (``classical``) come from a registered policy loader instead of a checkpoint.

Each case's time is judged against its point-mass bound (:mod:`pafl.eval.pmm`): the straight line, or, where the
map names rooms and doorways (Office, whose straight lines pass through walls), the bound through the doorways
(``doorway_bound_s``), with the straight-line bound beside it.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from pafl.assets import MANIFEST_FILE, verify
from pafl.eval.stats import wilson_interval
from pafl.runner import checkpoint_spread

POLICIES = ("classical", "classical_safe", "state_nonpa", "teacher_pa", "student_pa", "student_nonpa")
ROW_KEYS = ("world", "case", "policy", "success_rate", "time_mean_s", "time_std_s", "pmm_bound_s",
            "paper_success_pct", "paper_time_s")
WORLD_TITLES = {"columns": "Columns", "office": "Office", "racing": "Racing", "racing_mw": "Racing MW"}


def load_manifest(path: str | Path) -> dict[str, dict[str, Path]]:
    """``assets/table1.yaml`` -> {world: {policy: run dir}}, paths relative to the manifest's folder's parent.
    A run dir with a ``manifest.yaml`` (a shipped policy, :mod:`pafl.assets`) is checked against its sha256 here,
    before anything flies."""
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"table1: no manifest {p}")
    raw = yaml.safe_load(p.read_text()) or {}
    root = p.resolve().parent.parent
    out: dict[str, dict[str, Path]] = {}
    for world, policies in raw.items():
        for policy, run in (policies or {}).items():
            if policy not in POLICIES:
                raise ValueError(f"{p}: {world}.{policy}: unknown policy; use one of {', '.join(POLICIES)}")
            out.setdefault(str(world), {})[policy] = root / str(run)
            if (root / str(run) / MANIFEST_FILE).is_file():
                verify(root / str(run))
    return out


def table_rows(world: str, policy: str, summaries: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """:func:`pafl.eval.evaluate.evaluate` summaries -> Table I rows (``ROW_KEYS`` plus runs and a 95 % Wilson
    interval of the success rate)."""
    rows = []
    for s in summaries:
        n = int(s["runs"])
        k = int(round(s["success_rate"] * n))
        lo, hi = wilson_interval(k, n)
        rows.append({"world": world, "case": int(s["case"]), "policy": policy, "label": s.get("label", policy),
                     "success_rate": s["success_rate"], "runs": n, "success_ci95": [round(lo, 3), round(hi, 3)],
                     "time_mean_s": s["time_mean_s"], "time_std_s": s["time_std_s"],
                     "pmm_bound_s": s["pmm_bound_s"],
                     **({"doorway_bound_s": s["doorway_bound_s"]} if s.get("doorway_bound_s") is not None else {}),
                     "time_over_pmm": (s["time_mean_s"] / judged_bound(s)) if s["time_mean_s"] else None,
                     "paper_success_pct": _num(s.get("paper_success_pct")),
                     "paper_time_s": _num(s.get("paper_time_s")),
                     **{k: s[k] for k in ("plan_time_s", "time_scale") if k in s}})
    return rows


def judged_bound(r: dict[str, Any]) -> float | None:
    """s: the bound a row's time is judged against: through the doorways where it has one, else the straight line."""
    return r["doorway_bound_s"] if r.get("doorway_bound_s") is not None else r["pmm_bound_s"]


def _num(v: Any) -> float | None:
    return float(v) if v not in (None, "") else None


def fly_policy(run_dir: Path, policy: str, out_dir: Path, runs: int, plots: bool, progress: bool,
               overrides: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """Evaluate one shipped run on every case of its world: the paper column ``policy`` beside it."""
    from pafl.checkpoints import run_checkpoint
    from pafl.compose import load_run_config
    from pafl.eval.evaluate import evaluate

    ckpt = run_checkpoint(run_dir)
    cfg = copy.deepcopy(load_run_config(ckpt.parent))
    cfg.setdefault("eval", {}).update({"runs_per_case": runs, "cases": "all", "plots": plots, "paper": policy})
    cfg["logger"] = {"type": "none"}
    for k, v in (overrides or {}).items():
        cfg[k] = v
    return evaluate(cfg, ckpt, out_dir, label=policy, progress=progress)


def build_table(manifest: dict[str, dict[str, Path]], out: Path, runs: int = 20, plots: bool = False,
                progress: bool = True, extra: Callable[[str, Path], list[dict[str, Any]]] | None = None
                ) -> list[dict[str, Any]]:
    """Fly every manifest entry; ``extra(world, out_dir)`` adds non-checkpoint rows (the classical row).
    Writes ``<out>/table1.json`` and ``<out>/table1.md``; returns the rows."""
    out.mkdir(parents=True, exist_ok=True)
    rows: list[dict[str, Any]] = []
    for world, policies in manifest.items():
        if extra is not None:
            rows += extra(world, out / f"{world}_classical")
        for policy, run_dir in policies.items():
            if not run_dir.exists():
                print(f"pafl-table1: {world}.{policy}: {run_dir} is missing; row left out")
                continue
            summaries = fly_policy(run_dir, policy, out / f"{world}_{policy}", runs, plots, progress)
            spread = checkpoint_spread(run_dir if run_dir.is_dir() else run_dir.parent)
            for r in table_rows(world, policy, summaries):
                r["validation_spread_last5_pts"] = spread["spread_pts"] if spread else None
                rows.append(r)
    rows.sort(key=lambda r: (list(WORLD_TITLES).index(r["world"]) if r["world"] in WORLD_TITLES else 99,
                             r["case"], POLICIES.index(r["policy"])))
    (out / "table1.json").write_text(json.dumps(rows, indent=1))
    (out / "table1.md").write_text(markdown(rows, runs))
    return rows


def markdown(rows: list[dict[str, Any]], runs: int) -> str:
    """Shaped like the paper's Table I: a line per world and case, a column per policy; each cell the success
    rate (95 % Wilson interval) and mean ± std flight time, the paper's figures beneath in brackets."""
    if not rows:
        return "Table I as flown by pafl: no rows (every listed run was missing; see the lines above).\n"
    policies = [p for p in POLICIES if any(r["policy"] == p for r in rows)]
    cells: dict[tuple[str, int], dict[str, dict[str, Any]]] = {}
    for r in rows:
        cells.setdefault((r["world"], r["case"]), {})[r["policy"]] = r
    plans = case_plan_times(rows)
    doors = any(r.get("doorway_bound_s") is not None for r in rows)
    head = ("| World | Case | PMM bound [s] | " + ("straight-line bound [s] | " if doors else "")
            + ("PMM plan [s] | " if plans else "") + " | ".join(policies) + " |")
    lines = [f"Table I as flown by pafl: {runs} runs per case from uniform starts. Each cell: success % "
             "[95 % Wilson interval], flight time mean ± std (s) and its ratio to the case's PMM bound; below, "
             "the paper's (success %, time s)."
             + (" PMM plan: the classical row's collision-free point-mass plan from the case start (a feasible "
                "point-mass time that sees the obstacles, where the bound does not)." if plans else "")
             + (" PMM bound: through the doorways where the map names them (a lower bound that sees the walls, "
                "pafl.eval.pmm.pmm_bound_through_doorways), else the straight line; the straight-line bound "
                "beside it." if doors else ""), "",
             head, "|" + "---|" * (3 + doors + bool(plans) + len(policies))]
    for (world, case), by_policy in cells.items():
        bound = next((judged_bound(r) for r in by_policy.values() if judged_bound(r) is not None), None)
        row = [WORLD_TITLES.get(world, world), str(case), f"{bound:.2f}" if bound is not None else "–"]
        if doors:
            line = next((r["pmm_bound_s"] for r in by_policy.values() if r["pmm_bound_s"] is not None), None)
            row.append(f"{line:.2f}" if line is not None else "–")
        if plans:
            plan = plans.get((world, case))
            row.append(f"{plan:.2f}" if plan is not None else "–")
        for p in policies:
            r = by_policy.get(p)
            row.append(_cell(r) if r else "–")
        lines.append("| " + " | ".join(row) + " |")
    lines += ["", bar_summary(rows, plans)]
    spreads = {(r["world"], r["policy"]): r.get("validation_spread_last5_pts") for r in rows}
    shown = [f"{WORLD_TITLES.get(w, w)} {p}: {v:.0f} points" for (w, p), v in spreads.items() if v is not None]
    if shown:
        lines += ["", "Spread (max − min) of deterministic validation success over each run's last 5 saved "
                  "checkpoints (validation.json): " + "; ".join(shown) + "."]
    return "\n".join(lines) + "\n"


STATE_POLICIES = ("state_nonpa", "teacher_pa")
BAR_SUCCESS, BAR_TIME_OVER_PMM = 0.95, 1.25  # Table I's bar for the state policies (issue 8)


def case_plan_times(rows: list[dict[str, Any]]) -> dict[tuple[str, int], float]:
    """(world, case) -> the classical row's nominal plan time (``plan_time_s``), where a classical row has one."""
    return {(r["world"], r["case"]): float(r["plan_time_s"]) for r in rows
            if r["policy"] == "classical" and r.get("plan_time_s") is not None}


def bar_summary(rows: list[dict[str, Any]], plans: dict[tuple[str, int], float] | None = None) -> str:
    """One sentence: on how many (case, state policy) cells success >= 95 % and time <= 1.25 x the PMM bound,
    naming the cells that miss either; a slow cell also gives its ratio to the case's PMM plan where ``plans``
    (:func:`case_plan_times`) has one."""
    plans = plans or {}
    cells = [r for r in rows if r["policy"] in STATE_POLICIES]
    if not cells:
        return "No state policy in this table: the bar (success >= 95 %, time <= 1.25 x PMM) is not read."
    def is_slow(r: dict[str, Any]) -> bool:
        return r.get("time_over_pmm") is None or r["time_over_pmm"] > BAR_TIME_OVER_PMM

    def is_weak(r: dict[str, Any]) -> bool:
        return r["success_rate"] < BAR_SUCCESS

    slow, weak = [r for r in cells if is_slow(r)], [r for r in cells if is_weak(r)]

    def ratios(r: dict[str, Any]) -> str:
        if not r.get("time_over_pmm"):
            return ""
        plan = plans.get((r["world"], r["case"]))
        return f" ({r['time_over_pmm']:.2f}×" + (f"; {r['time_mean_s'] / plan:.2f}× plan)" if plan else ")")

    def names(rs: list[dict[str, Any]], ratio: bool) -> str:
        return ", ".join(f"{WORLD_TITLES.get(r['world'], r['world'])} {r['case']} {r['policy']}"
                         + (ratios(r) if ratio else "") for r in rs) or "none"

    ok = sum(not (is_slow(r) or is_weak(r)) for r in cells)
    return (f"State policies at the bar (success ≥ {100 * BAR_SUCCESS:.0f} % and time ≤ {BAR_TIME_OVER_PMM} × "
            f"PMM bound): {ok} of {len(cells)} cells. Below {100 * BAR_SUCCESS:.0f} %: {names(weak, False)}. "
            f"Over {BAR_TIME_OVER_PMM} × PMM: {names(slow, True)}.")


def _cell(r: dict[str, Any]) -> str:
    if r.get("plan_error"):
        return "no collision-free plan"
    lo, hi = r["success_ci95"]
    t = f"{r['time_mean_s']:.2f} ± {r['time_std_s']:.2f}" if r["time_mean_s"] is not None else "–"
    if r.get("time_over_pmm") is not None:
        t += f" ({r['time_over_pmm']:.2f}×)"
    paper = ""
    if r.get("paper_success_pct") is not None:
        pt = f", {r['paper_time_s']:.2f}" if r.get("paper_time_s") is not None else ""
        paper = f"<br>(paper {r['paper_success_pct']:.0f}{pt})"
    return f"{100 * r['success_rate']:.0f} [{100 * lo:.0f}–{100 * hi:.0f}], {t}{paper}"
