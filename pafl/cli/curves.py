"""``python -m pafl.cli.curves LABEL=RUN_DIR [LABEL=RUN_DIR ...] --out JSON --plot PNG``: validation success against
training wall time, a line per run (:mod:`pafl.eval.curves`): the points as JSON and the plot."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from pafl.cli.common import USER_ERRORS, report_error
from pafl.eval.curves import load_curve, plot


def _labelled(arg: str) -> tuple[str, str]:
    label, sep, run = arg.partition("=")
    if not sep or not label or not run:
        raise argparse.ArgumentTypeError(f"{arg!r}: expected LABEL=RUN_DIR")
    return label, run


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="python -m pafl.cli.curves",
                                 description="validation success against training wall time, a line per run")
    ap.add_argument("runs", nargs="+", type=_labelled, metavar="LABEL=RUN_DIR")
    ap.add_argument("--out", required=True, help="the curves' points (JSON)")
    ap.add_argument("--plot", required=True, help="the plot (PNG)")
    ap.add_argument("--title", default="")
    args = ap.parse_args(argv)
    try:
        curves = [load_curve(label, run) for label, run in args.runs]
    except USER_ERRORS as e:
        raise report_error("curves", e) from None
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(curves, indent=1) + "\n")
    plot(curves, Path(args.plot), args.title)
    for c in curves:
        stop = c["stopped"]
        print(f"{c['label']}: " + (f"stopped at iteration {stop['iteration']} after {stop['wall_s']:.0f} s"
                                   if stop else "did not stop by its rule"))
    print(f"wrote {out}, {args.plot}")


if __name__ == "__main__":
    main()
