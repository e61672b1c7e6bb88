"""``pafl-ablation``: the perception-aware ablation on Racing MW as one Hydra multirun.

Trains and evaluates ``experiment=racing_mw_teacher`` (k_pa = 0.1) and ``experiment=racing_mw_nopa``
(k_pa = 0) in one ``pafl-train -m`` sweep, then writes ``comparison.md`` / ``comparison.json`` in the
sweep dir: success and flight time of both teachers beside the paper's Table III state rows.
``--profile smoke`` shrinks every budget so that the whole loop runs in minutes.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

PROFILES = {
    "full": [],
    "smoke": ["num_envs=64", "train.max_iterations=3", "algo.num_steps_per_env=16", "eval.runs_per_case=4",
              "logger=none"],
}
PAPER_III = {"racing_mw_teacher": ("PA state (teacher)", "100 %", "8.52"),
             "racing_mw_nopa": ("non-PA state (teacher)", "100 %", "7.78")}


def comparison(sweep_dir: Path) -> list[dict]:
    rows = []
    order = list(PAPER_III)
    found = sorted(sweep_dir.glob("*/eval/results.json"),
                   key=lambda p: order.index(p.parent.parent.name) if p.parent.parent.name in order else len(order))
    for res in found:
        for r in json.loads(res.read_text())["cases"]:
            r["job_dir"] = str(res.parent.parent)
            rows.append(r)
    return rows


def comparison_table(rows: list[dict]) -> str:
    lines = ["| Policy | Success [%] | Flight time [s] | PMM bound [s] | Paper (Table III) |", "|---|---|---|---|---|"]
    for r in rows:
        name, ok, t_ref = PAPER_III.get(r.get("label", ""), (r.get("label", ""), "–", "–"))
        t = f"{r['time_mean_s']:.2f} ± {r['time_std_s']:.2f}" if r["time_mean_s"] is not None else "–"
        lines.append(f"| {name} | {100 * r['success_rate']:.0f} | {t} | {r['pmm_bound_s']:.2f} | {ok}, {t_ref} s |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-ablation", description=__doc__.splitlines()[0])
    ap.add_argument("--profile", choices=sorted(PROFILES), default="full")
    ap.add_argument("overrides", nargs="*", help="extra Hydra overrides for both jobs")
    args = ap.parse_args(argv)
    sweep_dir = Path("runs/ablation") / f"{args.profile}_{time.strftime('%Y-%m-%d_%H-%M-%S')}"
    cmd = [str(Path(sys.executable).with_name("pafl-train")), "-m", "experiment=racing_mw_teacher,racing_mw_nopa",
           "train.evaluate=true", "train.label=${run_name}", f"hydra.sweep.dir={sweep_dir}",
           "hydra.sweep.subdir=${run_name}", *PROFILES[args.profile], *args.overrides]
    print("pafl-ablation:", " ".join(cmd), flush=True)
    subprocess.run(cmd, check=True)
    rows = comparison(sweep_dir)
    if len(rows) < 2:
        raise SystemExit(f"pafl-ablation: expected two evaluated jobs under {sweep_dir}, found {len(rows)}")
    (sweep_dir / "comparison.json").write_text(json.dumps(rows, indent=2))
    table = comparison_table(rows)
    (sweep_dir / "comparison.md").write_text(table)
    print(table)
    print(f"pafl-ablation: {sweep_dir}/comparison.md")


if __name__ == "__main__":
    main()
