"""Policies flown on layouts they have never seen: every case of a family's test split, one row per policy.

:func:`generalise` takes, per family, the family's world section (its test split is flown) and the policies to
fly there: the drawn-world teachers (and students), the fixed-map Table I rows (``<policy>_fixed_map``, the
memorisation baseline: trained on one map, flown on new layouts of its kind) and the classical planner. Each
policy flies every test case ``runs`` times from around its start; a row holds the success rate with its Wilson
interval, the mean time of the successful flights and their mean time over each flight's point-mass bound
(the straight-line bound of its case, :func:`pafl.eval.pmm.pmm_bound_for_case`).
"""

from __future__ import annotations

import copy
import json
import sys
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import torch

from pafl.eval.flights import Flight, bank_cases, bank_env, evaluation_env, fly_case
from pafl.eval.stats import wilson_interval
from pafl.experiment import build_world
from pafl.path.prm import PER_CASE_KEY
from pafl.worlds.bank import LayoutBank, bank_of, doorway_via

PolicyLoader = Callable[[dict[str, Any], Any, Any], Callable[[Any], Any]]


@dataclass
class Row:
    """One policy on one family's test layouts."""

    family: str
    policy: str
    layouts: int
    seeds: str
    flights: int
    success_rate: float
    success_lo: float
    success_hi: float
    time_mean_s: float | None
    time_over_pmm: float | None
    crash_rate: float
    source: str
    no_plan_rate: float = 0.0  # the classical planner: share of flights whose case it found no trajectory for


def heldout_bank(world_section: Mapping[str, Any], device: str = "cpu", count: int | None = None,
                 split: str = "test") -> LayoutBank:
    """A held-out split of a drawn world section (``test``, or ``val`` for a training run's checks): ``count`` of
    its layouts, from its first seed, if given."""
    if split not in ("val", "test"):
        raise ValueError(f"split={split!r}: a held-out split is 'val' or 'test' (world.splits)")
    sec = copy.deepcopy(dict(world_section))
    sec["split"] = split
    if count is not None:
        first, have = sec["splits"][split]
        if not 1 <= count <= have:
            raise ValueError(f"--layouts {count}: the {split} split holds {have} layouts (world.splits.{split})")
        sec["splits"] = {**sec["splits"], split: [first, count]}
    bank = bank_of(build_world({"world": sec}, device))
    if bank is None:
        raise ValueError(f"world '{sec.get('name')}' is not a drawn world (world=drawn_forest, drawn_rooms)")
    return bank


def policy_world(world_section: Mapping[str, Any], run_cfg: Mapping[str, Any]) -> dict[str, Any]:
    """The family's world section as a policy flies it: on the guiding paths it learnt on (``world.route_around``
    of a drawn-world run: a student told its route must be told a floor plan's); a fixed-map run keeps the
    family's."""
    sec = copy.deepcopy(dict(world_section))
    run_world = run_cfg.get("world") or {}
    if run_world.get("name") == "drawn" and "route_around" in run_world:
        sec["route_around"] = run_world["route_around"]
    return sec


def flight_config(run_cfg: Mapping[str, Any], world_section: Mapping[str, Any], runs: int,
                  split: str = "test") -> dict[str, Any]:
    """A policy's own run config, flown on a held-out split (``test``; ``val``): its world replaced, the planner's
    per-case settings of its map dropped (a drawn layout plans its own paths), no guard."""
    cfg = copy.deepcopy(dict(run_cfg))
    cfg["world"] = {**copy.deepcopy(dict(world_section)), "split": split}
    cfg["path"] = {k: v for k, v in (cfg.get("path") or {}).items() if k not in (PER_CASE_KEY, "via")}
    cfg["eval"] = {**(cfg.get("eval") or {}), "runs_per_case": runs, "start": None}
    cfg.pop("guard", None)
    return cfg


def fly_policy(cfg: dict[str, Any], bank: LayoutBank, checkpoint: Any, loader: PolicyLoader,
               runs: int) -> tuple[list[Flight], torch.Tensor]:
    """Every case of ``bank`` flown ``runs`` times in one batched env; returns the flights and each flight's case."""
    env = bank_env(cfg, bank, runs)
    policy = loader(cfg, checkpoint, env)
    flights = fly_case(env, policy)
    return flights, bank_cases(env)


def fly_classical(cfg: dict[str, Any], bank: LayoutBank, runs: int,
                  progress: Callable[[], None] | None = None) -> tuple[list[Flight], torch.Tensor]:
    """The classical planner on every test case: one single-case env per case (it plans each case's trajectory with
    the layout's map and guiding path, :mod:`pafl.classical.policy`); a case it finds no trajectory for fails its
    flights (outcome ``no_plan``)."""
    from pafl.classical.planner import PlanError
    from pafl.classical.policy import policy_loader

    flights, cases = [], []
    for c in range(len(bank.cases)):
        layout = bank.layouts[bank.case_layout[c]]
        k = bank.case_group[c]
        ccfg = copy.deepcopy(cfg)
        ccfg["path"] = {**(cfg.get("path") or {}), **(cfg["world"].get("path") or {})}
        ccfg["path"][PER_CASE_KEY] = {k: {"via": [list(v) for v in doorway_via(layout, layout.cases[k])]}}
        env = evaluation_env(ccfg, k, runs, world=layout)  # the bank's planner settings: its very (cached) path
        try:
            flights += fly_case(env, policy_loader(ccfg, None, env))
        except PlanError as e:  # no trajectory found for this case: its flights fail, counted, and the row goes on
            log(f"  classical: {bank.cases[c].name}: no plan ({' '.join(str(e).split())[:160]})")
            flights += [Flight(success=False, outcome="no_plan", time_s=0.0, pos=torch.zeros(1, 3),
                               vel=torch.zeros(1, 3)) for _ in range(runs)]
        cases += [c] * runs
        if progress is not None:
            progress()
    return flights, torch.tensor(cases)


def summarise(family: str, policy: str, source: str, bank: LayoutBank, flights: list[Flight], cases: torch.Tensor,
              bounds: torch.Tensor) -> Row:
    """A :class:`Row`: success with its Wilson interval, mean time and mean time over each flight's bound."""
    n = len(flights)
    won = [i for i, f in enumerate(flights) if f.success]
    lo, hi = wilson_interval(len(won), n)
    times = [flights[i].time_s for i in won]
    ratios = [flights[i].time_s / float(bounds[int(cases[i])]) for i in won]
    return Row(family=family, policy=policy, layouts=bank.count, seeds=bank.seed_range, flights=n,
               success_rate=len(won) / n, success_lo=lo, success_hi=hi,
               time_mean_s=sum(times) / len(times) if times else None,
               time_over_pmm=sum(ratios) / len(ratios) if ratios else None,
               crash_rate=sum(f.crashed for f in flights) / n, source=str(source),
               no_plan_rate=sum(f.outcome == "no_plan" for f in flights) / n)


def write(rows: list[Row], out: Path) -> None:
    """``generalise.json`` (the rows), ``generalise.md`` (a table per family, its test seeds above it) and
    ``generalise.png`` (success with its interval per policy and family)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "generalise.json").write_text(json.dumps([asdict(r) for r in rows], indent=1))
    (out / "generalise.md").write_text("# Policies on layouts they have never seen\n\n" + markdown(
        [asdict(r) for r in rows]))
    plot(rows, out / "generalise.png")


def markdown(rows: list[Mapping[str, Any]], level: str = "##", split: str = "test",
             source: str = "`pafl-generalise` from generalise.json") -> str:
    """A table per family from :class:`Row` dicts (``generalise.json``), the family's seeds above it, named by
    ``split`` (a student's final check flies the validation layouts) and its ``source`` below."""
    lines = []
    for fam in dict.fromkeys(r["family"] for r in rows):
        mine = [r for r in rows if r["family"] == fam]
        most = max(mine, key=lambda r: r["layouts"])
        lines += [f"{level} {fam}: {most['layouts']} {split} layouts ({most['seeds']})", "",
                  "| policy | layouts | flights | success | 95 % interval | time (s) | time / PMM | crashes |",
                  "|---|---|---|---|---|---|---|---|"]
        for r in mine:
            t = "–" if r["time_mean_s"] is None else f"{r['time_mean_s']:.2f}"
            x = "–" if r["time_over_pmm"] is None else f"{r['time_over_pmm']:.2f}"
            lines.append(f"| {r['policy']} | {r['layouts']} | {r['flights']} | {100 * r['success_rate']:.1f} % | "
                         f"[{100 * r['success_lo']:.1f}, {100 * r['success_hi']:.1f}] | {t} | {x} | "
                         f"{100 * r['crash_rate']:.1f} %{_no_plan(r)} |")
        lines.append("")
    lines.append("Success: reaching the goal without contact within the time limit, from a start drawn around the "
                 "case start; interval: Wilson's; time / PMM: mean over successful flights of the flight time over "
                 "its case's straight-line point-mass bound; `_fixed_map`: a Table I row, trained on one map of its "
                 "kind. Generated by " + source + ".")
    return "\n".join(lines) + "\n"


def _no_plan(row: Mapping[str, Any]) -> str:
    share = row.get("no_plan_rate") or 0.0
    return f" (no plan found: {100 * share:.1f} %)" if share else ""


def plot(rows: list[Row], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fams = list(dict.fromkeys(r.family for r in rows))
    fig, axes = plt.subplots(1, len(fams), figsize=(5.5 * len(fams), 3.6), squeeze=False)
    for ax, fam in zip(axes[0], fams):
        mine = [r for r in rows if r.family == fam]
        y = [100 * r.success_rate for r in mine]
        err = [[100 * (r.success_rate - r.success_lo) for r in mine], [100 * (r.success_hi - r.success_rate)
                                                                       for r in mine]]
        ax.barh(range(len(mine)), y, xerr=err, color=["C1" if r.policy.endswith("_fixed_map") else "C0" for r in mine])
        ax.set_yticks(range(len(mine)), [r.policy for r in mine])
        ax.invert_yaxis()
        ax.set_xlim(0, 100)
        ax.set_xlabel("success on unseen test layouts (%)")
        ax.set_title(f"{fam}: {mine[0].layouts} layouts ({mine[0].seeds})", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def log(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)
