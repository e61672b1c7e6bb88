"""What assets/ ships: every directory named by a manifest, every checksum a manifest gives verified, the Table I
manifest generated from them; every shipped run dir still passes the checks pafl-eval makes before flying it (a
change of a config rule or default must not lock out the checkpoints shipped under older settings)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml

from pafl.assets import ManifestError, load_manifest, manifests, table1_text, unnamed_dirs, verify
from pafl.cli.common import load_run_config
from pafl.experiment import eval_settings, train_settings
from pafl.validation import check_values

ROOT = Path(__file__).resolve().parents[1]
ASSETS = ROOT / "assets"
MANIFESTS = manifests(ASSETS)
POLICY_DIRS = [m.parent for m in MANIFESTS if load_manifest(m)["kind"] != "study"]


def test_the_tree_ships_the_table1_rows_the_demo_and_the_studies():  # Table III, on unseen layouts, route, camera
    kinds = [load_manifest(m)["kind"] for m in MANIFESTS]
    assert kinds.count("table1") == 16 and kinds.count("demo") == 2 and kinds.count("study") == 4


@pytest.mark.parametrize("manifest", MANIFESTS, ids=lambda p: str(p.parent.relative_to(ASSETS)))
def test_every_checksum_a_manifest_gives_matches(manifest):
    verify(manifest)


def test_every_directory_in_assets_is_named_by_a_manifest():
    assert unnamed_dirs(ASSETS) == []
    loose = [f for f in ASSETS.iterdir() if f.is_file() and f.suffix != ".yaml"]
    assert loose == [], "assets/ holds directories with manifests and lists of them (table1.yaml) only"


def test_the_table1_manifest_is_generated_from_the_policies_manifests():
    assert (ASSETS / "table1.yaml").read_text() == table1_text(ASSETS), "run make manifests"


def test_a_checksum_that_does_not_match_names_the_file_and_key(tmp_path):
    from pafl.eval.table1 import load_manifest as load_table1

    run = tmp_path / "assets" / "table1" / "racing" / "teacher_pa"
    shutil.copytree(ASSETS / "table1" / "racing" / "teacher_pa", run)
    (tmp_path / "assets" / "table1.yaml").write_text(yaml.safe_dump({"racing": {"teacher_pa": str(
        run.relative_to(tmp_path))}}))
    load_table1(tmp_path / "assets" / "table1.yaml")  # as shipped: it loads
    ckpt = run / load_manifest(run)["checkpoint"]
    ckpt.write_bytes(ckpt.read_bytes() + b"\0")
    with pytest.raises(ManifestError, match=rf"^{run / 'manifest.yaml'}: sha256: {ckpt.name} hashes to [0-9a-f]{{64}}, "
                                            r"the manifest says [0-9a-f]{64}$"):
        load_table1(tmp_path / "assets" / "table1.yaml")  # before anything flies


def test_an_unknown_manifest_key_names_the_file(tmp_path):
    f = tmp_path / "manifest.yaml"
    f.write_text("kind: demo\ncheckpoint: model_1.pt\nsha: x\n")
    with pytest.raises(ManifestError, match=rf"^{f}: unknown key\(s\) \['sha'\]"):
        load_manifest(f)


def test_there_are_shipped_runs():
    assert len(POLICY_DIRS) >= 10


@pytest.mark.parametrize("run_dir", POLICY_DIRS, ids=lambda p: str(p.relative_to(ASSETS)))
def test_shipped_config_passes_the_evaluation_checks(run_dir):
    cfg = load_run_config(run_dir)
    check_values(cfg)
    train_settings(cfg), eval_settings(cfg)  # the strict reads of the train and eval sections
    assert (run_dir / load_manifest(run_dir)["checkpoint"]).is_file()


def _stage_run(d: Path, checkpoint: str, **files: str) -> Path:
    (d / checkpoint).parent.mkdir(parents=True, exist_ok=True)
    (d / checkpoint).write_bytes(b"weights")
    (d / checkpoint).with_name("config.yaml").write_text("seed: 0\n")
    (d / "stage.json").write_text(f'{{"checkpoint": "{checkpoint}"}}')
    for name, text in files.items():
        (d / name).parent.mkdir(parents=True, exist_ok=True)
        (d / name).write_text(text)
    return d


def test_a_drawn_world_policy_ships_with_its_manifest_and_takes_its_test_evaluation(tmp_path):
    from pafl.assets import attach_test_evaluation, ship_generalise

    teacher = _stage_run(tmp_path / "runs" / "fast", "model_5.pt", **{"validation.json": (
        '[{"iteration": 5, "checkpoint": "model_5.pt", "success_rate": 0.9, "runs": 200, "layouts": 100}]')})
    student = _stage_run(tmp_path / "runs" / "distill", "student/model_9.pt", **{
        "table.md": "|", "distill/validation.json": "{}",
        "results.json": '{"eval": [{}, {"layouts": 100, "flights": 200, "success_rate": 0.875}]}'})
    root = tmp_path / "assets"
    t = ship_generalise(teacher, "forest", "teacher_pa", "forest/teacher_pa", root, "abc1234")
    s = ship_generalise(student, "forest", "student_pa", "forest/student_pa", root, "abc1234")
    assert sorted(p.name for p in s.iterdir()) == ["config.yaml", "distill_validation.json", "manifest.yaml",
                                                  "model_9.pt", "stage.json", "table.md"]
    for d in (t, s):
        verify(d / "manifest.yaml")
    assert load_manifest(s)["trained_by"] == "pafl-vision recipe=forest/student_pa"
    assert load_manifest(t)["evaluation"] == {"source": "validation.json", "split": "val", "iteration": 5,
                                              "success_rate": 0.9, "runs": 200, "layouts": 100}
    row = {"family": "forest", "policy": "student_pa", "seeds": "seeds 200000-200127", "layouts": 128,
           "flights": 256, "success_rate": 0.9, "success_lo": 0.857, "success_hi": 0.93, "time_mean_s": 1.5,
           "time_over_pmm": 1.6}
    assert attach_test_evaluation(root, [row], "generalise.json") == [s / "manifest.yaml"]
    ev = load_manifest(s)["evaluation"]
    assert ev["split"] == "test" and ev["wilson_95"] == [0.857, 0.93] and ev["validation"]["success_rate"] == 0.875
    verify(s / "manifest.yaml")
    with pytest.raises(FileNotFoundError, match="no stage.json"):
        ship_generalise(tmp_path, "forest", "x", "forest/x", root, "abc1234")


@pytest.mark.parametrize("manifest", [m for m in MANIFESTS if load_manifest(m)["kind"] in ("table1", "generalise")],
                         ids=lambda p: str(p.parent.relative_to(ASSETS)))
def test_every_table1_row_and_drawn_world_policy_is_one_recipe(manifest):
    """A shipped policy names the recipe that trains it (configs/recipe/<recipe>.yaml) and the command that runs it."""
    from pafl.recipes import load_recipe

    m = load_manifest(manifest)
    recipe = load_recipe(ROOT / "configs" / "recipe" / f"{m['recipe']}.yaml", m["recipe"])
    assert m["trained_by"] == f"{recipe.command} recipe={m['recipe']}"
    assert (m["policy"].startswith("student")) == (recipe.command == "pafl-vision")


def test_a_written_study_manifest_names_every_file_with_its_checksum(tmp_path):
    from pafl.assets import write_study_manifest

    (tmp_path / "rooms" / "teacher_pa_s0").mkdir(parents=True)
    (tmp_path / "rooms" / "comparison.json").write_text("{}")
    (tmp_path / "rooms" / "teacher_pa_s0" / "eval_student.json").write_text("[]")
    m = load_manifest(write_study_manifest(tmp_path, "pafl-ablation --seeds 3 --worlds rooms", "abc1234"))
    assert sorted(m["files"]) == ["rooms/comparison.json", "rooms/teacher_pa_s0/eval_student.json"]
    verify(tmp_path / "manifest.yaml")
    (tmp_path / "rooms" / "comparison.json").write_text('{"edited": 1}')
    with pytest.raises(ManifestError, match="rooms/comparison.json"):
        verify(tmp_path / "manifest.yaml")
