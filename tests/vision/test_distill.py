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
