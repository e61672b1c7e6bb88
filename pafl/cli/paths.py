"""``pafl-paths world=<name> [overrides] --set "<path.* settings>" ...``: guiding paths under several planner settings.

For each ``--set`` (comma-separated ``path.*`` fields without the prefix, e.g. ``samples=1200,seed=1``; ``""`` is
the config's own) and each case, plans the guiding path (the topological PRM, cached as in training) and the
classical row's collision-free minimum-time point-mass plan along it (``policy=classical``: the same planner, margin
and modes as Table I's classical row), and prints one JSON line: ``world``, ``setting``, ``case``, ``length_m``,
``vertices``, ``pmm_bound_s`` (the straight-line bound, the same for every path), ``plan_time_s`` (null with
``plan_error`` where no plan was found). Then a Markdown table, settings by cases, the fastest plan of each case in
bold. Why: the PRM's route depends on sampling luck, a state teacher is bound to the path it trained on, and a route
whose collision-free plan is slower caps the teacher's flight time (docs/results.md, "Guiding paths chosen by
their plan time"); this is how to choose ``path.*`` for a world before training on it.

``pafl-paths world=office --doorways``: instead, the PMM bound that sees the walls
(:func:`pafl.eval.pmm.pmm_bound_through_doorways`: a certified lower bound, milliseconds per case), one JSON line
per case and room route: ``world``, ``case``, ``route`` (the doorways in order), ``bound_s`` (from the case start
to its goal, as Table I takes it), ``flown_bound_s`` (the goal counted within the world's ``waypoint_radius`` and
the start anywhere in the ``env.start_spread`` cube: a bound on every evaluated flight), ``length_m`` (the
certified shortest horizontal track), ``crossings_xy`` (where that track crosses each doorway),
``straight_bound_s``; then a Markdown table, the fastest route of each case in bold. Needs a map with ``rooms``
and ``doorways``; the margin is ``env.clearance`` (the contact distance).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import Any


def setting_overrides(setting: str) -> list[str]:
    """``"samples=1200,seed=1"`` -> ``["path.samples=1200", "path.seed=1"]`` (``""``: none); commas inside
    brackets or braces stay with their field (``"via=[[-3, 4.7, 1.3]],seed=1"``)."""
    parts, depth, cur = [], 0, ""
    for ch in setting:
        depth += (ch in "[{") - (ch in "]}")
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
        else:
            cur += ch
    out = []
    for part in (p.strip() for p in [*parts, cur]):
        if not part:
            continue
        if "=" not in part:
            raise ValueError(f"--set {setting!r}: '{part}' is not a path field assignment (e.g. samples=1200)")
        out.append(f"path.{part.removeprefix('path.')}")
    return out


def path_rows(overrides: Sequence[str], settings: Sequence[str], cases: Sequence[int] | None = None,
              plan: bool = True, progress: bool = True) -> list[dict[str, Any]]:
    """One row per (setting, case): the guiding path's length and vertex count, the PMM bound and, with
    ``plan``, the classical collision-free plan's time along it (see the module docstring)."""
    from tqdm import tqdm

    from pafl.classical import PlanError
    from pafl.classical.evaluation import classical_config, classical_overrides
    from pafl.classical.policy import policy_loader
    from pafl.cli.common import compose
    from pafl.dynamics import QuadParams
    from pafl.eval.flights import evaluation_env
    from pafl.eval.pmm import pmm_bound_for_case
    from pafl.experiment import build_world, eval_cases

    world_name = build_world(compose(list(overrides))).name
    jobs = []
    for s in settings:
        cfg = classical_config(compose([*overrides, *classical_overrides(world_name), *setting_overrides(s)]))
        if cases is not None:
            cfg["eval"]["cases"] = list(cases)
        world = build_world(cfg, str(cfg.get("device", "cpu")))
        jobs += [(s, cfg, world, c) for c in eval_cases(cfg, world)]
    rows = []
    for s, cfg, world, c in tqdm(jobs, desc="pafl-paths", disable=not progress, file=sys.stderr):
        quad = QuadParams.from_dict(dict(cfg["quad"]))
        env = evaluation_env(cfg, c, 1)
        bound = pmm_bound_for_case(world, world.case(c), quad)
        row = {"world": world.name, "setting": s, "case": c, "length_m": round(float(env.path.length), 3),
               "vertices": len(env.path.vertices), "pmm_bound_s": round(bound, 4)}
        if plan:
            try:
                pol = policy_loader(cfg, None, env)
                row |= {"plan_time_s": round(pol.nominal.duration, 4), "plan_mode": pol.nominal.route.mode}
            except PlanError as e:
                row |= {"plan_time_s": None, "plan_error": str(e)}
        rows.append(row)
    return rows


def doorway_rows(overrides: Sequence[str], cases: Sequence[int] | None = None) -> list[dict[str, Any]]:
    """One row per (case, room route): the PMM bound through that route's doorways (see the module docstring)."""
    from pafl.cli.common import compose
    from pafl.dynamics import QuadParams
    from pafl.eval.pmm import pmm_bound_for_case, pmm_bound_through_doorways
    from pafl.experiment import build_world, eval_cases

    cfg = compose(list(overrides))
    if cases is not None:
        cfg["eval"]["cases"] = list(cases)
    world = build_world(cfg)
    if not world.doorways:
        raise ValueError(f"pafl-paths --doorways: world '{world.name}' names no rooms and doorways in its map file "
                         "(docs/worlds.md, 'Rooms and doorways')")
    quad, margin = QuadParams.from_dict(dict(cfg["quad"])), float(cfg["env"]["clearance"])
    spread = float(cfg["env"]["start_spread"])
    rows = []
    for c in eval_cases(cfg, world):
        case = world.case(c)
        straight = pmm_bound_for_case(world, case, quad)
        flown = {r.doorways: r.time for r in pmm_bound_through_doorways(world, case, quad, margin,
                                                                         world.waypoint_radius, spread)}
        for r in pmm_bound_through_doorways(world, case, quad, margin):
            rows.append({"world": world.name, "case": c, "route": list(r.doorways), "bound_s": round(r.time, 4),
                         "flown_bound_s": round(flown[r.doorways], 4), "length_m": round(r.length_m, 4),
                         "crossings_xy": r.crossings_xy.round(3).tolist(), "straight_bound_s": round(straight, 4)})
    return rows


def doorway_table(rows: Sequence[dict[str, Any]]) -> str:
    """Cases by routes: each route's bound, the fastest of each case in bold, beside the straight-line bound."""
    lines = ["| case | straight-line bound [s] | bound through the doorways, per route [s] | "
             "flown bound (every route) [s] |", "|---|---|---|---|"]
    for c in sorted({r["case"] for r in rows}):
        mine = sorted((r for r in rows if r["case"] == c), key=lambda r: r["bound_s"])
        cells = [(f"**{'-'.join(r['route']) or 'none'} {r['bound_s']:.3f}**" if i == 0 else
                  f"{'-'.join(r['route']) or 'none'} {r['bound_s']:.3f}") for i, r in enumerate(mine)]
        lines.append(f"| {c} | {mine[0]['straight_bound_s']:.3f} | " + ", ".join(cells)
                     + f" | {min(r['flown_bound_s'] for r in mine):.3f} |")
    return "\n".join(lines)


def markdown_table(rows: Sequence[dict[str, Any]]) -> str:
    """Settings by cases; each cell ``<length> m, <plan> s``; the fastest plan of each case in bold."""
    settings = list(dict.fromkeys(r["setting"] for r in rows))
    cases = sorted({r["case"] for r in rows})
    cell = {(r["setting"], r["case"]): r for r in rows}
    best = {}
    for c in cases:
        times = [r["plan_time_s"] for r in rows if r["case"] == c and r.get("plan_time_s") is not None]
        best[c] = min(times) if times else None
    lines = ["| path settings | " + " | ".join(f"case {c}" for c in cases) + " |",
             "|---|" + "---|" * len(cases)]
    for s in settings:
        parts = []
        for c in cases:
            r = cell.get((s, c))
            if r is None:
                parts.append("")
                continue
            t = r.get("plan_time_s")
            plan = "" if "plan_time_s" not in r else (", no plan" if t is None else
                                                       (f", **{t:.3f} s**" if t == best[c] else f", {t:.3f} s"))
            parts.append(f"{r['length_m']:.2f} m{plan}")
        lines.append(f"| {s or '(config)'} | " + " | ".join(parts) + " |")
    bounds = {r["case"]: r["pmm_bound_s"] for r in rows}
    lines.append("| PMM bound (straight line) | " + " | ".join(f"{bounds[c]:.3f} s" for c in cases) + " |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-paths", description=__doc__.splitlines()[0])
    ap.add_argument("overrides", nargs="*", help="Hydra overrides, e.g. world=office (quad=planner is the default)")
    ap.add_argument("--set", dest="settings", action="append", default=None, metavar="FIELDS",
                    help='path.* fields for one candidate, comma-separated ("samples=1200,seed=1"; a bracketed '
                         'value stays whole: "via=[[-3.0, -5.4, 1.3]]"); repeat for more; "" is the config\'s own '
                         '(default: only that)')
    ap.add_argument("--cases", type=int, nargs="*", default=None, help="case indices (default: eval.cases, else all)")
    ap.add_argument("--no-plan", action="store_true", help="path lengths only, no classical plan (fast)")
    ap.add_argument("--doorways", action="store_true",
                    help="the PMM bound through each room route's doorways instead (walled maps: Office)")
    ap.add_argument("--out", default=None, help="also write the JSON lines to this file")
    args = ap.parse_args(argv)
    from hydra.errors import HydraException

    from pafl.cli.common import USER_ERRORS, report_error

    overrides = list(args.overrides)
    if not any(o.startswith("quad=") for o in overrides):
        overrides.append("quad=planner")
    try:
        if args.doorways:
            rows = doorway_rows(overrides, args.cases)
        else:
            rows = path_rows(overrides, args.settings if args.settings is not None else [""], args.cases,
                             plan=not args.no_plan)
    except (*USER_ERRORS, HydraException) as e:  # a path field that does not exist fails in the composition
        raise report_error("pafl-paths", e) from None
    lines = [json.dumps(r) for r in rows]
    print("\n".join(lines))
    if args.out:
        with open(args.out, "w") as f:
            f.write("\n".join(lines) + "\n")
    print(doorway_table(rows) if args.doorways else markdown_table(rows))


if __name__ == "__main__":
    main()
