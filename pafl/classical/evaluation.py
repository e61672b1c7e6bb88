"""The classical rows of Table I: :func:`evaluate_classical` flies ``policy=classical`` through
:func:`pafl.eval.evaluate.evaluate` (same starts, success rules, tables and plots as a checkpoint), and
:func:`safe_time_scale` finds, per case, the smallest time scale in a grid at which it succeeds often enough.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from pafl.classical.policy import policy_loader
from pafl.compose import config_dir  # the configs folder
from pafl.eval.evaluate import evaluate
from pafl.experiment import build_world, eval_cases

SCALE_GRID = (1.0, 1.1, 1.2, 1.3, 1.4, 1.5, 1.75, 2.0, 2.5, 3.0)
"""Time scales tried by :func:`safe_time_scale`, smallest first."""


def classical_config(cfg: Mapping[str, Any], time_scale: float | None = None) -> dict[str, Any]:
    """A copy of ``cfg`` set to fly the classical policy: ``policy`` from ``configs/policy/classical.yaml``
    where the config has none, ``policy.time_scale`` where given, the paper's SB-MPC column, no logger."""
    out = copy.deepcopy(dict(cfg))
    if not out.get("policy"):
        out["policy"] = yaml.safe_load((Path(config_dir()) / "policy" / "classical.yaml").read_text())
    if time_scale is not None:
        out["policy"]["time_scale"] = float(time_scale)
    out.setdefault("eval", {})["paper"] = "classical"  # paper_table1.csv: sampling-based planner + MPC
    out["logger"] = {"type": "none"}
    return out


def classical_overrides(world: str) -> list[str]:
    """Hydra overrides that select the classical policy as Table I's classical row flies it in ``world``: on the
    gate track (Racing MW) only via balls on the guiding path (docs/classical.md)."""
    return ["policy=classical", *(["policy.planner.modes=[path]"] if world == "racing_mw" else [])]


def label_for(time_scale: float) -> str:
    """Row label: ``classical``, or ``classical-x<λ>`` when slowed down."""
    return "classical" if float(time_scale) == 1.0 else f"classical-x{float(time_scale):g}"


def evaluate_classical(cfg: Mapping[str, Any], out_dir: str | Path, time_scale: float | None = None,
                       label: str | None = None, progress: bool = False) -> list[dict[str, Any]]:
    """Fly the classical policy on ``eval.cases`` of ``cfg``'s world; the rows of
    :func:`pafl.eval.evaluate.evaluate` plus ``time_scale``, ``plan_time_s`` (the nominal plan from the case
    start, λ = 1), ``plan_time_scaled_s``, ``plan_time_flown_mean_s`` (the plans from the drawn starts)."""
    c = classical_config(cfg, time_scale)
    lam = float(c["policy"].get("time_scale", 1.0))
    return evaluate(c, None, out_dir, label=label or label_for(lam), progress=progress, policy_loader=policy_loader)


def safe_time_scale(cfg: Mapping[str, Any], out_dir: str | Path, grid: Sequence[float] = SCALE_GRID,
                    target: float = 0.95, progress: bool = False) -> list[dict[str, Any]]:
    """Per case of ``eval.cases``, the smallest time scale of ``grid`` whose success rate reaches ``target``.

    Returns one row per case: the row flown at that scale (labelled ``classical-safe``), with ``safe_time_scale``
    (None where no scale of the grid reached ``target``: then the row is the largest scale's) and
    ``scale_search`` (scale -> success rate, every scale tried). Writes ``<out_dir>/safe.json``.
    """
    grid = sorted(float(g) for g in grid)
    if not grid or grid[0] < 1.0:
        raise ValueError(f"safe_time_scale: the grid {grid} must hold time scales >= 1")
    base = classical_config(cfg)
    world = build_world(base, str(base.get("device", "cpu")))
    out, rows = Path(out_dir), []
    for case in eval_cases(base, world):
        tried, row = {}, None
        for lam in grid:
            c = copy.deepcopy(base)
            c["eval"]["cases"] = [case]
            row = evaluate_classical(c, out / f"case{case}_x{lam:g}", lam, label="classical-safe", progress=progress)[0]
            tried[lam] = row["success_rate"]
            if row["success_rate"] >= target:
                break
        row["safe_time_scale"] = row["time_scale"] if row["success_rate"] >= target else None
        row["scale_search"] = tried
        rows.append(row)
    out.mkdir(parents=True, exist_ok=True)
    (out / "safe.json").write_text(json.dumps({"target": target, "grid": grid, "cases": rows}, indent=2))
    return rows
