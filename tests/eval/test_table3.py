"""Table III with statistics (pafl.eval.table3, `pafl-ablation --seeds`): the aggregation by hand."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from pafl.eval.stats import t_interval, wilson_interval
from pafl.eval.table3 import Job, aggregate, markdown, plan_jobs, summary_markdown, sweep_command, world_summary


def _write(job: Job, who: str, rate: float, runs: int, t: float | None, sd: float | None, yaw: float) -> None:
    d = job.run_dir / "eval" / who
    d.mkdir(parents=True, exist_ok=True)
    case = {"case": 0, "success_rate": rate, "runs": runs, "time_mean_s": t, "time_std_s": sd,
            "yaw_error_deg_median": yaw, "pmm_bound_s": 0.93, "paper_success_pct": "100", "paper_time_s": "1.10"}
    (d / "results.json").write_text(json.dumps({"cases": [case]}))


def test_t_interval_by_hand():
    mean, lo, hi = t_interval([0.6, 0.8, 1.0])  # sd 0.2, t(0.975, 2) = 4.303: half = 4.303 * 0.2 / sqrt(3)
    assert mean == pytest.approx(0.8) and lo == pytest.approx(0.8 - 4.303 * 0.2 / math.sqrt(3))
    assert hi == 1.0  # clipped to a rate
    assert t_interval([0.5, 0.5]) == (0.5, 0.5, 0.5)
    assert t_interval([0.3]) == (0.3, 0.0, 1.0)  # one seed: no spread to estimate
    with pytest.raises(ValueError):
        t_interval([])


def test_aggregate_pools_seeds_by_hand(tmp_path):
    jobs = [Job("columns", "teacher_pa", s, Path("t.pt"), tmp_path / f"teacher_pa_s{s}") for s in (0, 1, 2)]
    for job, rate, t, yaw in zip(jobs, (0.6, 0.8, 1.0), (1.0, 1.2, 1.1), (10.0, 20.0, 30.0)):
        _write(job, "teacher", 1.0, 20, 1.1, 0.0, 5.0)
        _write(job, "student", rate, 20, t, 0.1, yaw)
    assert all(j.done(20) for j in jobs) and not jobs[0].done(50)
    rows, per_seed = aggregate(jobs)
    assert [(r["policy"], r["seeds"]) for r in rows] == [("teacher_pa", [0, 1, 2]), ("student_pa", [0, 1, 2])]
    assert len(per_seed) == 6
    s = rows[1]
    assert s["success_per_seed"] == [0.6, 0.8, 1.0] and s["success_mean"] == pytest.approx(0.8)
    assert s["successes"] == 48 and s["flights"] == 60  # 12 + 16 + 20 of 3 x 20
    assert s["success_ci95_pooled"] == [round(v, 4) for v in wilson_interval(48, 60)]
    # time over the successful flights of all seeds: (12 * 1.0 + 16 * 1.2 + 20 * 1.1) / 48
    m = (12 * 1.0 + 16 * 1.2 + 20 * 1.1) / 48
    assert s["time_mean_s"] == pytest.approx(m)
    var = (12 * (0.01 + (1.0 - m) ** 2) + 16 * (0.01 + (1.2 - m) ** 2) + 20 * (0.01 + (1.1 - m) ** 2)) / 48
    assert s["time_std_s"] == pytest.approx(math.sqrt(var))
    assert s["yaw_error_deg"] == pytest.approx(20.0) and s["name"] == "PA vision (student)"
    assert all(r["last3_spread_points"] is None for r in per_seed)  # no DAgger record in these runs
    table = markdown(rows)
    assert "| columns | 0 | PA vision (student) | 3 | 60, 80, 100 | 80 [" in table and "of 60 |" in table


def test_plan_jobs_names_what_is_missing(tmp_path):
    with pytest.raises(ValueError, match="world 'moon' has no student experiment"):
        plan_jobs({}, ["moon"], [0], tmp_path)
    with pytest.raises(ValueError, match="office: no shipped state_nonpa teacher"):
        plan_jobs({"office": {"teacher_pa": Path("assets/table1/office/teacher_pa")}}, ["office"], [0], tmp_path)
    shipped = {"columns": {"state_nonpa": Path("assets/table1/columns/state_nonpa"),
                           "teacher_pa": Path("assets/table1/columns/teacher_pa")}}
    jobs = plan_jobs(shipped, ["columns"], [0, 1], tmp_path)
    assert [(j.row, j.seed, j.teacher.name) for j in jobs] == [
        ("state_nonpa", 0, "model_175.pt"), ("state_nonpa", 1, "model_175.pt"),
        ("teacher_pa", 0, "model_175.pt"), ("teacher_pa", 1, "model_175.pt")]
    assert jobs[3].run_dir == tmp_path / "columns" / "teacher_pa_s1"
    one = plan_jobs({"columns": {"state_nonpa": Path("assets/table1/columns/state_nonpa"),
                                 "teacher_pa": Path("assets/table1/columns/teacher_pa")}}, ["columns"], [0], tmp_path,
                    rows=["teacher_pa"])
    assert [(j.row, j.seed) for j in one] == [("teacher_pa", 0)]
    with pytest.raises(ValueError, match="rows \\['pa'\\]"):
        plan_jobs({}, ["columns"], [0], tmp_path, rows=["pa"])


def test_the_study_is_one_hydra_multirun_per_world(tmp_path):
    """Each job is an option of a generated `study` group whose config sets its teacher, seed, camera and run
    dir; the multirun sweeps them on the launcher, cores shared out, and composes to each job's settings."""
    from omegaconf import OmegaConf

    teacher = tmp_path / "t" / "model_1.pt"
    jobs = [Job("racing_mw", row, 0, teacher, tmp_path / "hfov60.5_pitch0" / "racing_mw" / f"{row}_s0",
                variant="hfov60.5_pitch0", overrides=("sensor.camera.vfov_deg=47.2", "sensor.camera.mount_pitch_deg=0"))
            for row in ("state_nonpa", "teacher_pa")]
    cmd, root = sweep_command(jobs, 50, ["distill.rounds=1"], launcher="joblib")
    assert root == (tmp_path / "hfov60.5_pitch0" / "racing_mw").resolve()
    assert cmd[1:3] == ["-m", "experiment=racing_mw_student"]
    assert "+study=state_nonpa_s0,teacher_pa_s0" in cmd and f"hydra.sweep.dir={root}" in cmd
    assert f"hydra.searchpath=[file://{root / '.study'}]" in cmd
    assert cmd[-3:] == ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "distill.rounds=1"]
    text = (root / ".study" / "study" / "teacher_pa_s0.yaml").read_text()
    assert text.startswith("# @package _global_\n")
    cfg = OmegaConf.create(text)
    assert cfg.student.teacher == str(teacher) and cfg.seed == 0 and cfg.run_name == "racing_mw_student_pa_s0"
    assert cfg.sensor.camera.vfov_deg == 47.2 and cfg.sensor.camera.mount_pitch_deg == 0
    assert cfg.eval.runs_per_case == 50 and cfg.hydra.sweep.subdir == "teacher_pa_s0"
    # the names stay option names when the run dirs sit in different variants (dots and slashes replaced)
    cmd, root = sweep_command([jobs[0], Job("racing_mw", "teacher_pa", 1, teacher, tmp_path / "v2" / "x_s1")], 5, [])
    assert "+study=hfov60_5_pitch0__racing_mw__state_nonpa_s0,v2__x_s1" in cmd and root == tmp_path.resolve()
    assert not any(a.startswith("hydra/launcher=") for a in cmd)  # basic: one after the other
    with pytest.raises(ValueError, match="one sweep runs one world"):
        sweep_command([jobs[0], Job("columns", "teacher_pa", 0, teacher, tmp_path / "c")], 5, [])


@pytest.mark.slow
def test_seeds_study_end_to_end_at_toy_budgets(tmp_path):
    """`pafl-ablation --seeds 2 --worlds columns --profile smoke`: four toy students, the table, the wandb run;
    a second call finds every seed done and distils nothing."""
    from tests.trust.util import BIN, run

    out = tmp_path / "study"
    cmd = [str(BIN / "pafl-ablation"), "--seeds", "2", "--worlds", "columns", "--runs", "2", "--profile", "smoke",
           "--out", str(out)]
    run(cmd, cwd=Path(__file__).resolve().parents[2])
    data = json.loads((out / "comparison.json").read_text())
    assert {(r["policy"], tuple(r["seeds"])) for r in data["rows"]} == {
        (p, (0, 1)) for p in ("state_nonpa", "student_nonpa", "teacher_pa", "student_pa")}
    assert len(data["per_seed"]) == 4 * 4 * 2 and any((out / "wandb").iterdir())
    assert [r["policy"] for r in data["summary"]] == ["state_nonpa", "student_nonpa", "teacher_pa", "student_pa"]
    assert "pa_minus_nonpa" in data["summary"][-1] and "Every case pooled" in (out / "comparison.md").read_text()
    again = run(cmd, cwd=Path(__file__).resolve().parents[2])
    assert "4 students (4 already done)" in again.stdout and "experiment=columns_student_all" not in again.stdout


def test_world_summary_pools_cases_and_compares_the_students(tmp_path):
    from pafl.eval.stats import difference_interval

    def row(case, policy, rates, runs=50):
        return {"variant": "", "world": "office", "case": case, "policy": policy, "seeds": [0, 1],
                "success_per_seed": rates, "successes": sum(round(r * runs) for r in rates),
                "flights": runs * len(rates)}

    rows = [row(0, "student_nonpa", [0.8, 0.9]), row(1, "student_nonpa", [1.0, 0.9]),
            row(0, "student_pa", [1.0, 1.0]), row(1, "student_pa", [0.98, 1.0])]
    summary = world_summary(rows)
    nonpa, pa = summary
    assert (nonpa["policy"], nonpa["cases"], nonpa["successes"], nonpa["flights"]) == ("student_nonpa", 2, 180, 200)
    assert nonpa["success_per_seed"] == pytest.approx([0.9, 0.9])  # seed 0: (0.8 + 1.0) / 2; seed 1: (0.9 + 0.9) / 2
    assert pa["successes"] == 199 and "pa_minus_nonpa" not in nonpa
    assert pa["pa_minus_nonpa"] == pytest.approx(list(difference_interval(199, 200, 180, 200)))
    md = summary_markdown(summary)
    assert "| office | PA vision (student) | 2 |" in md and "+9.5 [" in md
    assert "PA better: reproduced at 200 flights" in md


def test_run_study_clears_an_unfinished_run_dir_before_running_it_again(tmp_path, monkeypatch):
    """A job stopped part-way leaves frames that a new run into the same dir refuses (FrameStore.create): the
    study removes such a dir and runs the job again; finished jobs are left alone."""
    from pafl.eval import table3

    done, stale = (Job("columns", "teacher_pa", s, Path("t.pt"), tmp_path / f"teacher_pa_s{s}") for s in (0, 1))
    for who in ("teacher", "student"):
        _write(done, who, 1.0, 2, 1.1, 0.0, 5.0)
    (stale.run_dir / "data").mkdir(parents=True)
    (stale.run_dir / "data" / "index.json").write_text("{}")
    calls = []

    def fake_run(cmd, **kwargs):
        calls.append(cmd)
        assert not stale.run_dir.exists()  # cleared before the sweep starts
        for who in ("teacher", "student"):
            _write(stale, who, 0.5, 2, 1.2, 0.0, 5.0)

    monkeypatch.setattr(table3.subprocess, "run", fake_run)
    rows, _ = table3.run_study([done, stale], 2, [], "test")
    assert len(calls) == 1 and "+study=teacher_pa_s1" in calls[0]
    kept = json.loads((done.run_dir / "eval" / "student" / "results.json").read_text())
    assert kept["cases"][0]["success_rate"] == 1.0
    assert [r["success_per_seed"] for r in rows] == [[1.0, 0.5], [1.0, 0.5]]  # teacher, student: seeds 0, 1


def _drawn_manifest(tmp_path):
    """A family's shipped teachers: one checkpoint per row."""
    out = {}
    for row in ("state_nonpa", "teacher_pa", "teacher_yaw", "state_nonpa_route", "teacher_route"):
        d = tmp_path / "assets" / row
        d.mkdir(parents=True)
        (d / "model_10.pt").write_bytes(b"")
        out[row] = d
    return {"rooms": out}


def test_a_drawn_familys_students_distil_by_their_recipe_and_its_cameras(tmp_path):
    """Table III on unseen layouts: every row's student distils with its recipe's settings (the world on the sweep's
    command line, the rest in the job) and once more per asked field of view."""
    from pafl.cli.ablation import camera_variants
    from pafl.compose import config_dir

    cameras = camera_variants([60.0, 90.0], config_dir())
    assert list(cameras) == ["", "hfov60", "hfov90"]
    assert cameras["hfov90"] == ("sensor.camera.vfov_deg=73.7398",)  # 2 atan(tan 45° · 48 / 64)
    jobs = plan_jobs(_drawn_manifest(tmp_path), ["rooms"], [0, 1, 2], tmp_path / "out",
                     ["teacher_pa", "state_nonpa"], cameras)
    assert len(jobs) == 2 * 3 * 3
    yaw = next(j for j in jobs if j.row == "state_nonpa" and j.variant == "hfov60" and j.seed == 2)
    assert yaw.run_dir == tmp_path / "out" / "rooms" / "hfov60" / "state_nonpa_s2"
    assert "world=drawn_rooms" in yaw.overrides and "sensor.camera.mount_pitch_deg=15.0" in yaw.overrides
    assert not any(o.startswith("student.teacher=") for o in yaw.overrides)  # the study's teacher is the shipped one
    # --hfov-rows: the hard-wired yaw row at the current camera only, beside the two rows at every camera
    some = plan_jobs(_drawn_manifest(tmp_path / "a"), ["rooms"], [0, 1, 2], tmp_path / "out",
                     ["teacher_pa", "state_nonpa", "teacher_yaw"], cameras, camera_rows=["teacher_pa", "state_nonpa"])
    assert len(some) == 2 * 3 * 3 + 3 and {j.variant for j in some if j.row == "teacher_yaw"} == {""}
    with pytest.raises(ValueError, match="--hfov-rows teacher_yaw: not among --rows"):
        plan_jobs(_drawn_manifest(tmp_path / "b"), ["rooms"], [0], tmp_path, ["teacher_pa"], cameras,
                  camera_rows=["teacher_yaw"])
    cmd, root = sweep_command([j for j in jobs if j.variant == ""], 1, [])
    assert "experiment=drawn_student" in cmd and "world=drawn_rooms" in cmd
    job_cfg = next((root / ".study" / "study").glob("state_nonpa_s0.yaml")).read_text()
    assert "world" not in job_cfg and "mount_pitch_deg: 15.0" in job_cfg and "runs_per_case" not in job_cfg


def test_bad_study_input_is_named_before_work(tmp_path):
    from pafl.cli.ablation import camera_variants
    from pafl.compose import config_dir

    with pytest.raises(ValueError, match=r"--hfov 180: a horizontal field of view lies in \(0, 180\) degrees"):
        camera_variants([60.0, 180.0], config_dir())
    with pytest.raises(ValueError, match="the rows teacher_yaw are a drawn family's"):
        plan_jobs({}, ["office"], [0], tmp_path, ["teacher_yaw"])
    with pytest.raises(ValueError, match="no shipped teacher_yaw_route teacher"):
        plan_jobs(_drawn_manifest(tmp_path), ["rooms"], [0], tmp_path, ["teacher_route", "teacher_yaw_route"])


def test_a_drawn_familys_pooled_case_aggregates_with_the_yaw_row(tmp_path):
    jobs = [Job("rooms", row, s, Path("t.pt"), tmp_path / f"{row}_s{s}") for row in ("teacher_pa", "teacher_yaw")
            for s in (0, 1, 2)]
    for job in jobs:
        for who, rate in (("teacher", 0.95), ("student", 0.9 if job.row == "teacher_pa" else 0.5)):
            d = job.run_dir / "eval" / who
            d.mkdir(parents=True, exist_ok=True)
            (d / "results.json").write_text(json.dumps({"split": "test", "cases": [{
                "case": "test", "success_rate": rate, "runs": 1, "flights": 200, "time_mean_s": 2.0, "time_std_s": 0.1,
                "yaw_error_deg_median": 10.0, "pmm_bound_s": None}]}))
    rows, _ = aggregate(jobs)
    assert [r["policy"] for r in rows] == ["teacher_pa", "student_pa", "teacher_yaw", "student_yaw"]
    assert {r["case"] for r in rows} == {"test"}
    summary = world_summary(rows)
    pa = next(r for r in summary if r["policy"] == "student_pa")
    assert pa["pa_minus_yaw"][0] == pytest.approx(0.4)
    assert "learnt PA vs hard-wired yaw student, +40.0 [" in summary_markdown(summary)


def test_a_drawn_study_ships_its_evaluations_and_plots_against_the_field_of_view(tmp_path):
    import yaml

    from pafl.eval import camera_study
    from pafl.eval.table3 import camera_of, export_study

    jobs = [Job("rooms", row, 0, Path("t.pt"), tmp_path / "out" / "rooms" / f"{row}_s0")
            for row in ("teacher_pa", "state_nonpa")]
    narrow = Job("rooms", "teacher_pa", 0, Path("t.pt"), tmp_path / "out" / "rooms" / "hfov60" / "teacher_pa_s0",
                 variant="hfov60")
    for job in [*jobs, narrow]:
        for who in ("teacher", "student"):
            d = job.run_dir / "eval" / who
            d.mkdir(parents=True)
            (d / "results.json").write_text(json.dumps({"cases": [{
                "case": "test", "success_rate": 0.5, "runs": 1, "flights": 256, "time_mean_s": 2.0,
                "time_std_s": 0.1, "yaw_error_deg_median": 10.0, "pmm_bound_s": None}]}))
        (job.run_dir / "config.yaml").write_text(yaml.safe_dump(
            {"sensor": {"name": "depth", "camera": {"vfov_deg": 70.0, "mount_pitch_deg": 15.0}}}))
    assert camera_of(jobs[0]) == (86.1, 15.0)  # 2 atan(tan 35° · 64 / 48) = 86.06°
    rows, _ = aggregate(jobs)
    srows = camera_study.study_rows(rows, {"": camera_of(jobs[0])})
    assert {r["policy"] for r in srows} == {"teacher_pa", "student_pa", "state_nonpa", "student_nonpa"}
    png = camera_study.plot(srows, tmp_path / "out" / "comparison.png", "rooms")
    (tmp_path / "out" / "comparison.json").write_text("{}")
    written = export_study(jobs, tmp_path / "out", tmp_path / "ship")
    assert png.is_file() and (tmp_path / "ship" / "rooms" / "comparison.png").is_file()
    assert (tmp_path / "ship" / "rooms" / "teacher_pa_s0" / "eval_student.json") in written
    # a camera variant's job of the same row and seed ships beside it, not over it
    (narrow.run_dir / "eval" / "student" / "results.json").write_text(json.dumps({"cases": [{
        "case": "test", "success_rate": 0.25, "runs": 1, "flights": 256, "time_mean_s": 2.0, "time_std_s": 0.1,
        "yaw_error_deg_median": 10.0, "pmm_bound_s": None}]}))
    assert "| rooms (hfov60) | test | PA vision (student) |" in markdown(aggregate([*jobs, narrow])[0])
    export_study([*jobs, narrow], tmp_path / "out", tmp_path / "ship")
    assert json.loads((tmp_path / "ship" / "rooms" / "hfov60" / "teacher_pa_s0" / "eval_student.json").read_text()
                      )["cases"][0]["success_rate"] == 0.25
    assert json.loads((tmp_path / "ship" / "rooms" / "teacher_pa_s0" / "eval_student.json").read_text()
                      )["cases"][0]["success_rate"] == 0.5
    shipped = [Job("rooms", j.row, 0, Path("t.pt"), tmp_path / "ship" / "rooms" / j.run_dir.name) for j in jobs]
    assert aggregate(shipped)[0] == rows  # the shipped folder aggregates to the same table


def test_the_route_rows_distil_by_their_recipes_and_are_compared_among_themselves(tmp_path):
    """The route students (told the floor plan's route, from teachers on walls-only paths) take their recipes'
    route settings, and world_summary sets the PA route student against the k_pa = 0 route student, never against
    a student of today's inputs."""
    jobs = plan_jobs(_drawn_manifest(tmp_path / "m"), ["rooms"], [0, 1, 2], tmp_path / "out",
                     ["teacher_pa", "state_nonpa", "teacher_route", "state_nonpa_route"])
    route = next(j for j in jobs if j.row == "state_nonpa_route" and j.seed == 1)
    assert route.run_dir == tmp_path / "out" / "rooms" / "state_nonpa_route_s1"
    assert "world.route_around=structure" in route.overrides and route.teacher.name == "model_10.pt"
    assert any(o.startswith("student.inputs=") and "route" in o for o in route.overrides)
    today = next(j for j in jobs if j.row == "teacher_pa")
    assert not any("route" in o for o in today.overrides)
    rates = {"teacher_pa": 0.6, "state_nonpa": 0.6, "teacher_route": 0.9, "state_nonpa_route": 0.7}
    for job in jobs:
        for who, rate in (("teacher", 0.95), ("student", rates[job.row])):
            d = job.run_dir / "eval" / who
            d.mkdir(parents=True, exist_ok=True)
            (d / "results.json").write_text(json.dumps({"split": "test", "cases": [{
                "case": "test", "success_rate": rate, "runs": 1, "flights": 200, "time_mean_s": 2.0, "time_std_s": 0.1,
                "yaw_error_deg_median": 10.0, "pmm_bound_s": None}]}))
    summary = world_summary(aggregate(jobs)[0])
    by = {r["policy"]: r for r in summary}
    assert by["student_pa"]["pa_minus_nonpa"][0] == pytest.approx(0.0)
    assert by["student_route"]["pa_minus_nonpa"][0] == pytest.approx(0.2)  # 540/600 - 420/600
    assert "pa_minus_nonpa" not in by["student_nonpa_route"]
    md = summary_markdown(summary)
    assert "rooms: PA student told the route 90.0 % vs non-PA, +20.0 [" in md
    assert "| rooms | PA vision, route (student) | 1 |" in md
