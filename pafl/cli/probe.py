"""``python -m pafl.cli.probe RUN [--epochs 5] [--sets ...] [--out JSON]``: which information predicts the teacher's
labels over a ``pafl-vision`` run's records (:mod:`pafl.vision.probe`), beside the run's own student."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from pafl.cli.common import USER_ERRORS, report_error
from pafl.compose import load_run_config
from pafl.vision.data import FrameStore
from pafl.vision.probe import SETS, probe_inputs


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m pafl.cli.probe", description=__doc__.splitlines()[0])
    ap.add_argument("run", help="a pafl-vision run dir (its data/ and config.yaml)")
    ap.add_argument("--epochs", type=int, default=5, help="passes of each probe over the training records")
    ap.add_argument("--sets", nargs="+", default=None,
                    help=f"input sets (default: every one of {', '.join(SETS)} the run's frames give)")
    ap.add_argument("--out", default=None, help="write the probes as JSON here")
    args = ap.parse_args(argv)
    run = Path(args.run)
    try:
        store = FrameStore(run / "data")
        observation = (load_run_config(run).get("env") or {}).get("observation") or {}
        probes = probe_inputs(store, observation, None if args.sets is None else tuple(args.sets), args.epochs)
    except USER_ERRORS as e:
        raise report_error("probe", e) from None
    results = run / "results.json"
    history = json.loads(results.read_text())["distill"]["history"] if results.is_file() else []
    own = next((r["heldout_mse"] for r in reversed(history) if r.get("heldout_mse") is not None), None)
    print(f"## what predicts the teacher's labels over {len(store)} records of {run} (held out by vehicle)\n")
    print("| inputs | numbers | train mse | held-out mse |\n|---|---|---|---|")
    for name, p in probes.items():
        print(f"| {name} | {p['inputs']} | {p['train_mse']:.4f} | {p['heldout_mse']:.4f} |")
    if own is not None:
        print(f"| the run's vision student (its last round) | | | {own:.4f} |")
    if args.out:
        Path(args.out).write_text(json.dumps({"run": str(run), "records": len(store), "epochs": args.epochs,
                                              "probes": probes, "student_heldout_mse": own}, indent=1) + "\n")


if __name__ == "__main__":
    main()
