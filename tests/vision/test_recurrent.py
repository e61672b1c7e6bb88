"""The recurrent student (``student: gru``): its sequence and step agree, the hidden state resets where an episode
starts, the actor's reset, checkpoints, export with and without its hidden state."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from pafl.registry import STUDENTS
from pafl.vision.autoencoder import PaperAutoencoder
from pafl.vision.student import STATE_DIM, load_student, new_student, save_student, student_policy_loader
from tests.vision.conftest import TINY_SPEC, vision_cfg


@pytest.fixture
def tiny_gru():
    ae = PaperAutoencoder(12, 16, **{k: v for k, v in TINY_SPEC.items() if k != "name"})
    torch.manual_seed(0)
    return new_student(ae, 10.0, (8,), "elu", name="gru", rnn_hidden_dim=6, train_window=4)


def test_registered_beside_the_mlp(tiny_gru):
    assert {"mlp", "gru"} <= set(STUDENTS.names())
    assert tiny_gru.is_recurrent and tiny_gru.name == "gru" and tiny_gru.rnn.input_size == 8 + 12  # z, v, R(q)
    assert tiny_gru.spec() == {"hidden_dims": [8], "activation": "elu", "inputs": ["velocity", "rotation"],
                               "rnn_hidden_dim": 6, "rnn_num_layers": 1, "train_window": 4}
    with pytest.raises(TypeError, match="actor"):
        tiny_gru.act({})
    with pytest.raises(ValueError, match="rnn_hidden_dim"):
        new_student(PaperAutoencoder(12, 16, latent_dim=8), 10.0, name="gru", rnn_hidden_dim=0)


def test_sequence_equals_steps_and_resets_at_starts(tiny_gru):
    g = torch.Generator().manual_seed(1)
    z, state = torch.randn(5, 3, 8, generator=g), torch.randn(5, 3, STATE_DIM, generator=g)
    starts = torch.zeros(5, 3, dtype=torch.bool)
    starts[0] = True
    starts[3, 1] = True  # vehicle 1 begins a new episode at step 3
    with torch.no_grad():
        seq, h_end = tiny_gru.sequence(z, state, starts)
        h = tiny_gru.initial_state(3)
        for t in range(5):
            h = torch.where(starts[t].view(1, 3, 1), torch.zeros_like(h), h)
            a, h = tiny_gru.step(z[t], state[t], h)
            assert torch.allclose(seq[t], a, atol=1e-6)
        assert torch.allclose(h_end, h, atol=1e-6)
        fresh, _ = tiny_gru.step(z[3, 1:2], state[3, 1:2], tiny_gru.initial_state(1))
        assert torch.allclose(seq[3, 1], fresh[0], atol=1e-6)  # after a start: as if from zeros
        carried, _ = tiny_gru.step(z[3, 0:1], state[3, 0:1], tiny_gru.initial_state(1))
        assert not torch.allclose(seq[3, 0], carried[0])  # without one: the past matters


def test_actor_holds_and_resets_the_hidden_state(tiny_gru, tiny_env):
    from pafl.vision.autoencoder import depth_to_input

    obs = tiny_env.get_observations()
    x, s = depth_to_input(obs["depth"], 10.0), obs["student"]
    actor = tiny_gru.actor()
    with torch.no_grad():
        first = actor(obs)
        assert actor.h.shape == (1, 4, 6)
        second = actor(obs)
        assert not torch.allclose(first, second)  # the same frame, another hidden state
        done = torch.tensor([True, False, False, False])
        expected_h = actor.h.clone()
        expected_h[:, 0] = 0.0
        actor.reset(done)
        third = actor(obs)
        expected, _ = tiny_gru(x, s, expected_h)
    assert torch.allclose(third[0], first[0], atol=1e-6)  # vehicle 0 starts afresh
    assert torch.allclose(third, expected, atol=1e-6)  # the others carry on
    actor.reset()
    assert actor.h is None


def test_checkpoint_round_trip_and_eval_loader(tiny_gru, tiny_env, tmp_path):
    path = save_student(tiny_gru, tmp_path / "model_0.pt", TINY_SPEC, 12, 16)
    again, meta = load_student(path)
    assert again.is_recurrent and meta["student"] == "gru" and meta["params"]["rnn_hidden_dim"] == 6
    obs = tiny_env.get_observations()
    a, b = tiny_gru.actor(), student_policy_loader(vision_cfg(), path, tiny_env)
    with torch.no_grad():
        for _ in range(3):
            assert torch.allclose(a(obs), b(obs), atol=1e-6)
    assert callable(b.reset)


def test_fly_case_resets_the_actor_where_done(tiny_gru, tiny_env):
    from pafl.eval.flights import fly_case

    calls = []
    actor = tiny_gru.actor()
    plain_reset = actor.reset
    actor.reset = lambda done=None: (calls.append(done.clone()), plain_reset(done))
    flights = fly_case(tiny_env, actor)
    assert len(flights) == 4 and calls and all(c.shape == (4,) for c in calls)
    assert any(bool(c.any()) for c in calls)  # every vehicle ends its first episode before fly_case returns


def test_export_with_hidden_state_and_without(tiny_gru, tmp_path):
    from pafl.vision.latency import export_inputs, measure, onnx_session, torch_backend

    frame = np.full((12, 16), 4.0, np.float32)
    own = np.array([0.0, 5.0, 0.0, 0.1, 0.0, -0.1, 0.5, 0.0, 0.0, 0.0], np.float32)
    rows = measure(tiny_gru, frame, own, np.array([1.0, 0.0, 0.0, 0.0], np.float32), calls=10, warmup=2,
                   export_dir=tmp_path)
    timed = [r for r in rows if r["component"] != "skipped"]
    assert {r["backend"] for r in timed} >= {"eager", "torchscript"}
    assert all(r["max_abs_diff_vs_eager"] < 1e-4 for r in timed)  # action and h_out agree across backends
    ts = torch.jit.load(str(tmp_path / "student.torchscript.pt"))
    x, s, h = torch.rand(1, 1, 12, 16), torch.randn(1, STATE_DIM), tiny_gru.initial_state(1)
    a, h1 = ts(x, s, h)
    assert a.shape == (1, 4) and h1.shape == (1, 1, 6) and not torch.equal(h1, h)
    if any(r["backend"] == "onnx" for r in timed):
        sess = onnx_session(tiny_gru, tmp_path, x, s, h)
        assert [i.name for i in sess.get_inputs()] == ["depth", "state", "h"]
        assert [o.name for o in sess.get_outputs()] == ["action", "h_out"]
        out = sess.run(None, {"depth": x.numpy(), "state": s.numpy(), "h": h.numpy()})
        assert np.allclose(out[0], a.detach().numpy(), atol=1e-5)
        assert np.allclose(out[1], h1.detach().numpy(), atol=1e-5)
    with pytest.raises(ValueError, match=r"hidden state: inputs \(depth, state, h\).*student.rnn_hidden_dim"):
        torch_backend(tiny_gru, "torchscript", tmp_path, x, s)
    with pytest.raises(ValueError, match="hidden state"):
        onnx_session(tiny_gru, tmp_path, x, s)
    assert export_inputs(tiny_gru, x, s, h) == (x, s, h)


def test_pafl_latency_exports_the_recurrent_student(tiny_gru, tmp_path, capsys):
    import json

    from pafl.cli.latency import main

    save_student(tiny_gru, tmp_path / "student" / "model_2.pt", TINY_SPEC, 12, 16)
    main([str(tmp_path / "student"), "--calls", "10", "--warmup", "2"])
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines() if x.startswith("{")]
    assert {r["student"] for r in lines} == {"gru"} and {"eager", "torchscript"} <= {r["backend"] for r in lines}
    assert all(r["max_abs_diff_vs_eager"] < 1e-4 for r in lines if r["component"] != "skipped")
    assert (tmp_path / "student" / "latency" / "student.torchscript.pt").is_file()
