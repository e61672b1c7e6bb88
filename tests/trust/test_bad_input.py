"""Bad input on the command lines: each case stops with one line on stderr that names the key or the file, a
non-zero exit, and no run dir left behind. The console scripts' own functions in-process (tests/trust/util.py),
except a plugin that breaks the import, which needs a process of its own (``tests/test_cli.py`` holds the table of
train()'s own messages, and one refusal by a real ``pafl-train`` process)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from tests.trust.util import BIN, TINY, call, error_lines, run, train, visible_lines


@pytest.mark.parametrize("override, key", [
    ("num_envs=0", "num_envs=0"),
    ("num_envs=-5", "num_envs=-5"),
    ("num_envs=abc", "num_envs='abc'"),
    ("reward.terms.progress.weight=abc", "reward.terms.progress.weight='abc'"),
    ("train.max_iterations=-3", "train.max_iterations=-3"),
    ("algo.save_interval=0", "algo.save_interval=0"),
    ("logger.type=wandbb", "logger.type='wandbb'"),
    ("algo.algorithm.gamma=1.5", "algo.algorithm.gamma=1.5"),
    ("env.action_repeat_prob=-0.1", "env.action_repeat_prob=-0.1"),
    ("dynamics.substeps=2.5", "dynamics.substeps=2.5"),
])
def test_pafl_train_names_the_key_and_leaves_no_run_dir(tmp_path, override, key):
    d = tmp_path / "runs" / "x" / "run"
    p = train(tmp_path, d, override, check=False)
    lines = visible_lines(p.stderr)
    assert p.returncode == 2 and len(lines) == 1, p.stderr[-2000:]
    assert lines[0].startswith("pafl-train: error: config: ") and key in lines[0]
    assert not d.exists() and not d.parent.exists()  # neither the run dir nor its empty runs/<run_name>/


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("bad") / "run"
    train(d.parent, d, "train.max_iterations=1")
    return d


@pytest.mark.parametrize("damage, words", [
    ("truncated", "is damaged or truncated"),
    ("random", "is not a torch checkpoint or is damaged"),
])
def test_pafl_eval_names_a_damaged_checkpoint(tiny_run, tmp_path, damage, words):
    f = tmp_path / "model_0.pt"
    raw = (tiny_run / "model_0.pt").read_bytes()
    f.write_bytes(raw[: len(raw) // 3] if damage == "truncated" else os.urandom(len(raw)))
    (tmp_path / "config.yaml").write_text((tiny_run / "config.yaml").read_text())
    p = call([str(BIN / "pafl-eval"), str(f), "--no-wandb"], cwd=tmp_path, check=False)
    lines = visible_lines(p.stderr)
    assert p.returncode == 2 and len(lines) == 1 and lines[0].startswith(f"pafl-eval: error: checkpoint {f} ")
    assert words in lines[0]


def test_pafl_eval_names_a_bad_runs_per_case(tiny_run, tmp_path):
    p = call([str(BIN / "pafl-eval"), str(tiny_run), "eval.runs_per_case=0", "--no-wandb", "--out",
              str(tmp_path / "e")], cwd=tmp_path, check=False)
    lines = visible_lines(p.stderr)
    assert p.returncode == 2 and len(lines) == 1 and "eval.runs_per_case=0: an integer >= 1" in lines[0]
    assert not (tmp_path / "e" / "results.json").exists()


def test_a_broken_plugin_is_one_line_naming_it(tmp_path):
    """A plugin whose entry point does not import: pafl-list and pafl-train say which, in one line."""
    dist = tmp_path / "site" / "pafl_broken_plugin-0.1.dist-info"
    dist.mkdir(parents=True)
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: pafl-broken-plugin\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text("[pafl.plugins]\nbroken = pafl_no_such_module_xyz\n")
    path = os.pathsep.join(filter(None, [str(tmp_path / "site"), os.environ.get("PYTHONPATH")]))
    p = run([str(BIN / "pafl-list")], cwd=tmp_path, check=False, PYTHONPATH=path)
    lines = visible_lines(p.stderr)
    assert p.returncode == 2 and len(lines) == 1 and "Traceback" not in p.stderr
    assert lines[0].startswith("pafl-list: error: plugin 'broken' (pafl_no_such_module_xyz)")
    d = tmp_path / "run"
    p = run([str(BIN / "pafl-train"), *TINY, f"hydra.run.dir={d}"], cwd=tmp_path, check=False, PYTHONPATH=path)
    lines = visible_lines(p.stderr)
    assert p.returncode == 2 and len(lines) == 1 and "plugin 'broken'" in lines[0] and not d.exists()


def test_pafl_train_refuses_a_run_dir_holding_another_runs_checkpoints(tiny_run, tmp_path):
    """The kept checkpoint is the dir's newest model_<it>.pt: an older run's files there would pass for this one's."""
    d = tmp_path / "used"
    d.mkdir()
    (d / "model_874.pt").write_bytes((tiny_run / "model_0.pt").read_bytes())
    p = train(tmp_path, d, check=False)
    lines = error_lines(p.stderr)
    assert p.returncode == 2 and len(lines) == 1, p.stderr[-2000:]
    assert lines[0].startswith(f"pafl-train: error: hydra.run.dir: {d} already holds checkpoints")
    assert "model_874.pt" in lines[0]
    assert sorted(f.name for f in d.glob("model_*.pt")) == ["model_874.pt"] and not (d / "config.yaml").exists()
    train(tmp_path, d, f"train.resume={d / 'model_874.pt'}", "train.max_iterations=1")  # continuing in place: allowed
    assert (d / "model_874.pt").is_file() and (d / "config.yaml").is_file()
