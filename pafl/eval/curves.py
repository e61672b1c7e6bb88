"""Validation success against wall time: what a training setting buys per minute, not per iteration.

Its command (``curves`` of the CLI modules, docs/speed.md) ``LABEL=RUN_DIR ... --out JSON --plot PNG`` reads each run's
``validation.json`` (every record carries ``wall_s``, the seconds of training when its checkpoint was saved:
:class:`pafl.runner.PaflRunner`) and ``stopped.json`` where the stopping rule ended the run, and writes the points
(JSON) and a plot: overall and worst-case validation success against minutes of training, and the worst case's
flight time over its point-mass bound, one line per run, the stopping rule's checkpoint marked. docs/speed.md shows
the Columns PA teacher's recipe beside fewer PPO epochs with it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pafl.runner import STOPPED_FILE, VALIDATION_FILE, load_validation, worst_case


def load_curve(label: str, run_dir: str | Path) -> dict[str, Any]:
    """One run's validation history as a curve: per checkpoint its iteration, ``wall_s``, overall and worst-case
    success and worst-case time over the PMM bound (None where a case did not arrive), and where it stopped.

    Raises:
        FileNotFoundError: the run has no ``validation.json``.
        ValueError: its records carry no ``wall_s`` (a run trained before validation recorded its wall time).
    """
    run = Path(run_dir)
    records = load_validation(run)
    if not records:
        raise FileNotFoundError(f"{run / VALIDATION_FILE}: no validation history (train with train.validate_runs > 0)")
    points = []
    for r in records:
        if r.get("wall_s") is None:
            raise ValueError(f"{run / VALIDATION_FILE}: checkpoint {r['checkpoint']} has no wall_s (a run trained "
                             "before validation records carried their wall time: train it again)")
        cases = r.get("cases") or {}
        ratios = [x for x in (r.get("case_time_over_pmm") or {}).values() if x is not None]
        arrived = len(ratios) == len(cases) and bool(cases)
        points.append({"iteration": r["iteration"], "wall_s": r["wall_s"], "success": r["success_rate"],
                       "worst_case": worst_case(r), "worst_time_over_pmm": max(ratios) if arrived else None})
    s = run / STOPPED_FILE
    stopped = json.loads(s.read_text()) if s.is_file() else None
    return {"label": label, "run_dir": str(run), "points": points, "stopped": stopped}


def plot(curves: list[dict[str, Any]], path: Path, title: str = "") -> Path:
    """Success and worst-case time over PMM against minutes of training, a line per curve (the stop marked)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    for i, c in enumerate(curves):
        color = f"C{i}"
        t = [p["wall_s"] / 60 for p in c["points"]]
        a.plot(t, [100 * p["success"] for p in c["points"]], "-o", ms=3, color=color, label=f"{c['label']}: all cases")
        a.plot(t, [100 * p["worst_case"] for p in c["points"]], ":", color=color, label=f"{c['label']}: worst case")
        tb = [(p["wall_s"] / 60, p["worst_time_over_pmm"]) for p in c["points"] if p["worst_time_over_pmm"]]
        b.plot([x for x, _ in tb], [y for _, y in tb], "-o", ms=3, color=color, label=c["label"])
        stop = c["stopped"]
        if stop is not None:
            at = next((p for p in c["points"] if p["iteration"] == stop["iteration"]), None)
            if at is not None:
                a.axvline(at["wall_s"] / 60, color=color, lw=0.8, alpha=0.6)
                b.axvline(at["wall_s"] / 60, color=color, lw=0.8, alpha=0.6)
                a.annotate(f"stop: it {stop['iteration']}, {at['wall_s'] / 60:.1f} min",
                           (at["wall_s"] / 60, 8 + 10 * i), color=color, fontsize=8, ha="right")
    a.axhline(95, color="0.5", lw=0.8, ls="--")
    a.set(xlabel="training wall time (min)", ylabel="validation success (%)", ylim=(-3, 103))
    a.legend(fontsize=7, loc="center right")
    b.axhline(1.25, color="0.5", lw=0.8, ls="--")
    b.set(xlabel="training wall time (min)", ylabel="worst case: flight time / PMM bound")
    b.legend(fontsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
