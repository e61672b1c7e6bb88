"""The whole vision pipeline at toy budgets: `pafl-vision experiment=vision_smoke` (teacher checkpoint ->
frames -> autoencoder -> DAgger student -> teacher vs student table), then pafl-eval and pafl-latency on
the student; the other distillers through the same pipeline in-process."""

from __future__ import annotations

import copy
import json

import pytest
import torch
import yaml

from tests.helpers import CONFIGS
from tests.trust.util import BIN, call
from tests.vision.conftest import vision_cfg

# one pytest-xdist worker runs this module (make test: --dist loadgroup), so its module fixtures run once
pytestmark = pytest.mark.xdist_group("vision_smoke_run")


@pytest.fixture(scope="module")
def smoke_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("vision") / "run"
    p = call([str(BIN / "pafl-vision"), "experiment=vision_smoke", f"hydra.run.dir={d}"], cwd=d.parent)
    return d, p.stdout


def test_pipeline_writes_every_stage(smoke_run):
    d, stdout = smoke_run
    res = json.loads((d / "results.json").read_text())
    assert res["records"] == 8 * 30 + 8 * 10  # round 0 + one DAgger round
    hist = res["distill"]["history"]
    assert [h["round"] for h in hist] == [0, 1, 1] and res["distill"]["name"] == "dagger"
    assert hist[1]["beta"] == 0.5 and hist[2]["kept_round"] in (0, 1)  # the best round on validation flights
    assert all(0.0 <= h["validation_success"] <= 1.0 for h in hist)
    assert 0.0 <= res["autoencoder"]["val_mse"] and res["autoencoder"]["val_frames"] == 24
    assert [r["label"] for r in res["eval"]] == ["teacher", "student"] and res["eval"][0]["runs"] == 2
    assert res["eval"][0]["success_rate"] == 1.0  # the shipped teacher
    assert (d / "autoencoder" / "reconstructions.png").is_file() and (d / "student" / "model_1.pt").is_file()
    assert (d / "data" / "index.json").is_file() and (d / "student" / "config.yaml").is_file()
    table = (d / "table.md").read_text()
    assert "| columns | 0 | teacher |" in table and "| columns | 0 | student |" in table
    assert "pafl-vision: columns case 0: student success" in stdout and "records x" in stdout


def test_pafl_eval_flies_the_student(smoke_run, tmp_path):
    d, _ = smoke_run
    out = tmp_path / "eval"
    call([str(BIN / "pafl-eval"), str(d / "student"), "eval.runs_per_case=2", "--out", str(out), "--no-wandb"],
         cwd=tmp_path)
    rows = json.loads((out / "results.json").read_text())["cases"]
    assert [r["label"] for r in rows] == ["student"] and rows[0]["runs"] == 2


def test_depth_strip_shows_the_frames_the_student_acted_on(smoke_run, tmp_path):
    from pafl.cli.common import load_run_config
    from pafl.eval.flights import evaluation_env, fly_case
    from pafl.experiment import build_world
    from pafl.vision.pipeline import resolve_path
    from pafl.vision.strip import _Recording, depth_strip
    from pafl.vision.student import student_policy_loader

    d, _ = smoke_run
    cfg, ckpt = load_run_config(d / "student"), next((d / "student").glob("model_*.pt"))
    png = depth_strip(cfg, ckpt, tmp_path / "strip", case=0, frames=4)
    assert png.name == "columns_case0_depth_strip.png" and png.stat().st_size > 10_000
    env = evaluation_env(cfg, 0, 1, world=build_world(cfg, "cpu"))
    rec = _Recording(student_policy_loader(cfg, ckpt, env))
    flight = fly_case(env, rec)[0]
    # one frame and one action per control step of the flight, the frames in metres within the camera's range
    assert len(rec.frames) == len(rec.actions) == round(flight.time_s / env.dt)
    assert all(0.0 <= float(f.min()) and float(f.max()) <= env.sensor.cam.max_range for f in rec.frames)
    with pytest.raises(ValueError, match="--depth-strip: .* is not a vision student"):
        from pafl.cli.evaluate import _depth_strips
        _depth_strips(cfg, resolve_path(cfg["student"]["teacher"]), tmp_path, [0])


def test_pafl_latency_on_the_run(smoke_run, tmp_path):
    d, _ = smoke_run
    p = call([str(BIN / "pafl-latency"), str(d), "--calls", "20", "--warmup", "5", "--out", str(tmp_path)],
             cwd=tmp_path)
    lines = [json.loads(x) for x in p.stdout.splitlines() if x.startswith("{")]
    assert {r["backend"] for r in lines} >= {"eager", "torchscript"} and lines[0]["input"].startswith("stored frame")
    assert "| Method | Components |" in p.stdout


@pytest.mark.parametrize("distill,student", [("bc", "mlp"), ("rsl_distillation", "mlp"), ("rsl_distillation", "gru")])
def test_other_distillers_run_in_the_pipeline(distill, student, tmp_path):
    from pafl.vision.pipeline import run_pipeline

    tiny = {"bc": {"epochs": 2},
            "rsl_distillation": {"iterations": 2, "num_steps_per_env": 8, "gradient_length": 4, "bc_epochs": 1}}
    cfg = vision_cfg("eval.runs_per_case=1", f"student={student}")
    cfg["distill"] = {**yaml.safe_load((CONFIGS / "distill" / f"{distill}.yaml").read_text()), **tiny[distill]}
    res = run_pipeline(cfg, tmp_path / "run", progress=False)
    assert res["distill"]["name"] == distill and [r["label"] for r in res["eval"]] == ["teacher", "student"]
    if distill == "rsl_distillation":
        assert list((tmp_path / "run" / "rsl_distillation").glob("model_*.pt"))


def test_bad_vision_config_fails_before_running(tmp_path):
    from pafl.registry import RegistryError
    from pafl.vision.pipeline import run_pipeline

    with pytest.raises(RegistryError, match="hiden_dims"):
        run_pipeline({**vision_cfg(), "student": {**vision_cfg()["student"], "hiden_dims": [8]}}, tmp_path / "a")
    with pytest.raises(FileNotFoundError, match="nowhere"):
        run_pipeline({**vision_cfg(), "student": {**vision_cfg()["student"], "teacher": "nowhere.pt"}}, tmp_path / "b")
    with pytest.raises(ValueError, match="sensor=depth"):
        run_pipeline(vision_cfg("sensor=none") | {"sensor": {"name": "none"}}, tmp_path / "c")
    assert not (tmp_path / "a").exists()


def _with(section: str, **values) -> dict:
    cfg = vision_cfg()
    cfg[section] = {**cfg[section], **values}
    return cfg


def test_teacher_of_another_world_fails_before_running(tmp_path):
    from pafl.vision.pipeline import run_pipeline

    # a Racing MW teacher, a Columns student
    cfg = _with("student", teacher="assets/table1/racing_mw/teacher_pa/model_600.pt")
    with pytest.raises(ValueError, match=r"student.teacher: .*model_600.pt was trained with other \['world'.*"
                                         r"its world: 'racing_mw'; this experiment's: 'columns'"):
        run_pipeline(cfg, tmp_path / "w")
    assert not (tmp_path / "w").exists()


def test_teacher_of_another_observation_frame_fails_before_running(tmp_path):
    from pafl.vision.pipeline import run_pipeline

    # the multi-case Columns teacher observes in the case_rel frame; the smoke experiment's env in the world frame
    cfg = _with("student", teacher="assets/table1/columns/teacher_pa/model_175.pt")
    cfg["env"]["obs_frame"] = "world"
    with pytest.raises(ValueError, match=r"env.obs_frame: the teacher .*model_175.pt observes in the 'case_rel' "
                                         r"frame, this experiment's env in 'world'; set env.obs_frame=case_rel"):
        run_pipeline(cfg, tmp_path / "f")
    assert not (tmp_path / "f").exists()


def test_the_teacher_is_flown_on_its_own_guiding_paths(tmp_path):
    """A state teacher follows the paths it trained on: the run's path section (path.per_case included) replaces
    the experiment's, so its labels and its row come from its own paths."""
    from pafl.vision.pipeline import teacher_config

    run = yaml.safe_load((CONFIGS.parent / "assets" / "table1" / "columns" / "teacher_pa" / "config.yaml").read_text())
    run["path"] = {**run["path"], "per_case": {2: {"samples": 1200}}}
    (tmp_path / "config.yaml").write_text(yaml.safe_dump(run))
    cfg = vision_cfg()
    cfg["env"]["obs_frame"] = run["env"]["obs_frame"]
    assert cfg["path"].get("per_case") is None
    out = teacher_config(cfg, tmp_path / "model_1.pt")
    assert out["path"] == run["path"] and cfg["path"].get("per_case") is None  # the caller's config untouched


@pytest.mark.parametrize("fov", [0.0, 180.0, -10.0, 200.0])
def test_camera_field_of_view_outside_0_180_fails_before_running(fov, tmp_path):
    from pafl.vision.pipeline import run_pipeline

    cfg = vision_cfg()
    cfg["sensor"]["camera"] = {**cfg["sensor"]["camera"], "vfov_deg": fov}
    with pytest.raises(ValueError, match=r"sensor.camera.vfov_deg must lie in \(0, 180\)"):
        run_pipeline(cfg, tmp_path / "f")
    assert not (tmp_path / "f").exists()


def test_recurrent_student_config_errors_fail_before_running(tmp_path):
    from pafl.registry import RegistryError
    from pafl.vision.pipeline import run_pipeline

    gru = yaml.safe_load((CONFIGS / "student" / "gru.yaml").read_text())
    gru["teacher"] = vision_cfg()["student"]["teacher"]
    cfg = vision_cfg() | {"student": {**gru, "rnn_hiden_dim": 8}}
    with pytest.raises(RegistryError, match="rnn_hiden_dim"):
        run_pipeline(cfg, tmp_path / "a")
    assert not (tmp_path / "a").exists()


def test_gru_student_through_the_pipeline(tmp_path):
    """``student=gru``: DAgger distils it (truncated BPTT), the pipeline evaluates it, its checkpoint says gru."""
    from pafl.vision.pipeline import run_pipeline
    from pafl.vision.student import load_student

    cfg = vision_cfg("student=gru", "eval.runs_per_case=1", "student.rnn_hidden_dim=8", "student.train_window=8",
                     "student.hidden_dims=[16]")
    res = run_pipeline(cfg, tmp_path / "run", progress=False)
    student, meta = load_student(res["student_checkpoint"])
    assert student.is_recurrent and meta["params"]["rnn_hidden_dim"] == 8
    assert [r["label"] for r in res["eval"]] == ["teacher", "student"]
    report = json.loads((tmp_path / "run" / "distill" / "validation.json").read_text())
    assert [r["round"] for r in report["rounds"]] == [0, 1] and report["rounds"][1]["heldout_mse"] > 0


def test_from_run_trains_another_student_on_the_same_frames(smoke_run, tmp_path):
    """``student.from_run``: the GRU student by BC on every record of the smoke run (its DAgger rounds included)."""
    from pafl.vision.pipeline import run_pipeline

    d, _ = smoke_run
    cfg = vision_cfg("student=gru", "eval.runs_per_case=1", "student.rnn_hidden_dim=8", f"+student.from_run={d}")
    cfg["distill"] = {**yaml.safe_load((CONFIGS / "distill" / "bc.yaml").read_text()), "epochs": 1}
    cfg["sensor"] = yaml.safe_load((d / "config.yaml").read_text())["sensor"]  # the smoke run's camera
    res = run_pipeline(cfg, tmp_path / "run", progress=False)
    assert res["records"] == 8 * 30 + 8 * 10 and res["distill"]["name"] == "bc"  # the smoke run's records, no new ones
    assert (tmp_path / "run" / "autoencoder" / "encoder.pt").is_file()
    bad = copy.deepcopy(cfg)
    bad["sensor"]["camera"] = {**bad["sensor"]["camera"], "mount_pitch_deg": 10.0}
    with pytest.raises(ValueError, match=r"student.from_run: .* other \['sensor'\]"):
        run_pipeline(bad, tmp_path / "bad")
    assert not (tmp_path / "bad").exists()


def test_init_checkpoint_starts_from_a_saved_student(smoke_run, tmp_path):
    from pafl.vision.pipeline import run_pipeline
    from pafl.vision.student import load_student

    d, _ = smoke_run
    saved = d / "student" / "model_1.pt"
    cfg = vision_cfg("eval.runs_per_case=1", f"student.from_run={d}", f"student.init_checkpoint={saved}")
    cfg["sensor"] = yaml.safe_load((d / "config.yaml").read_text())["sensor"]
    cfg["distill"] = {**yaml.safe_load((CONFIGS / "distill" / "bc.yaml").read_text()), "epochs": 1, "lr": 0.0}
    res = run_pipeline(cfg, tmp_path / "run", progress=False)
    again, before = load_student(res["student_checkpoint"])[0], load_student(saved)[0]
    for k, v in before.state_dict().items():  # lr 0: the saved student's weights, unchanged
        assert torch.equal(v, again.state_dict()[k]), k
    gru = copy.deepcopy(cfg)
    gru["student"] = yaml.safe_load((CONFIGS / "student" / "gru.yaml").read_text())
    gru["student"] |= {"teacher": cfg["student"]["teacher"], "init_checkpoint": str(saved)}
    with pytest.raises(ValueError, match="student.init_checkpoint: .* is a 'mlp' student, not 'gru'"):
        run_pipeline(gru, tmp_path / "bad")
    assert not (tmp_path / "bad").exists()
