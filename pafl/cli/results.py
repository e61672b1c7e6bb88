"""``python -m pafl.cli.results [--check]`` (``make results``): write ``docs/results.md`` from the JSON its tables
came from: Table I (``docs/data/table1.json``, what ``pafl-table1`` writes), policies on unseen drawn layouts
(``docs/data/generalise.json``, what ``pafl-generalise`` writes), Table III (``assets/table3/*/
comparison.json``) and on unseen drawn layouts (``assets/table3_unseen/*/comparison.json``; the route students':
``assets/table3_route/*/comparison.json``), the camera study
(``assets/camera_study``), throughput and latency (``docs/data``), with the
prose of ``docs/data/results.yaml``. ``--check`` fails when the page is not what they give."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import yaml

from pafl.cli.common import USER_ERRORS, report_error
from pafl.eval import camera_study, table1, table3
from pafl.eval.generalise import markdown

ROOT = Path(__file__).resolve().parents[2]
PAGE = ROOT / "docs" / "results.md"
TABLE3_WORLDS = ("columns", "office", "racing", "racing_mw")
CAMERA_WORLD = "racing_mw"


def _load(path: Path) -> Any:
    return json.loads(path.read_text())


def _section(spec: dict[str, Any], body: list[str], source: str) -> list[str]:
    out = [f"## {spec['title']}", ""]
    if spec.get("command"):
        out += [f"Command: {spec['command']}. Source: `{source}`.", ""]
    else:
        out += [f"Source: `{source}`.", ""]
    out += body + [""]
    out += [f"- {n}" for n in spec.get("notes", [])]
    return out + [""]


def _table1(root: Path, spec: dict[str, Any]) -> list[str]:
    data = _load(root / "docs" / "data" / "table1.json")
    rows = data["rows"] if isinstance(data, dict) else data  # pafl-table1's own file is the bare list
    md = table1.markdown(rows, int(data.get("runs_per_case", 20)) if isinstance(data, dict) else 20)
    return _section(spec, md.rstrip("\n").splitlines(), "docs/data/table1.json")


def _table3(root: Path, spec: dict[str, Any]) -> list[str]:
    body, every = [], []
    for world in TABLE3_WORLDS:
        f = root / "assets" / "table3" / world / "comparison.json"
        rows = _load(f)["rows"]
        every += rows
        body += [f"### {table1.WORLD_TITLES.get(world, world)}", "", *table3.markdown(rows).rstrip("\n").splitlines(),
                 ""]
    body += [f"### {spec['summary_title']}", "",
             *table3.summary_markdown(table3.world_summary(every)).rstrip("\n").splitlines()]
    return _section(spec, body, "assets/table3/<world>/comparison.json")


def _table3_unseen(root: Path, spec: dict[str, Any]) -> list[str]:
    """Table III on each drawn family's unseen test layouts (``pafl-ablation --seeds N --worlds <family> --ship``),
    from the shipped study ``assets/<spec's folder>`` (default ``table3_unseen``)."""
    body = []
    folder = spec.get("folder", "table3_unseen")
    for f in sorted((root / "assets" / folder).glob("*/comparison.json")):
        data = _load(f)
        rows = data["rows"]
        seeds = _test_seeds(f.parent)
        body += [f"### {f.parent.name}: {', '.join(sorted(seeds))}", "",
                 *table3.markdown(rows).rstrip("\n").splitlines(), "", f"#### {spec['summary_title']}", "",
                 *table3.summary_markdown(data["summary"]).rstrip("\n").splitlines(), "",
                 f"![students on unseen layouts against field of view](../assets/{folder}/{f.parent.name}/"
                 "comparison.png)", ""]
    return _section(spec, body, f"assets/{folder}/<family>/comparison.json")


def _test_seeds(study: Path) -> set[str]:
    """The test layouts the jobs of a shipped drawn-family study flew (their evaluations' ``seeds``; every camera)."""
    return {f"{c['layouts']} test layouts, {c['seeds']}"
            for c in (_load(f)["cases"][0] for f in study.rglob("eval_student.json"))}


def _camera(root: Path, spec: dict[str, Any]) -> list[str]:
    study = root / "assets" / "camera_study"
    cameras = {}
    jobs = []
    for variant in sorted(d.name for d in study.iterdir() if d.is_dir()):
        hfov, pitch = (float(x) for x in variant.removeprefix("hfov").split("_pitch"))
        cameras[variant] = (hfov, pitch)
    order = sorted(cameras, key=lambda v: cameras[v])
    for variant in order:
        for run in sorted((study / variant).iterdir()):
            row, _, seed = run.name.rpartition("_s")
            jobs.append(table3.Job(CAMERA_WORLD, row, int(seed), Path(), run, variant=variant))
    rows, _ = table3.aggregate(jobs)
    md = camera_study.markdown(camera_study.study_rows(rows, {v: cameras[v] for v in order}))
    return _section(spec, md.rstrip("\n").splitlines(), "assets/camera_study/<camera>/<row>_s<seed>/*.json")


def _throughput(root: Path, spec: dict[str, Any]) -> list[str]:
    data = _load(root / "docs" / "data" / "throughput.json")
    body = ["| metric | value | notes |", "|---|---|---|",
            *(f"| {r['metric']} | {r['value']} | {r['notes']} |" for r in data["rows"]), "", data["_source"]]
    return _section({**spec, "command": f"`{data['command']}`"}, body, "docs/data/throughput.json")


def _latency(root: Path, spec: dict[str, Any]) -> list[str]:
    data = _load(root / "docs" / "data" / "latency.json")
    body = ["| Backend | Pre-processing median [ms] | Inference median [ms] | Total [ms] |", "|---|---|---|---|",
            *(f"| {r['backend']} | {r['preprocess_ms']:.3f} | {r['inference_ms']:.3f} | {r['total_ms']:.3f} |"
              for r in data["rows"]), "", data["_source"]]
    return _section({**spec, "command": f"`{data['command']}`"}, body, "docs/data/latency.json")


def _generalise(root: Path, spec: dict[str, Any]) -> list[str]:
    rows = _load(root / "docs" / "data" / "generalise.json")
    body = [*markdown(rows, level="###").rstrip("\n").splitlines(), "", "![success on unseen layouts](generalise.png)"]
    return _section(spec, body, "docs/data/generalise.json")


def render(root: Path = ROOT) -> str:
    """The text of docs/results.md."""
    prose = yaml.safe_load((root / "docs" / "data" / "results.yaml").read_text())
    lines = ["# Results", "", "<!-- generated by make results (python -m pafl.cli.results): do not edit -->", "",
             prose["intro"], ""]
    for key, part in (("table1", _table1), ("generalise", _generalise), ("table3", _table3),
                      ("table3_unseen", _table3_unseen), ("table3_route", _table3_unseen), ("camera", _camera),
                      ("throughput", _throughput), ("latency", _latency)):
        lines += part(root, prose[key])
    return "\n".join(lines).rstrip("\n") + "\n"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="pafl-results", description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="do not write docs/results.md; fail if it differs")
    args = ap.parse_args(argv)
    try:
        text = render()
        if args.check:
            if not PAGE.is_file() or PAGE.read_text() != text:
                raise ValueError(f"{PAGE}: not what its JSON gives; run make results")
        else:
            PAGE.write_text(text)
    except USER_ERRORS as e:
        raise report_error("pafl-results", e) from None
    print(f"pafl-results: {PAGE} {'checked' if args.check else 'written'} ({text.count(chr(10))} lines)")


if __name__ == "__main__":
    main()
