"""The paper's autoencoder: shapes, the registry entry and its YAML, a tiny overfit, the PNG; the weightless
min_grid encoder."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import yaml

from pafl.registry import ENCODERS, RegistryError
from pafl.vision.autoencoder import (
    MinGrid,
    PaperAutoencoder,
    build_encoder,
    depth_to_input,
    reconstruction_png,
    train_autoencoder,
)
from tests.helpers import CONFIGS


@pytest.mark.parametrize("hw, feature_hw", [((48, 64), (6, 8)), ((12, 16), (2, 2)), ((25, 31), (4, 4))])
def test_shapes_and_three_stride_two_convs(hw, feature_hw):
    h, w = hw  # each conv: ceil(n / 2), e.g. 25 -> 13 -> 7 -> 4
    ae = PaperAutoencoder(h, w, latent_dim=10, channels=(4, 8, 8), decoder_hidden=(16, 32))
    convs = [m for m in ae.encoder if isinstance(m, torch.nn.Conv2d)]
    assert len(convs) == 3 and all(c.stride == (2, 2) for c in convs)
    assert len([m for m in ae.decoder if isinstance(m, torch.nn.Linear)]) == 3
    x = torch.rand(3, 1, h, w)
    assert ae.encoder(x).shape == (3, 10)
    assert ae(x).shape == (3, 1, h, w)
    assert ae.feature_shape == (8, *feature_hw)
    assert float(ae.loss(x).detach()) >= 0.0


def test_registry_entry_built_from_its_yaml():
    spec = yaml.safe_load((CONFIGS / "encoder" / "paper_ae.yaml").read_text())
    spec.pop("train")
    ae = build_encoder(spec, 48, 64)
    assert ae.latent_dim == spec["latent_dim"]
    assert "paper_ae" in ENCODERS.names()
    with pytest.raises(RegistryError, match="latnt_dim"):
        build_encoder({"name": "paper_ae", "latnt_dim": 3}, 48, 64)
    with pytest.raises(ValueError, match="3 entries"):
        PaperAutoencoder(48, 64, channels=(4, 4))


def test_depth_to_input_scales_clips_and_fills_nan():
    d = torch.tensor([0.0, 5.0, 10.0, 12.0, -1.0, float("nan")])
    assert depth_to_input(d, 10.0).tolist() == [0.0, 0.5, 1.0, 1.0, 0.0, 1.0]


def test_tiny_overfit_and_png(tmp_path):
    torch.manual_seed(0)
    g = np.random.default_rng(0)
    frames = (g.uniform(1.0, 10.0, size=(8, 1, 1, 1)) * np.ones((8, 1, 12, 16))).astype(np.float16)
    frames[:, :, :, :8] *= 0.5  # two-level images: the left half nearer
    ae = PaperAutoencoder(12, 16, latent_dim=4, channels=(4, 4, 4), kernels=(3, 3, 3), decoder_hidden=(32, 32))
    m = train_autoencoder(ae, frames, 10.0, epochs=300, batch_size=8, lr=3e-3, val_fraction=0.25, progress=False)
    assert m["train_frames"] == 6 and m["val_frames"] == 2
    assert m["train_mse"] < 0.05 * float(((depth_to_input(torch.from_numpy(frames), 10.0) - 0.5) ** 2).mean())
    png = reconstruction_png(ae, frames, 10.0, tmp_path / "rec.png", count=3)
    assert png.is_file() and png.read_bytes()[:4] == b"\x89PNG"


def test_min_grid_reads_each_cells_nearest_return_and_trains_nothing(tmp_path):
    """z is the minimum of each 8 x 8 cell, row-major (hand-placed obstacles), the decoder fills each cell with it;
    the pipeline's training step leaves it unchanged; a grid that does not divide the image names its keys."""
    spec = yaml.safe_load((CONFIGS / "encoder" / "min_grid.yaml").read_text())
    spec.pop("train")
    enc = build_encoder(spec, 48, 64)
    assert isinstance(enc, MinGrid) and enc.latent_dim == 48 and not list(enc.parameters())
    depth = np.full((3, 1, 48, 64), 10.0, dtype=np.float16)
    depth[0, 0, 3, 5] = 2.0      # cell (0, 0)
    depth[0, 0, 20, 60] = 4.0    # cell (2, 7): 20 // 8 = 2, 60 // 8 = 7
    depth[1, 0, 47, 0] = 1.0     # cell (5, 0)
    x = depth_to_input(torch.from_numpy(depth), 10.0)
    z = enc.encoder(x)
    expected = torch.ones(3, 48)
    expected[0, 0], expected[0, 2 * 8 + 7], expected[1, 5 * 8] = 0.2, 0.4, 0.1
    assert torch.allclose(z, expected)
    rec = enc(x)
    assert rec.shape == (3, 1, 48, 64) and float(rec[0, 0, :8, :8].max()) == pytest.approx(0.2)
    m = train_autoencoder(enc, depth, 10.0, epochs=5, progress=False)
    assert m["epochs"] == 0 and torch.allclose(enc.encoder(x), expected)
    with pytest.raises(ValueError, match="encoder.rows / encoder.cols"):
        MinGrid(48, 64, rows=5, cols=8)
