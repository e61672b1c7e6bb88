"""pafl-eval warns when a teacher is flown on guiding paths planned with other settings than it trained on: a
state teacher follows its own path's line (docs/results.md, "Office's guiding paths")."""

from __future__ import annotations

from pathlib import Path

from pafl.cli.evaluate import path_changes, warn_path_changes

ROOT = Path(__file__).resolve().parents[1]
TEACHER = ROOT / "assets" / "table1" / "office" / "teacher_pa" / "model_1447.pt"
STUDENT = ROOT / "assets" / "table1" / "office" / "student_pa" / "model_9.pt"


def test_path_changes_name_each_changed_key_with_both_values():
    trained = {"path": {"samples": 300, "clearance": 0.35, "seed": 0}}
    assert path_changes(trained, {"path": {"samples": 300, "clearance": 0.35, "seed": 0}}) == []
    assert path_changes(trained, {"path": {"samples": 1200, "clearance": 0.35, "seed": 1}}) == [
        "path.samples: 300 -> 1200", "path.seed: 0 -> 1"]
    assert path_changes({}, {"path": {"samples": 300}}) == ["path.samples: None -> 300"]


def test_a_teacher_on_other_paths_is_warned_a_student_is_not(capsys):
    trained, flown = {"path": {"samples": 300}}, {"path": {"samples": 1200}}
    warn_path_changes(trained, flown, TEACHER)
    err = capsys.readouterr().err
    assert "pafl-eval: warning: path.samples: 300 -> 1200" in err and "follows its guiding path" in err
    warn_path_changes(trained, trained, TEACHER)  # the same paths: silent
    warn_path_changes(trained, flown, STUDENT)  # a student sees depth, not the path: silent
    assert capsys.readouterr().err == ""
