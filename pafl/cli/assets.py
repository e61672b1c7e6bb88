"""``python -m pafl.cli.assets [--check]`` (``make manifests``): verify every manifest under ``assets/`` (each named
file against its sha256, every directory named by a manifest) and write ``assets/table1.yaml`` from the Table I
manifests; with ``--check``, fail instead when ``assets/table1.yaml`` is not what the manifests give."""

from __future__ import annotations

import argparse
from pathlib import Path

from pafl.assets import ManifestError, manifests, table1_text, unnamed_dirs, verify
from pafl.cli.common import USER_ERRORS, report_error

ROOT = Path(__file__).resolve().parents[2] / "assets"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-assets", description=__doc__.splitlines()[0])
    ap.add_argument("--root", type=Path, default=ROOT, help="the assets folder")
    ap.add_argument("--check", action="store_true", help="do not write assets/table1.yaml; fail if it differs")
    args = ap.parse_args(argv)
    try:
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
