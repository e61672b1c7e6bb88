"""CLI smoke tests at tiny budgets: train, resume, repeat from a resolved config, evaluate, list,
bench, and the bad-input messages that must stop a run before training starts. The console scripts' functions run
in-process (``call``); wandb's offline run, and one refusal, as processes (``run``; tests/trust/util.py)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.trust.util import BIN, call, console_script, run, visible_lines

TINY = ["logger=none", "num_envs=16", "algo.num_steps_per_env=8", "train.max_iterations=2", "algo.save_interval=1",
        "train.validate_runs=2"]


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("train") / "run"
    call([str(BIN / "pafl-train"), "experiment=columns_teacher", *TINY, f"hydra.run.dir={d}"], cwd=d.parent)
    return d


def test_train_writes_resolved_config_and_checkpoints(tiny_run):
    assert (tiny_run / "config.yaml").is_file()
    assert sorted(p.name for p in tiny_run.glob("model_*.pt")) == ["model_0.pt", "model_1.pt"]  # iterations 0, 1


def test_resume_continues_from_checkpoint(tiny_run, tmp_path):
    d = tmp_path / "resumed"
    call([str(BIN / "pafl-train"), "experiment=columns_teacher", *TINY, f"train.resume={tiny_run}",
         f"hydra.run.dir={d}"], cwd=tmp_path)
    assert sorted(p.name for p in d.glob("model_*.pt")) == ["model_1.pt", "model_2.pt"]  # goes on from iteration 1


def test_run_repeats_from_its_resolved_config(tiny_run, tmp_path):
    d = tmp_path / "again"
    call([str(BIN / "pafl-train"), "--config-path", str(tiny_run), "--config-name", "config",
         "train.max_iterations=1", f"hydra.run.dir={d}"], cwd=tmp_path)
    assert (d / "model_0.pt").is_file()


def test_eval_writes_results_table_and_plots(tiny_run, tmp_path):
    out = tmp_path / "eval"
    p = call([str(BIN / "pafl-eval"), str(tiny_run), "eval.runs_per_case=3", "eval.cases=[0]", "--out", str(out)],
            cwd=tmp_path)
    res = json.loads((out / "results.json").read_text())["cases"]
    assert [r["case"] for r in res] == [0] and res[0]["runs"] == 3
    assert res[0]["pmm_bound_s"] == pytest.approx(0.927, abs=0.01)
    assert "| columns | 0 |" in (out / "table.md").read_text() and "| columns | 0 |" in p.stdout
    assert len(list(out.glob("*.png"))) == 2


def test_checkpoint_selection_on_validation_starts(tiny_run, tmp_path):
    """pafl-eval --select-from flies each candidate on validation starts, writes selection.json with every score,
    keeps the best by (success, -mean time, iteration), and a run dir then means that checkpoint."""
    import shutil

    from pafl.training import run_checkpoint

    d = tmp_path / "run"
    shutil.copytree(tiny_run, d)
    out = tmp_path / "eval"
    p = call([str(BIN / "pafl-eval"), str(d), "--select-from", "0", "eval.runs_per_case=2", "eval.cases=[0]",
             "eval.plots=false", "--out", str(out), "--no-wandb"], cwd=tmp_path)
    sel = json.loads((d / "selection.json").read_text())
    assert [c["checkpoint"] for c in sel["candidates"]] == ["model_0.pt", "model_1.pt"]
    assert sel["validation_seed"] == 5000 and sel["runs_per_case"] == 2 and sel["cases"] == [0]
    best = max(sel["candidates"], key=lambda c: (c["success_rate"], -(c["time_mean_s"] or float("inf")),
                                                 c["iteration"]))
    assert sel["checkpoint"] == best["checkpoint"] and f"selected {best['checkpoint']}" in p.stdout
    assert run_checkpoint(d) == d / best["checkpoint"]
    assert json.loads((out / "results.json").read_text())["checkpoint"] == str(d / best["checkpoint"])
    # past every saved iteration, the newest is the only candidate
    call([str(BIN / "pafl-eval"), str(d), "--select-from", "99", "eval.runs_per_case=1", "eval.cases=[0]",
         "eval.plots=false", "--out", str(out), "--no-wandb"], cwd=tmp_path)
    assert [c["checkpoint"] for c in json.loads((d / "selection.json").read_text())["candidates"]] == ["model_1.pt"]


def test_wandb_logger_runs_offline(tmp_path):
    d = tmp_path / "wb"
    run([str(BIN / "pafl-train"), "experiment=columns_teacher", *TINY[1:], "logger=wandb", "train.max_iterations=1",
         "train.evaluate=true", "eval.runs_per_case=2", "eval.cases=[0]", f"hydra.run.dir={d}"], cwd=tmp_path)
    run_id = json.loads((d / "wandb_run.json").read_text())["id"]
    (train_run,) = (d / "wandb").glob(f"offline-run-*-{run_id}")  # the training run, once
    (eval_run,) = [r for r in (d / "wandb").glob("offline-run-*") if r != train_run]  # its own id: no collision
    train_log = next(train_run.glob("run-*.wandb")).read_bytes()  # protobuf records: look for the values
    assert all(k in train_log for k in (b'"reward"', b'"curriculum"', b'"quad"', b'"seed"', b'"world"'))
    eval_log = next(eval_run.glob("run-*.wandb")).read_bytes()
    assert run_id.encode() in eval_log and b"train_run_id" in eval_log  # grouped with the training run
    assert b"eval/success_rate/columns_case0" in eval_log and b"eval/pmm_bound_s/columns_case0" in eval_log
    media = [p.relative_to(eval_run).as_posix() for p in eval_run.rglob("media/*/eval/*")]
    assert any("/table/" in m and m.endswith(".table.json") for m in media), media
    assert sum("/images/" in m and m.endswith(".png") for m in media) == 2, media
    assert sum("/videos/" in m and m.endswith(".gif") for m in media) == 1, media  # one flight per case


def test_plugin_experiment_trains(tmp_path):
    d = tmp_path / "plugin"
    call([str(BIN / "pafl-train"), "experiment=plugin_demo", *TINY, "train.max_iterations=1", f"hydra.run.dir={d}"],
        cwd=tmp_path)
    assert (d / "model_0.pt").is_file()


def test_plugin_config_groups_reach_pafl_train(tmp_path):
    """hydra.main's search path holds the example plugin's configs (reward=altitude_hold, experiment=altitude_hold)."""
    out = call([str(BIN / "pafl-train"), "experiment=altitude_hold", "--cfg", "job"], cwd=tmp_path).stdout
    assert "run_name: altitude_hold" in out and "func: altitude_error" in out and "tilt:" in out
    p = call([str(BIN / "pafl-train"), "reward=no_such_option", "--cfg", "job"], cwd=tmp_path, check=False)
    assert p.returncode != 0 and "altitude_hold" in p.stderr  # Hydra lists the plugin's option among the choices


def test_list_prints_every_registry_with_params(tmp_path):
    out = call([str(BIN / "pafl-list")], cwd=tmp_path).stdout
    for kind in ("dynamics:", "reward term:", "curriculum:", "encoder:", "distiller:", "world:"):
        assert kind in out
    assert "analytic(quad, num_envs, dt=0.02, substeps=4" in out
    assert "yaw_rate(deadband=0.0)" in out  # the example plugin, through its entry point


def test_bench_prints_json_lines(tmp_path):
    out = call([str(BIN / "pafl-bench"), "--num-envs", "64", "--steps", "2", "--repeats", "1"], cwd=tmp_path).stdout
    rows = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    metrics = {r["metric"] for r in rows}
    assert {"env_steps_per_s", "dynamics_steps_per_s"} <= metrics
    assert all({"metric", "value", "unit"} <= set(r) and r["value"] > 0 for r in rows)


def _bad_files(tmp_path: Path) -> dict[str, Path]:
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nbounds: {min: [0,0,0], max: [1,1,1]}\nobstacles:\n  cylinders:\n    - [1, 2, 3]\n"
                   "cases: [{start: [0.5,0.5,0.5], goal: [0.6,0.6,0.6]}]\n")
    walled = tmp_path / "walled.yaml"  # the goal sits in a closed box of walls
    walls = [{"name": f"w{i}", "center": c, "size": s, "yaw_deg": 0.0} for i, (c, s) in enumerate([
        ([5, 4, 1.5], [2.4, 0.2, 3]), ([5, 6, 1.5], [2.4, 0.2, 3]), ([4, 5, 1.5], [0.2, 2.4, 3]),
        ([6, 5, 1.5], [0.2, 2.4, 3]), ([5, 5, 0.05], [2.4, 2.4, 0.1]), ([5, 5, 2.95], [2.4, 2.4, 0.1])])]
    walled.write_text(json.dumps({"name": "walled", "bounds": {"min": [0, 0, 0], "max": [10, 10, 3]},
                                  "obstacles": {"boxes": walls},
                                  "cases": [{"start": [1, 1, 1.5], "goal": [5, 5, 1.5]}]}))
    return {"bad": bad, "walled": walled, "missing": tmp_path / "nope.pt"}


@pytest.mark.parametrize("override, message", [
    ("world.file={bad}", "obstacles.cylinders[0]"),
    ("world.file=nosuch", "no shipped map 'nosuch'"),
    ("dynamics.name=analytik", "unknown dynamics 'analytik'; registered: analytic"),
    ("+dynamics.substepz=3", "has no parameter(s) ['substepz']"),
    ("+reward.terms.progress.params.dmaxx=1", "reward term 'progress' has no parameter(s) ['dmaxx']"),
    ("train.resume={missing}", "does not exist"),
    ("world.file={walled}", "no collision-free path"),
    ("+train.max_iteration=3", "train: unknown key(s) ['max_iteration']"),
    ("num_envs=0", "num_envs=0: an integer >= 1"),
    ("num_envs=-5", "num_envs=-5: an integer >= 1"),
    ("num_envs=abc", "num_envs='abc': an integer >= 1"),
    ("reward.terms.progress.weight=abc", "reward.terms.progress.weight='abc': a finite number"),
    ("train.max_iterations=-3", "train.max_iterations=-3: an integer >= 1"),
    ("eval.runs_per_case=0", "eval.runs_per_case=0: an integer >= 1"),
    ("algo.save_interval=0", "algo.save_interval=0: an integer >= 1"),
    ("algo.algorithm.num_mini_batches=1000", "more mini-batches than the 128 samples"),
])
def test_bad_input_stops_before_training(tmp_path, override, message):
    """In-process: the same train() the CLI calls raises one clear message and writes no checkpoint."""
    from pafl.cli.common import compose
    from pafl.training import train

    cfg = compose([*TINY, override.format(**_bad_files(tmp_path))])
    with pytest.raises((KeyError, ValueError, FileNotFoundError, RuntimeError)) as e:
        train(cfg, tmp_path / "run")
    assert message in str(e.value)
    assert not list((tmp_path / "run").glob("model_*.pt"))  # nothing trained


def test_bad_input_on_the_command_line_exits_2_with_the_message(tmp_path):
    o = "world.file={walled}".format(**_bad_files(tmp_path))
    p = run([str(BIN / "pafl-train"), *TINY, o, f"hydra.run.dir={tmp_path / 'run'}"], cwd=tmp_path, check=False)
    lines = visible_lines(p.stderr)  # a real process: nothing else (a warning at import) on its stderr either
    assert p.returncode == 2 and len(lines) == 1, p.stderr[-2000:]
    assert lines[0].startswith("pafl-train: error:") and "no collision-free path" in lines[0]


def test_every_console_script_is_installed_and_loads():
    """The tests call the console scripts' functions in-process: each script of pyproject.toml is installed
    beside this interpreter and names a function that imports."""
    import tomllib

    scripts = tomllib.loads((Path(__file__).resolve().parents[1] / "pyproject.toml").read_text())["project"]["scripts"]
    assert len(scripts) >= 11
    for name, target in scripts.items():
        assert (BIN / name).is_file(), name
        f = console_script(name)
        assert callable(f) and f"{f.__module__}:{f.__name__}" == target, name


def test_eval_missing_checkpoint_is_a_clear_error(tmp_path):
    p = call([str(BIN / "pafl-eval"), str(tmp_path / "nothing_here")], cwd=tmp_path, check=False)
    assert p.returncode == 2 and "does not exist" in p.stderr


def test_ablation_smoke_fills_the_four_rows_of_table_iii(tmp_path):
    """`pafl-ablation --profile smoke`: both teachers trained and evaluated, a student distilled from each, and
    the comparison in the paper's order with each row's paper figure (toy budgets: the figures are not)."""
    p = call([str(BIN / "pafl-ablation"), "--profile", "smoke"], cwd=tmp_path)
    sweep = next((tmp_path / "runs" / "ablation").glob("smoke_*"))
    rows = json.loads((sweep / "comparison.json").read_text())
    assert [(r["job"], r["policy"]) for r in rows] == [("racing_mw_nopa", "teacher"), ("racing_mw_nopa", "student"),
                                                       ("racing_mw_teacher", "teacher"),
                                                       ("racing_mw_teacher", "student")]
    assert [r["paper_policy"] for r in rows] == ["state_nonpa", "student_nonpa", "teacher_pa", "student_pa"]
    assert [r["paper_success_pct"] for r in rows] == ["100", "70", "100", "100"]
    assert all(r["yaw_error_deg_median"] is not None for r in rows) and "| Yaw error [°] |" in \
        (sweep / "comparison.md").read_text()
    table = (sweep / "comparison.md").read_text()
    assert "| non-PA vision (student) |" in table and table in p.stdout
    # the students were distilled from the sweep's own teachers
    for job in ("racing_mw_nopa", "racing_mw_teacher"):
        res = json.loads((sweep / f"{job}_student" / "results.json").read_text())
        assert Path(res["teacher_checkpoint"]).parent == (sweep / job).resolve()
    # --reuse takes those teachers without training again
    p = call([str(BIN / "pafl-ablation"), "--profile", "smoke", "--reuse", str(sweep), "--teachers-only"],
             cwd=tmp_path)
    assert "pafl-train" not in p.stdout and "PA state (teacher)" in p.stdout


def test_table1_from_a_manifest(tiny_run, tmp_path):
    """pafl-table1 flies every case of the manifest's world and writes both files with every row key."""
    manifest = tmp_path / "assets" / "table1.yaml"
    manifest.parent.mkdir()
    manifest.write_text(f"columns:\n  teacher_pa: {tiny_run}\n")
    out = tmp_path / "t1"
    call([str(BIN / "pafl-table1"), "--manifest", str(manifest), "--out", str(out), "--runs", "2",
         "--no-classical"], cwd=tmp_path)
    rows = json.loads((out / "table1.json").read_text())
    assert [(r["world"], r["case"], r["policy"]) for r in rows] == [("columns", c, "teacher_pa") for c in range(4)]
    for key in ("world", "case", "policy", "success_rate", "time_mean_s", "time_std_s", "pmm_bound_s",
                "paper_success_pct", "paper_time_s"):
        assert all(key in r for r in rows), key
    assert rows[0]["paper_success_pct"] == 100.0 and rows[0]["paper_time_s"] == 1.16  # the paper's Columns case 0
    md = (out / "table1.md").read_text()
    assert md.count("| Columns |") == 4 and "teacher_pa" in md
    bad = call([str(BIN / "pafl-table1"), "--manifest", str(manifest), "--worlds", "mars"], cwd=tmp_path,
               check=False)
    assert bad.returncode != 0 and "--worlds" in bad.stderr and "mars" in bad.stderr
