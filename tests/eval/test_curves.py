"""Validation success against wall time (pafl.eval.curves, python -m pafl.cli.curves)."""

from __future__ import annotations

import json

import pytest

from pafl.cli import curves as cli
from pafl.eval.curves import load_curve


def _run(path, records, stopped=None):
    path.mkdir(parents=True)
    (path / "validation.json").write_text(json.dumps(records))
    if stopped is not None:
        (path / "stopped.json").write_text(json.dumps(stopped))
    return path


def _rec(it, wall, cases, ratios):
    return {"iteration": it, "checkpoint": f"model_{it}.pt", "wall_s": wall,
            "success_rate": sum(cases.values()) / len(cases), "cases": cases, "case_time_over_pmm": ratios}


def test_a_curve_takes_the_worst_case_and_its_time_only_once_every_case_arrives(tmp_path):
    run = _run(tmp_path / "a", [_rec(25, 40.0, {"0": 1.0, "1": 0.5}, {"0": 1.3, "1": 1.6}),
                                _rec(0, 1.5, {"0": 0.0, "1": 0.4}, {"0": None, "1": 1.7})],
               stopped={"iteration": 25, "checkpoint": "model_25.pt", "wall_s": 41.0})
    c = load_curve("before", run)
    assert [p["iteration"] for p in c["points"]] == [0, 25]  # sorted by iteration
    assert c["points"][0] == {"iteration": 0, "wall_s": 1.5, "success": 0.2, "worst_case": 0.0,
                              "worst_time_over_pmm": None}  # case 0 did not arrive: no worst time
    assert c["points"][1]["worst_case"] == 0.5 and c["points"][1]["worst_time_over_pmm"] == 1.6
    assert c["stopped"]["iteration"] == 25


def test_the_cli_writes_points_and_plot_and_refuses_a_history_without_wall_time(tmp_path, capsys):
    a = _run(tmp_path / "a", [_rec(0, 2.0, {"0": 0.5}, {"0": 1.4}), _rec(25, 30.0, {"0": 1.0}, {"0": 1.2})],
             stopped={"iteration": 25, "checkpoint": "model_25.pt", "wall_s": 31.0})
    b = _run(tmp_path / "b", [_rec(0, 1.0, {"0": 0.0}, {"0": None})])
    cli.main([f"before={a}", f"after={b}", "--out", str(tmp_path / "out" / "curve.json"),
              "--plot", str(tmp_path / "out" / "curve.png")])
    data = json.loads((tmp_path / "out" / "curve.json").read_text())
    assert [c["label"] for c in data] == ["before", "after"] and data[1]["stopped"] is None
    assert (tmp_path / "out" / "curve.png").stat().st_size > 10_000
    assert "before: stopped at iteration 25 after 31 s" in capsys.readouterr().out
    old = _run(tmp_path / "old", [{"iteration": 0, "checkpoint": "model_0.pt", "success_rate": 0.0, "cases": {}}])
    with pytest.raises(SystemExit) as e:
        cli.main([f"old={old}", "--out", str(tmp_path / "x.json"), "--plot", str(tmp_path / "x.png")])
    assert e.value.code == 2 and "no wall_s" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        cli.main(["no-label", "--out", str(tmp_path / "x.json"), "--plot", str(tmp_path / "x.png")])
