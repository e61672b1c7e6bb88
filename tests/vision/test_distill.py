"""Distiller registry: every YAML builds its entry, DAgger's mixing schedule, the rsl-rl student model."""

from __future__ import annotations

import pytest
import torch
import yaml

from pafl.registry import DISTILLERS, RegistryError
from tests.helpers import CONFIGS
from tests.vision.conftest import TINY_SPEC


@pytest.mark.parametrize("name", ["bc", "dagger", "rsl_distillation"])
def test_every_distill_yaml_builds_its_entry(name):
    spec = yaml.safe_load((CONFIGS / "distill" / f"{name}.yaml").read_text())
    assert spec["name"] == name
    d = DISTILLERS.build(spec.pop("name"), **spec)
    assert callable(d.run)


def test_dagger_schedule_values():
    d = DISTILLERS.build("dagger", rounds=4, beta0=0.5, decay=0.5)
    assert d.betas() == [0.5, 0.25, 0.125, 0.0625]
    assert DISTILLERS.build("dagger", rounds=3, beta0=1.0, decay=0.0).betas() == [1.0, 0.0, 0.0]
    assert DISTILLERS.build("dagger", rounds=2, beta0=0.8, decay=1.0).betas() == [0.8, 0.8]
    assert DISTILLERS.build("dagger", rounds=0).betas() == []
    with pytest.raises(ValueError, match="beta0"):
        DISTILLERS.build("dagger", beta0=1.5)
    with pytest.raises(RegistryError, match="bta0"):
        DISTILLERS.build("dagger", bta0=0.5)


def test_rsl_student_model_matches_the_student(tiny_student, tiny_env, tmp_path):
    from pafl.vision.rsl_student import RslVisionStudent
    from pafl.vision.student import save_student

    student, _ = tiny_student
    init = save_student(student, tmp_path / "init.pt", TINY_SPEC, 12, 16)
    obs = tiny_env.get_observations()
    groups = {"student": ["depth", "student"], "teacher": ["teacher"]}
    dist = {"class_name": "GaussianDistribution", "init_std": 0.05, "std_type": "scalar", "learn_std": False}
    m = RslVisionStudent(obs, groups, "student", 4, init_checkpoint=str(init), distribution_cfg=dist)
    with torch.no_grad():
        assert torch.allclose(m(obs), student.act(obs))  # deterministic output = the student's
        assert torch.allclose(m.to_student().act(obs), student.act(obs))
        assert m(obs, stochastic_output=True).shape == (4, 4)
    assert not any(p.requires_grad for p in m.core.encoder.parameters())
    with pytest.raises(ValueError, match="groups"):
        RslVisionStudent(obs, {"student": ["teacher"]}, "student", 4, init_checkpoint=str(init), distribution_cfg=dist)


def test_rsl_recurrent_student_matches_the_student(tiny_env, tmp_path):
    from pafl.vision.autoencoder import PaperAutoencoder
    from pafl.vision.rsl_student import RslRecurrentVisionStudent
    from pafl.vision.student import new_student, save_student

    ae = PaperAutoencoder(12, 16, **{k: v for k, v in TINY_SPEC.items() if k != "name"})
    gru = new_student(ae, 10.0, (8,), "elu", name="gru", rnn_hidden_dim=6)
    init = save_student(gru, tmp_path / "init.pt", TINY_SPEC, 12, 16)
    obs = tiny_env.get_observations()
    groups = {"student": ["depth", "student"], "teacher": ["teacher"]}
    dist = {"class_name": "GaussianDistribution", "init_std": 0.05, "std_type": "scalar", "learn_std": False}
    m = RslRecurrentVisionStudent(obs, groups, "student", 4, init_checkpoint=str(init), distribution_cfg=dist)
    actor, again = gru.actor(), m.to_student().actor()
    done = torch.tensor([False, True, False, False])
    with torch.no_grad():
        for _ in range(3):  # the same hidden-state sequence as the student's actor, resets included
            a = m(obs)
            assert torch.allclose(a, actor(obs), atol=1e-6) and torch.allclose(a, again(obs), atol=1e-6)
            m.reset(done)
            actor.reset(done)
            again.reset(done)
    assert m.is_recurrent and not any(p.requires_grad for p in m.core.encoder.parameters())
    with pytest.raises(ValueError, match="feed-forward"):
        save_student(new_student(ae, 10.0, (8,), "elu"), tmp_path / "mlp.pt", TINY_SPEC, 12, 16)
        RslRecurrentVisionStudent(obs, groups, "student", 4, init_checkpoint=str(tmp_path / "mlp.pt"),
                                  distribution_cfg=dist)
