"""The camera study (pafl.eval.camera_study, `pafl-camera-study`): geometry, the grid and the pooling by hand."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from pafl.eval.camera_study import markdown, plan_study, plot, settings, study_rows, vfov_for
from pafl.eval.stats import wilson_interval

MANIFEST = {"racing_mw": {"state_nonpa": Path("assets/table1/racing_mw/state_nonpa"),
                          "teacher_pa": Path("assets/table1/racing_mw/teacher_pa")}}


def test_vertical_field_of_view_by_hand():
    # 64 x 48 px: tan(v / 2) = tan(h / 2) * 48 / 64
    assert vfov_for(90.0, 64, 48) == pytest.approx(math.degrees(2 * math.atan(0.75)))  # 73.74 deg
    assert vfov_for(90.0, 64, 48) == pytest.approx(73.7398, abs=1e-4)
    # the shipped camera: 70 deg vertical is 86 deg horizontal (configs/sensor/depth.yaml)
    hfov = math.degrees(2 * math.atan(math.tan(math.radians(35.0)) * 64 / 48))
    assert hfov == pytest.approx(86.07, abs=0.01) and vfov_for(hfov, 64, 48) == pytest.approx(70.0)
    for bad in (0.0, 180.0, -5.0, 200.0):
        with pytest.raises(ValueError, match=r"horizontal field of view must lie in \(0, 180\)"):
            vfov_for(bad, 64, 48)


def test_the_grid_sets_each_camera(tmp_path):
    jobs = plan_study(MANIFEST, "racing_mw", [60, 120], [0, 45], [0], tmp_path)
    assert len(jobs) == 2 * 2 * 2  # fov x pitch x teacher rows
    j = jobs[0]
    assert j.variant == "hfov60_pitch0" and j.run_dir == tmp_path / "hfov60_pitch0" / "racing_mw" / "state_nonpa_s0"
    assert j.overrides == (f"sensor.camera.vfov_deg={vfov_for(60, 64, 48):.4f}", "sensor.camera.mount_pitch_deg=0")
    assert {x.variant for x in jobs} == {"hfov60_pitch0", "hfov60_pitch45", "hfov120_pitch0", "hfov120_pitch45"}


def _results(run_dir: Path, who: str, rate: float, runs: int = 10) -> None:
    d = run_dir / "eval" / who
    d.mkdir(parents=True, exist_ok=True)
    case = {"case": 0, "success_rate": rate, "runs": runs, "time_mean_s": 7.0 if rate else None,
            "time_std_s": 0.1 if rate else None, "yaw_error_deg_median": 12.0, "pmm_bound_s": 5.9}
    (d / "results.json").write_text(json.dumps({"cases": [case]}))


def test_pooled_success_per_camera_and_the_plot(tmp_path):
    from pafl.eval.table3 import aggregate

    jobs = plan_study(MANIFEST, "racing_mw", [60, 90], [45], [0, 1], tmp_path)
    rates = {"hfov60_pitch45": {"state_nonpa": (0.3, 0.5), "teacher_pa": (0.9, 1.0)},
             "hfov90_pitch45": {"state_nonpa": (0.7, 0.7), "teacher_pa": (1.0, 1.0)}}  # n of n: an error bar of 0
    for j in jobs:
        _results(j.run_dir, "teacher", 1.0)
        _results(j.run_dir, "student", rates[j.variant][j.row][j.seed])
    srows = study_rows(aggregate(jobs)[0], settings([60, 90], [45]))
    pa60 = next(r for r in srows if r["variant"] == "hfov60_pitch45" and r["policy"] == "student_pa")
    assert pa60["hfov_deg"] == 60 and pa60["pitch_deg"] == 45 and pa60["success_per_seed"] == [0.9, 1.0]
    assert pa60["successes"] == 19 and pa60["flights"] == 20
    assert pa60["success_ci95_pooled"] == pytest.approx(list(wilson_interval(19, 20)))
    nopa90 = next(r for r in srows if r["variant"] == "hfov90_pitch45" and r["policy"] == "student_nonpa")
    assert nopa90["success_mean"] == pytest.approx(0.7) and nopa90["success_ci95_seeds"] == pytest.approx([0.7, 0.7])
    assert "| 60 | 45 | student_pa | 2 | 90, 100 | 95 [" in markdown(srows)
    png = plot(srows, tmp_path / "study.png", "test")
    assert png.stat().st_size > 10_000


@pytest.mark.slow
def test_camera_study_end_to_end_at_toy_budgets(tmp_path):
    """`pafl-camera-study --profile smoke --launcher joblib` on Columns: 2 fields of view x 1 pitch x 2 teachers as
    one Hydra multirun, two jobs at a time; the table and the plot."""
    from tests.trust.util import BIN, run

    root = Path(__file__).resolve().parents[2]
    run([str(BIN / "pafl-camera-study"), "--world", "columns", "--hfov", "60", "120", "--pitch", "45", "--runs", "2",
         "--profile", "smoke", "--out", str(tmp_path / "cam"), "--docs", str(tmp_path / "docs"),
         "--launcher", "joblib"], cwd=root)
    data = json.loads((tmp_path / "cam" / "camera_study.json").read_text())
    assert {(r["hfov_deg"], r["policy"]) for r in data["settings"] if r["policy"].startswith("student")} == {
        (h, p) for h in (60.0, 120.0) for p in ("student_pa", "student_nonpa")}
    assert (tmp_path / "docs" / "camera_study_columns.png").is_file()
    assert (tmp_path / "docs" / "camera_study_columns.md").read_text().startswith("| Horizontal FOV")
