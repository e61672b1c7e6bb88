"""Student observations (the env's sensor hook), the student's feature assembly, pre-processing, checkpoints."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from pafl.math3d import quat_to_matrix
from pafl.vision.student import (
    STATE_DIM,
    is_student_checkpoint,
    load_student,
    new_student,
    preprocess_numpy,
    save_student,
    student_policy_loader,
)
from tests.vision.conftest import TINY_SPEC, vision_cfg

TEACHER = "assets/demo/columns_teacher/model_500.pt"


def test_env_groups_with_and_without_camera(tiny_env):
    obs = tiny_env.get_observations()
    assert obs["depth"].shape == (4, 1, 12, 16) and obs["student"].shape == (4, STATE_DIM)
    st = tiny_env.dyn.state
    assert torch.equal(obs["student"][:, :3], st.vel)
    assert torch.allclose(obs["student"][:, 3:12], quat_to_matrix(st.quat).reshape(4, 9))
    assert (obs["depth"] >= 0).all() and (obs["depth"] <= 10.0).all()
    a = torch.tensor([[0.1, -0.2, 0.3, -0.4]]).expand(4, 4)
    obs2, *_ = tiny_env.step(a)
    assert set(obs2.keys()) == {"teacher", "depth", "student"}
    assert torch.equal(obs2["student"][:, 12:15], tiny_env.dyn.state.omega)
    assert torch.allclose(obs2["student"][:, 15:19], a)  # the last action
    # the next waypoint (here the goal) relative to the vehicle, world frame: a navigation stack's input
    assert torch.allclose(obs2["student"][:, 19:22], tiny_env.next_target() - tiny_env.dyn.state.pos)
    assert (obs2["student"][:, 19:22].norm(dim=-1) > 1.0).all()  # starts are metres before the goal
    from pafl.experiment import build_env

    plain = build_env(vision_cfg("sensor=none"), num_envs=2)  # a teacher run: no images
    assert set(plain.get_observations().keys()) == {"teacher"}


def test_features_normalise_z_v_omega_and_pass_the_rest(tiny_student):
    student, ae = tiny_student
    z = torch.tensor([[1.0] * 8, [3.0] * 8])
    state = torch.zeros(2, STATE_DIM)
    state[:, :3] = torch.tensor([[0.0, 2.0, 4.0], [2.0, 6.0, 8.0]])
    state[:, 3:12] = torch.eye(3).reshape(1, 9)
    state[:, 12:15] = torch.tensor([[1.0, 1.0, 1.0], [3.0, 3.0, 3.0]])
    state[:, 15:19] = torch.tensor([[0.5, -0.5, 0.25, 0.0], [0.1, 0.2, 0.3, 0.4]])
    student.fit_normaliser(z, state)  # mean 2, std (unbiased) sqrt(2) for z; v mean (1, 4, 6); omega mean 2
    f = student.features(z, state)
    s2 = 2.0 ** 0.5
    assert f.shape == (2, 8 + 12)  # the paper's inputs: z, v, R(q)
    assert torch.allclose(f[0, :8], torch.full((8,), -1 / s2)) and torch.allclose(f[1, :8], torch.full((8,), 1 / s2))
    assert torch.allclose(f[0, 8:11], torch.tensor([-1 / s2, -2 / (2 * s2), -2 / (2 * s2)]))
    assert torch.equal(f[:, 11:], state[:, 3:12])
    assert student.head(z, state).shape == (2, 4)
    full = new_student(ae, 10.0, (16, 16), "elu", ("last_action", "velocity", "rotation", "body_rates"))
    full.fit_normaliser(z, state)
    g = full.features(z, state)
    assert g.shape == (2, 8 + 19) and full.inputs == ["velocity", "rotation", "body_rates", "last_action"]
    assert torch.allclose(g[:, 20:23], torch.tensor([[-1 / s2] * 3, [1 / s2] * 3]))
    assert torch.equal(g[:, 23:], state[:, 15:19])
    with pytest.raises(ValueError, match="gps"):
        new_student(ae, 10.0, (16, 16), "elu", ("velocity", "gps"))


def test_preprocess_torch_and_numpy_agree(tiny_student):
    student, _ = tiny_student
    g = np.random.default_rng(1)
    depth = g.uniform(-1.0, 12.0, size=(12, 16)).astype(np.float32)
    depth[0, 0] = np.nan
    vel = np.array([1.0, -2.0, 0.5], np.float32)
    q = np.array([0.9, 0.1, -0.3, 0.2], np.float32)
    q /= np.linalg.norm(q)
    w, a = np.array([0.3, -0.1, 2.0], np.float32), np.array([0.5, 0.1, -0.2, 0.0], np.float32)
    x, s = student.preprocess(*(torch.from_numpy(v) for v in (depth, vel, q, w, a)))
    xn, sn = preprocess_numpy(depth, vel, q, 10.0, w, a)
    assert x.shape == (1, 1, 12, 16) and s.shape == (1, STATE_DIM)
    assert np.allclose(x.numpy(), xn) and np.allclose(s.numpy(), sn, atol=1e-6)
    assert xn[0, 0, 0, 0] == 1.0 and xn.min() >= 0.0 and xn.max() <= 1.0
    assert np.array_equal(sn[0, 12:19], np.concatenate((w, a)))
    assert np.array_equal(preprocess_numpy(depth, vel, q, 10.0)[1][0, 12:], np.zeros(STATE_DIM - 12))
    tgt = np.array([4.0, -1.0, 0.5], np.float32)  # the next waypoint relative to the vehicle
    route = np.arange(10, dtype=np.float32)  # γ - p, path point - p, tangent, progress
    _, st = student.preprocess(*(torch.from_numpy(v) for v in (depth, vel, q, w, a, tgt, route)))
    assert np.array_equal(st.numpy()[0, 19:], np.concatenate((tgt, route)))
    assert np.array_equal(preprocess_numpy(depth, vel, q, 10.0, w, a, tgt, route)[1][0, 19:], st.numpy()[0, 19:])
    assert np.array_equal(preprocess_numpy(depth, vel, q, 10.0, w, a, tgt)[1][0, 22:], np.zeros(10))


def test_checkpoint_round_trip_and_kind(tiny_student, tiny_env, tmp_path):
    student, _ = tiny_student
    path = save_student(student, tmp_path / "model_0.pt", TINY_SPEC, 12, 16)
    again, meta = load_student(path)
    obs = tiny_env.get_observations()
    assert torch.equal(student.act(obs), again.act(obs))
    assert meta["height"] == 12 and is_student_checkpoint(path) and not is_student_checkpoint(TEACHER)
    policy = student_policy_loader(vision_cfg(), path, tiny_env)
    assert policy(obs).shape == (4, 4)
    cfg = vision_cfg()
    cfg["sensor"]["camera"]["width"] = 20
    from pafl.vision.data import vision_env

    with pytest.raises(ValueError, match="12x16"):
        student_policy_loader(cfg, path, vision_env(cfg, 2, 0))


def test_encoder_stays_frozen(tiny_student):
    student, _ = tiny_student
    student.train()
    assert not student.encoder.training
    assert all(not p.requires_grad for p in student.encoder.parameters())
    assert all(p.requires_grad for p in student.mlp.parameters())
