"""pafl-latency: rows per backend and component, the Table II-shaped Markdown, the CLI's JSON lines."""

from __future__ import annotations

import json

import numpy as np

from pafl.vision.latency import markdown_table, measure
from pafl.vision.student import save_student
from tests.vision.conftest import TINY_SPEC


def _frame():
    own = np.array([0.0, 5.0, 0.0, 0.1, 0.0, -0.1, 0.5, 0.0, 0.0, 0.0], np.float32)  # v, omega, last action
    return np.full((12, 16), 4.0, np.float32), own, np.array([1.0, 0.0, 0.0, 0.0], np.float32)


def test_measure_rows_and_table(tiny_student, tmp_path):
    student, _ = tiny_student
    rows = measure(student, *_frame(), calls=20, warmup=5, export_dir=tmp_path)
    timed = [r for r in rows if r["component"] != "skipped"]
    assert {(r["backend"], r["component"]) for r in timed} >= {("eager", "preprocess"), ("eager", "inference"),
                                                               ("torchscript", "preprocess"),
                                                               ("torchscript", "inference")}
    for r in timed:
        assert r["median_ms"] > 0 and r["std_ms"] >= 0 and r["calls"] == 20 and r["threads"] == 1 and r["batch"] == 1
        assert r["max_abs_diff_vs_eager"] < 1e-4
    assert (tmp_path / "student.torchscript.pt").is_file()
    table = markdown_table(rows)
    assert table.startswith("| Method | Components | median [ms] | σ [ms] | Share [%] | Total Proc. Latency [ms] |")
    assert "| pafl student, eager PyTorch | Pre-processing |" in table and "|  | NN inference |" in table
    assert "1.41" in table  # the paper's total, for reference


def test_skipped_backend_is_reported(tiny_student):
    student, _ = tiny_student
    rows = measure(student, *_frame(), calls=5, warmup=1, backends=("onnx",), export_dir=None)
    assert rows == [{"metric": "latency", "backend": "onnx", "component": "skipped",
                     "reason": "onnx needs an export dir"}]
    assert "skipped: onnx needs an export dir" in markdown_table(rows)


def test_cli_prints_json_lines_and_writes_files(tiny_student, tmp_path, capsys):
    from pafl.cli.latency import main

    student, _ = tiny_student
    save_student(student, tmp_path / "student" / "model_3.pt", TINY_SPEC, 12, 16)
    main([str(tmp_path / "student"), "--calls", "10", "--warmup", "2", "--backends", "eager"])
    out = capsys.readouterr().out.splitlines()
    lines = [json.loads(x) for x in out if x.startswith("{")]
    assert [(r["backend"], r["component"]) for r in lines] == [("eager", "preprocess"), ("eager", "inference")]
    assert lines[0]["checkpoint"].endswith("model_3.pt") and lines[0]["input"] == "synthetic frame"
    assert (tmp_path / "student" / "latency" / "latency.md").is_file()
    assert len((tmp_path / "student" / "latency" / "latency.jsonl").read_text().splitlines()) == 2
