"""``python -m pafl.cli.assets [--check]`` (``make manifests``): verify every manifest under ``assets/`` (each named
file against its sha256, every directory named by a manifest) and write ``assets/table1.yaml`` from the Table I
manifests; with ``--check``, fail instead when ``assets/table1.yaml`` is not what the manifests give.

``--ship RUN --family F --policy P --recipe R``: copy a finished drawn-world recipe's last stage (a teacher's or a
student's run dir) into ``assets/generalise/F/P`` with its manifest. ``--test-evaluation generalise.json``: every
drawn-world manifest takes its row of pafl-generalise's test-layout results as its evaluation."""

from __future__ import annotations

import argparse
import json
import subprocess
from pathlib import Path

from pafl.assets import (
    ManifestError,
    attach_test_evaluation,
    manifests,
    ship_generalise,
    table1_text,
    unnamed_dirs,
    verify,
)
from pafl.cli.common import USER_ERRORS, report_error

ROOT = Path(__file__).resolve().parents[2] / "assets"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-assets", description=__doc__.splitlines()[0])
    ap.add_argument("--root", type=Path, default=ROOT, help="the assets folder")
    ap.add_argument("--check", action="store_true", help="do not write assets/table1.yaml; fail if it differs")
    ap.add_argument("--ship", type=Path, default=None, metavar="RUN",
                    help="a drawn-world recipe's finished last stage to ship (with --family, --policy, --recipe)")
    ap.add_argument("--family", default=None)
    ap.add_argument("--policy", default=None)
    ap.add_argument("--recipe", default=None)
    ap.add_argument("--test-evaluation", type=Path, default=None, metavar="JSON",
                    help="pafl-generalise's generalise.json: the drawn-world manifests' evaluation on the test layouts")
    args = ap.parse_args(argv)
    try:
        if args.ship is not None:
            if not (args.family and args.policy and args.recipe):
                raise ValueError("--ship: give --family, --policy and --recipe")
            commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True,
                                    cwd=args.root.parent).stdout.strip() or "unknown"
            dst = ship_generalise(args.ship, args.family, args.policy, args.recipe, args.root, commit)
            print(f"pafl-assets: shipped {dst}")
        if args.test_evaluation is not None:
            rows = json.loads(args.test_evaluation.read_text())
            for f in attach_test_evaluation(args.root, rows, f"{args.test_evaluation} (make generalise)"):
                print(f"pafl-assets: {f}: evaluation on the test layouts")
        found = manifests(args.root)
        for m in found:
            verify(m)
        loose = unnamed_dirs(args.root)
        if loose:
            raise ManifestError(f"{args.root}: directories no manifest names: "
                                f"{', '.join(str(d.relative_to(args.root)) for d in loose)}")
        out = args.root / "table1.yaml"
        text = table1_text(args.root)
        if args.check:
            if not out.is_file() or out.read_text() != text:
                raise ManifestError(f"{out}: not what the Table I manifests give; run make manifests")
        else:
            out.write_text(text)
    except USER_ERRORS as e:
        raise report_error("pafl-assets", e) from None
    print(f"pafl-assets: {len(found)} manifests verified; {out} {'checked' if args.check else 'written'}")


if __name__ == "__main__":
    main()
