"""Shared pieces of the vision tests: a tiny camera config, a Columns env with it, a tiny student."""

from __future__ import annotations

import copy

import pytest

from tests.helpers import composed

TINY_SPEC = {"name": "paper_ae", "latent_dim": 8, "channels": [4, 4, 4], "kernels": [3, 3, 3],
             "decoder_hidden": [16, 16]}
TINY_CAMERA = {"name": "depth", "backend": "auto", "camera": {"width": 16, "height": 12, "max_range": 10.0}}


def vision_cfg(*overrides: str) -> dict:
    """The smoke experiment's config (deep copy) with a 16 x 12 camera."""
    cfg = copy.deepcopy(composed("experiment=vision_smoke", *overrides))
    cfg["sensor"] = copy.deepcopy(TINY_CAMERA)
    return cfg


@pytest.fixture
def tiny_env():
    from pafl.vision.data import vision_env

    return vision_env(vision_cfg(), num_envs=4, seed=0)


@pytest.fixture
def tiny_student():
    from pafl.vision.autoencoder import PaperAutoencoder
    from pafl.vision.student import new_student

    ae = PaperAutoencoder(12, 16, **{k: v for k, v in TINY_SPEC.items() if k != "name"})
    return new_student(ae, 10.0, (16, 16), "elu"), ae
