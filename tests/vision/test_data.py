"""The frame store's round trip and checks, the size estimate, and collection with a teacher/student mixture."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from pafl.vision.data import FrameStore, bytes_per_record, collect, human_bytes, record_fields


def test_store_round_trip(tmp_path):
    fields = record_fields(3, 4, teacher_dim=5)
    store = FrameStore.create(tmp_path / "s", fields)
    g = np.random.default_rng(0)

    def shard(n):
        return {k: g.uniform(0, 5, size=(n, *shape)).astype(dt) for k, (shape, dt) in fields.items()}

    a, b = shard(6), shard(3)
    store.write_shard(a, {"round": 0})
    store.write_shard(b, {"round": 1, "beta": 0.5})
    again = FrameStore(tmp_path / "s")
    assert len(again) == 9 and [s["round"] for s in again.shards] == [0, 1] and again.shards[1]["beta"] == 0.5
    for k in fields:
        assert np.array_equal(again.load(k), np.concatenate((a[k], b[k])))
        assert np.array_equal(again.load(k, [1]), b[k]) and again.load(k).dtype == np.dtype(fields[k][1])
    index = json.loads((tmp_path / "s" / "index.json").read_text())
    assert index["fields"]["depth"] == {"shape": [1, 3, 4], "dtype": "float16"}
    with pytest.raises(ValueError, match="shape"):
        store.write_shard({**shard(2), "depth": np.zeros((2, 1, 4, 4), np.float16)})
    with pytest.raises(ValueError, match="fields"):
        store.write_shard({"depth": a["depth"]})
    with pytest.raises(FileExistsError):
        FrameStore.create(tmp_path / "s", fields)
    with pytest.raises(KeyError, match="deep"):
        again.load("deep")


def test_size_estimate():
    # depth 1*48*64*2 + (32 + 35 + 7 + 4 + 4)*4 + 2 bytes
    assert bytes_per_record(record_fields(48, 64)) == 6144 + 328 + 2
    assert human_bytes(512) == "512 B" and human_bytes(6422) == "6.3 KB" and human_bytes(3 * 1024 ** 2) == "3.0 MB"


def test_collect_mixes_and_labels_with_the_teacher(tiny_env, tmp_path, capsys):
    store = FrameStore.create(tmp_path / "c", record_fields(12, 16))
    teacher = lambda obs: torch.full((obs.batch_size[0], 4), 0.5)  # noqa: E731
    student = lambda obs: torch.full((obs.batch_size[0], 4), -0.25)  # noqa: E731
    g = torch.Generator().manual_seed(3)
    stats = collect(tiny_env, teacher, store, 25, student=student, beta=0.5, generator=g, progress=False,
                    shard_records=40, meta={"round": 1})
    assert "records x" in capsys.readouterr().out  # the size estimate, printed before collecting
    assert stats["records"] == len(store) == 100 and [s["count"] for s in store.shards] == [40, 40, 20]
    flown, label, mixed = store.load("action"), store.load("teacher_action"), store.load("from_student")
    assert np.all(label == 0.5)
    assert np.all(flown[mixed == 1] == -0.25) and np.all(flown[mixed == 0] == 0.5)
    assert 0.3 < stats["student_share"] == mixed.mean() < 0.7
    assert store.load("depth").shape == (100, 1, 12, 16) and store.load("pose").shape == (100, 7)
    with pytest.raises(ValueError, match="student"):
        collect(tiny_env, teacher, store, 1, beta=0.5)


def test_label_step_rms_counts_steps_within_episodes_only():
    import numpy as np

    from pafl.vision.data import label_step_rms

    a = np.zeros((3, 2, 4))
    a[1, 0] = a[2, 0] = 1.0  # vehicle 0 steps 0 -> 1 -> 1
    a[2, 1] = 5.0  # vehicle 1 ends at t = 1: its jump to t = 2 is a new episode (and clipped to 1 anyway)
    done = np.zeros((3, 2))
    done[1, 1] = 1
    assert label_step_rms(a, done) == [round((1 / 3) ** 0.5, 3)] * 4
