"""``pafl-generalise [--families forest rooms] [--layouts N] [--runs R]``: every policy on unseen test layouts.

Per family of ``assets/generalise.yaml``: its drawn world's test split (``world.splits.test``, never trained on) is
flown by the family's policies (the drawn-world teachers and students: every ``kind: generalise`` manifest under
``assets/`` with ``world: <family>``), by the fixed-map Table I rows of its kind (``<policy>_fixed_map``, from
``assets/table1.yaml``) and by the classical planner. Writes ``generalise.json``, ``generalise.md`` and
``generalise.png`` to ``--out`` (default runs/generalise); prints the table with each family's test seed range.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import yaml

from pafl.assets import TABLE1_POLICIES
from pafl.cli.common import USER_ERRORS, compose, load_run_config, report_error

ASSETS = Path("assets")
MANIFEST = ASSETS / "generalise.yaml"
TABLE1 = Path("assets/table1.yaml")
_FAMILY_KEYS = {"world", "fixed_map", "policies"}


def read_manifest(path: Path) -> dict:
    """``{family: {world, fixed_map, policies}}``, checked: each key known, each policy a path."""
    if not path.is_file():
        raise FileNotFoundError(f"no manifest at {path}")
    spec = yaml.safe_load(path.read_text()) or {}
    for fam, entry in spec.items():
        if not isinstance(entry, dict) or set(entry) - _FAMILY_KEYS or "world" not in entry:
            raise ValueError(f"{path}: {fam}: give {{world: <configs/world name>, fixed_map: <Table I world>, "
                             f"policies: {{<name>: <asset dir>}}}}; got {entry!r}")
    return spec


def fixed_map_rows(world: str | None) -> dict[str, str]:
    """The rows of a Table I world (``assets/table1.yaml``: its state teachers and vision students), named
    ``<policy>_fixed_map``."""
    if world is None or not TABLE1.is_file():
        return {}
    rows = (yaml.safe_load(TABLE1.read_text()) or {}).get(world) or {}  # policy -> run dir (generated)
    return {f"{name}_fixed_map": str(rows[name]) for name in TABLE1_POLICIES if rows.get(name)}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-generalise", description=__doc__.splitlines()[0])
    ap.add_argument("--families", nargs="+", default=None, help="families of the manifest (default: all)")
    ap.add_argument("--manifest", type=Path, default=MANIFEST)
    ap.add_argument("--assets", type=Path, default=ASSETS, help="where the shipped drawn-world policies' manifests lie")
    ap.add_argument("--layouts", type=int, default=None, help="fly the first N test layouts (default: all)")
    ap.add_argument("--runs", type=int, default=1, help="flights per test case (default 1)")
    ap.add_argument("--classical-layouts", type=int, default=8, metavar="K",
                    help="the classical planner flies the first K test layouts (one trajectory optimisation per case, "
                         "~10 s each here; default 8)")
    ap.add_argument("--no-classical", action="store_true", help="leave the classical planner's row out")
    ap.add_argument("--no-fixed-map", action="store_true", help="leave the fixed-map Table I rows out")
    ap.add_argument("--out", type=Path, default=Path("runs/generalise"))
    args = ap.parse_args(argv)
    try:
        run(args)
    except USER_ERRORS as e:
        raise report_error("pafl-generalise", e) from None


def run(args: argparse.Namespace) -> None:
    from tqdm import tqdm

    from pafl.assets import generalise as shipped_policies
    from pafl.dynamics import QuadParams
    from pafl.eval import generalise as gen
    from pafl.eval.evaluate import student_or_teacher
    from pafl.eval.pmm import case_bounds
    from pafl.training import run_checkpoint

    spec = read_manifest(args.manifest)
    shipped = shipped_policies(args.assets) if args.assets.is_dir() else {}  # every kind: generalise manifest
    families = args.families or list(spec)
    unknown = sorted(set(families) - set(spec))
    if unknown:
        raise ValueError(f"--families: {unknown} not in {args.manifest} (it has {', '.join(spec)})")
    if args.runs < 1:
        raise ValueError(f"--runs {args.runs}: give >= 1")
    rows = []
    for fam in families:
        entry = spec[fam]
        base = compose([f"world={entry['world']}"])
        bank = gen.heldout_bank(base["world"], count=args.layouts)
        gen.log(f"pafl-generalise: {fam}: {bank.describe()}")
        bounds = case_bounds(bank, QuadParams.from_dict(dict(base["quad"])))
        policies = {**shipped.get(fam, {}), **(entry.get("policies") or {})}
        if not args.no_fixed_map:
            policies.update(fixed_map_rows(entry.get("fixed_map")))
        for name, where in policies.items():
            ckpt = run_checkpoint(where)
            run_cfg = load_run_config(ckpt.parent)
            world = gen.policy_world(base["world"], run_cfg)  # the same layouts, on the paths it learnt on
            own = bank if world == base["world"] else gen.heldout_bank(world, count=args.layouts)
            cfg = gen.flight_config(run_cfg, world, args.runs)
            loader, _ = student_or_teacher(ckpt, None, "teacher")
            flights, cases = gen.fly_policy(cfg, own, ckpt, loader, args.runs)
            rows.append(gen.summarise(fam, name, where, own, flights, cases, bounds))
            gen.log(f"  {name}: {100 * rows[-1].success_rate:.1f} % of {rows[-1].flights}")
        if not args.no_classical:
            ccfg = compose([f"world={entry['world']}", "policy=classical"])
            ccfg = gen.flight_config(ccfg, base["world"], args.runs)
            sub = gen.heldout_bank(base["world"], count=min(args.classical_layouts, bank.count))
            bar = tqdm(total=len(sub.cases), desc=f"classical on {fam}", file=sys.stderr, leave=False)
            flights, cases = gen.fly_classical(ccfg, sub, args.runs, progress=bar.update)
            bar.close()
            rows.append(gen.summarise(fam, "classical", "policy=classical", sub, flights, cases,
                                      bounds[:len(sub.cases)]))
            gen.log(f"  classical: {100 * rows[-1].success_rate:.1f} % of {rows[-1].flights}")
    gen.write(rows, args.out)
    print((args.out / "generalise.md").read_text())
    print(f"pafl-generalise: {args.out / 'generalise.json'}, generalise.md, generalise.png")


if __name__ == "__main__":
    main()
