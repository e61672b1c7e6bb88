"""Checkpoint files: weights-only loads that refuse a hostile pickle, one error naming a damaged file, atomic
writes, the newest usable checkpoint of a run, and the curriculum's state carried through a checkpoint."""

from __future__ import annotations

import random
from pathlib import Path

import pytest
import torch

from pafl.checkpoints import CheckpointError, load_checkpoint, newest_usable, run_checkpoints, save_atomic
from tests.trust.util import REPO, Payload

SHIPPED = sorted(REPO.glob("assets/**/model_*.pt"))


def _state() -> dict:
    return {"actor_state_dict": {"w": torch.ones(3)}, "iter": 4, "infos": None}


def test_a_payload_runs_nothing_and_the_error_names_the_file(tmp_path):
    marker, evil = tmp_path / "ran", tmp_path / "model_4.pt"
    torch.save({**_state(), "infos": {"x": Payload(marker)}}, evil)
    with pytest.raises(CheckpointError) as e:
        load_checkpoint(evil)
    assert str(evil) in str(e.value) and "refused" in str(e.value) and "posix.system" in str(e.value)
    assert not marker.exists()
    torch.load(evil, weights_only=False)  # the file is what it claims: an unsafe load does run it
    assert marker.exists()


@pytest.mark.parametrize("damage, words", [
    (lambda b: b[: len(b) // 2], "damaged or truncated"),
    (lambda b: random.Random(0).randbytes(4096), "not a torch checkpoint or is damaged"),
    # garbage that starts like a legacy pickle (torch's unpickler fails with IndexError: pop from empty list): it
    # is not a zip archive as every torch.save file is, so not "truncated" (the CLI test draws os.urandom bytes)
    (lambda b: b"." + bytes(4095), "not a torch checkpoint or is damaged"),
    (lambda b: b"", "empty (0 bytes)"),
])
def test_a_damaged_file_is_one_error_naming_it(tmp_path, damage, words):
    good = save_atomic(_state(), tmp_path / "good.pt")
    bad = tmp_path / "model_7.pt"
    bad.write_bytes(damage(good.read_bytes()))
    with pytest.raises(CheckpointError) as e:
        load_checkpoint(bad)
    msg = str(e.value)
    assert msg.startswith(f"checkpoint {bad} ") and words in msg and "\n" not in msg


@pytest.mark.parametrize("ckpt", SHIPPED, ids=[p.parent.name for p in SHIPPED])
def test_shipped_checkpoints_load_as_weights_only(ckpt):
    state = load_checkpoint(ckpt)
    if state.get("kind") == "pafl_student":  # a vision student (pafl.vision.student.save_student)
        assert {"state_dict", "encoder", "params"} <= set(state)
    else:  # a PPO teacher
        assert {"actor_state_dict", "iter"} <= set(state)


def test_save_atomic_keeps_the_old_file_when_the_write_fails(tmp_path):
    f = save_atomic(_state(), tmp_path / "model_1.pt")
    before = f.read_bytes()

    class Unsaveable:
        def __reduce__(self):
            raise RuntimeError("disk full")

    with pytest.raises(RuntimeError, match="disk full"):
        save_atomic({"x": Unsaveable()}, f)
    assert f.read_bytes() == before and sorted(p.name for p in tmp_path.iterdir()) == ["model_1.pt"]


def test_newest_usable_skips_damaged_files_with_a_warning_and_refuses_a_payload(tmp_path):
    for it in (0, 5, 10):
        save_atomic({**_state(), "iter": it}, tmp_path / f"model_{it}.pt")
    (tmp_path / "model_10.pt").write_bytes(b"")
    (tmp_path / ".model_15.pt.123.tmp").write_bytes(b"half")  # a write that was killed: not a checkpoint
    (tmp_path / "model_best.pt").write_bytes(b"")  # another name: not a checkpoint
    assert [p.name for p in run_checkpoints(tmp_path)] == ["model_0.pt", "model_5.pt", "model_10.pt"]
    warnings: list[str] = []
    assert newest_usable(tmp_path, warnings.append) == tmp_path / "model_5.pt"
    assert len(warnings) == 1 and str(tmp_path / "model_10.pt") in warnings[0]
    torch.save({**_state(), "infos": {"x": Payload(tmp_path / "ran")}}, tmp_path / "model_20.pt")
    with pytest.raises(CheckpointError, match="refused"):
        newest_usable(tmp_path, warnings.append)
    assert not (tmp_path / "ran").exists()


def test_curricula_state_round_trips_and_rejects_another_shape():
    from pafl.curricula.cases import BalancedCases
    from pafl.curricula.strategies import NoCurriculum, PathStarts

    a = PathStarts(fraction=0.5, decay=0.5, window=4, focus=0.5, focus_memory=2)
    a.setup(2)
    a.update(torch.tensor([True] * 4), torch.tensor([1, 1, 1, 1]))  # case 1 advances once
    a.episode_ends(torch.tensor([0.25, 0.5, 0.75]), torch.tensor([False] * 3), torch.tensor([0, 0, 0]))
    assert a._failures == [[0.5, 0.75], []]  # the newest focus_memory
    b = PathStarts(fraction=0.5, decay=0.5, window=4, focus=0.5)
    b.setup(2)
    b.load_state_dict(load_state(a.state_dict()))
    assert b.fractions == [0.5, 0.25] and b.advances == 1 and b.state() == a.state()
    assert b._failures == [[0.5, 0.75], []]
    old = {k: v for k, v in a.state_dict().items() if k != "failures"}  # a checkpoint from before focus
    b.load_state_dict(old)
    assert b._failures == [[], []] and b.fractions == [0.5, 0.25]
    c = PathStarts()
    c.setup(3)
    with pytest.raises(ValueError, match="3 case"):
        c.load_state_dict(a.state_dict())
    s = BalancedCases()
    s.setup(2, torch.device("cpu"))
    s.update(torch.tensor([0, 1]), torch.tensor([True, False]))
    t = BalancedCases()
    t.setup(2, torch.device("cpu"))
    t.load_state_dict(load_state(s.state_dict()))
    assert torch.equal(t.success, s.success)
    with pytest.raises(ValueError):
        NoCurriculum().load_state_dict({"fractions": [0.5]})


def load_state(state: dict) -> dict:
    """Through a real checkpoint file and the weights-only loader."""
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        return load_checkpoint(save_atomic({"s": state}, Path(d) / "c.pt"))["s"]


def test_a_resume_takes_back_the_curriculum_state(tmp_path, capfd):
    """PaflRunner saves the env's curriculum with the weights; a runner on a fresh env loads it back, and one
    whose curriculum is another strategy starts that one fresh with a warning."""
    from pafl.experiment import build_env
    from pafl.runner import PaflRunner
    from pafl.training import runner_config
    from tests.helpers import composed

    cfg = composed("logger=none", "curriculum=path_starts", "algo.num_steps_per_env=4")
    env = build_env(cfg, num_envs=4)
    runner = PaflRunner(env, runner_config(cfg, "t"), log_dir=str(tmp_path))
    cur = env.curriculum
    cur.fractions, cur._seen, cur._won, cur._advances = [0.125], [17], [11], [2]
    runner.save(str(tmp_path / "model_3.pt"))
    assert load_checkpoint(tmp_path / "model_3.pt")["infos"]["curriculum"]["state"]["fractions"] == [0.125]
    fresh = build_env(cfg, num_envs=4)
    fresh_state = fresh.curriculum.state_dict()
    PaflRunner(fresh, runner_config(cfg, "t"), log_dir=None).load(str(tmp_path / "model_3.pt"))
    assert fresh.curriculum.state_dict() == {"fractions": [0.125], "seen": [17], "won": [11], "advances": [2],
                                             "failures": [[]]}
    other = build_env(composed("logger=none", "algo.num_steps_per_env=4"), num_envs=4)  # curriculum none
    PaflRunner(other, runner_config(cfg, "t"), log_dir=None).load(str(tmp_path / "model_3.pt"))
    err = capfd.readouterr().err
    assert "the checkpoint's curriculum is PathStarts, this run's NoCurriculum: it starts fresh" in err
    weights_only = build_env(cfg, num_envs=4)  # train.resume_state: false (new guiding paths, fresh path starts)
    loaded = PaflRunner(weights_only, runner_config(cfg, "t"), log_dir=None, resume_state=False)
    loaded.load(str(tmp_path / "model_3.pt"))
    assert weights_only.curriculum.state_dict() == fresh_state
    assert weights_only.curriculum.fractions == [0.5]  # the config's first share, not the saved 0.125
