"""The label probe: labels made from the teacher's path vectors are predicted from its path, not from the student's
state or the rays; a teacher observation the probe cannot read, or an unknown set, is one message."""

import json

import numpy as np
import pytest
import torch
import yaml

from pafl.cli import probe as probe_cli
from pafl.vision.data import FrameStore, record_fields
from pafl.vision.probe import PATH_PART, input_sets, probe_inputs
from pafl.vision.student import STATE_DIM

RAYS, VEHICLES, STEPS = 8, 32, 64
PERCEIVE = {"name": "perceive", "azimuths": RAYS, "elevations_deg": [0.0]}


def _store(root):
    rng = np.random.default_rng(0)
    n = VEHICLES * STEPS
    teacher = rng.normal(size=(n, PATH_PART + RAYS)).astype(np.float32)
    label = np.tanh(teacher[:, 22:26])  # the labels read γ(t) - p and the path point: the path only
    store = FrameStore.create(root / "data", record_fields(4, 4, PATH_PART + RAYS))
    store.write_shard({"depth": np.zeros((n, 1, 4, 4)), "student": rng.normal(size=(n, STATE_DIM)), "teacher": teacher,
                       "pose": np.zeros((n, 7)), "teacher_action": label, "action": label,
                       "from_student": np.zeros(n), "done": np.zeros(n)},
                      meta={"collection": 0, "num_envs": VEHICLES})
    return store


def test_labels_of_the_path_are_predicted_by_the_path_alone(tmp_path):
    store = _store(tmp_path)
    p = probe_inputs(store, PERCEIVE, epochs=20)
    assert p["teacher_path"]["inputs"] == PATH_PART and p["student_ranges"]["inputs"] == 22 + RAYS
    assert p["teacher_path"]["heldout_mse"] < 0.3 * p["student"]["heldout_mse"]
    assert p["teacher"]["heldout_mse"] < 0.3 * p["student_ranges"]["heldout_mse"]
    assert p["teacher_ranges"]["heldout_mse"] > 2 * p["teacher_path"]["heldout_mse"]  # no path: no labels
    assert p["student_route"]["inputs"] == STATE_DIM  # the frames hold the route: the student's state with it


def test_the_cli_prints_and_writes_the_probes(tmp_path, capsys):
    _store(tmp_path)
    (tmp_path / "config.yaml").write_text(yaml.safe_dump({"env": {"observation": PERCEIVE}}))
    history = [{"round": 1, "heldout_mse": 0.25}, {"round": 1}]  # the kept round's row repeats without it
    (tmp_path / "results.json").write_text(json.dumps({"distill": {"history": history}}))
    probe_cli.main([str(tmp_path), "--epochs", "1", "--sets", "student", "--out", str(tmp_path / "p.json")])
    out = capsys.readouterr().out
    assert "| student | 22 |" in out and "| the run's vision student (its last round) | | | 0.2500 |" in out
    assert set(json.loads((tmp_path / "p.json").read_text())["probes"]) == {"student"}


def test_bad_input_is_one_message(tmp_path):
    store = _store(tmp_path)
    with pytest.raises(ValueError, match="probe sets: unknown \\['rays'\\]"):
        probe_inputs(store, PERCEIVE, sets=("rays",))
    with pytest.raises(ValueError, match="env.observation=.*'perceive' with its path"):
        input_sets(torch.zeros(2, 35), torch.zeros(2, 22), {"name": "state"})
    assert "student_route" not in input_sets(torch.zeros(2, PATH_PART + RAYS), torch.zeros(2, 22), PERCEIVE)
    with pytest.raises(ValueError, match="env.observation=.*'perceive' with its path"):
        input_sets(torch.zeros(2, 30), torch.zeros(2, 22), {**PERCEIVE, "path": False})
