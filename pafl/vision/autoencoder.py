"""Image encoders (registry ``ENCODERS``) and their training on stored depth frames.

An encoder entry is an ``nn.Module`` built from ``height``, ``width`` (the camera's, given by the
pipeline) and its YAML parameters, with:

* ``encoder``: a module ``(N, 1, H, W)`` images in ``[0, 1]`` -> ``(N, latent_dim)`` embeddings z
  (the only part the student keeps, frozen);
* ``latent_dim``; ``forward(x)`` -> reconstruction ``(N, 1, H, W)``; ``loss(x)`` -> scalar.

Images enter as :func:`depth_to_input` of the camera's z-depth: ``clip(depth / max_range, 0, 1)``.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.nn as nn

from pafl.registry import ENCODERS


def depth_to_input(depth: torch.Tensor, max_range: float) -> torch.Tensor:
    """z-depth in metres (any shape) -> network input in ``[0, 1]`` (NaN reads as no return)."""
    return torch.nan_to_num(depth.float() / max_range, nan=1.0).clamp_(0.0, 1.0)


def _conv_out(n: int, k: int) -> int:
    return (n + 2 * (k // 2) - k) // 2 + 1


@ENCODERS.register("none")
def no_encoder(height: int, width: int) -> None:
    """No image encoder (``encoder=none``: runs without a vision student)."""
    return None


@ENCODERS.register("paper_ae")
class PaperAutoencoder(nn.Module):
    """The paper's autoencoder: 3 stride-2 conv layers -> flatten -> linear -> z; a 3-layer MLP decoder.

    Args:
        height, width: image size in pixels (the camera's).
        latent_dim: size of the embedding z.
        channels: output channels of the three conv layers (each halves the image, ReLU after each).
        kernels: their kernel sizes (odd; padding k // 2).
        decoder_hidden: widths of the decoder's two hidden layers (ReLU); its output layer is sigmoid.
    """

    def __init__(self, height: int, width: int, latent_dim: int = 64, channels: tuple[int, ...] = (16, 32, 32),
                 kernels: tuple[int, ...] = (5, 3, 3), decoder_hidden: tuple[int, ...] = (256, 512)) -> None:
        super().__init__()
        if len(channels) != 3 or len(kernels) != 3 or len(decoder_hidden) != 2:
            raise ValueError("paper_ae: channels and kernels need 3 entries, decoder_hidden 2 (3 layers in all)")
        self.height, self.width, self.latent_dim = int(height), int(width), int(latent_dim)
        layers: list[nn.Module] = []
        c_in, h, w = 1, self.height, self.width
        for c, k in zip(channels, kernels):
            layers += [nn.Conv2d(c_in, int(c), int(k), stride=2, padding=int(k) // 2), nn.ReLU()]
            c_in, h, w = int(c), _conv_out(h, int(k)), _conv_out(w, int(k))
        self.feature_shape = (c_in, h, w)
        self.encoder = nn.Sequential(*layers, nn.Flatten(), nn.Linear(c_in * h * w, self.latent_dim))
        h1, h2 = (int(v) for v in decoder_hidden)
        self.decoder = nn.Sequential(nn.Linear(self.latent_dim, h1), nn.ReLU(), nn.Linear(h1, h2), nn.ReLU(),
                                     nn.Linear(h2, self.height * self.width), nn.Sigmoid())

    def decode(self, z: torch.Tensor) -> torch.Tensor:
        """``(N, latent_dim)`` -> ``(N, 1, H, W)`` in ``[0, 1]``."""
        return self.decoder(z).view(-1, 1, self.height, self.width)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.decode(self.encoder(x))

    def loss(self, x: torch.Tensor) -> torch.Tensor:
        """The L2 reconstruction loss (mean squared error per pixel)."""
        return nn.functional.mse_loss(self(x), x)


class _MinPool(nn.Module):
    """``(N, 1, H, W)`` -> ``(N, rows * cols)``: the smallest input of each cell of a ``rows x cols`` grid."""

    def __init__(self, cell_h: int, cell_w: int) -> None:
        super().__init__()
        self.pool = nn.MaxPool2d((cell_h, cell_w))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return -self.pool(-x).flatten(1)


@ENCODERS.register("min_grid")
class MinGrid(nn.Module):
    """The nearest return of each cell of a coarse grid over the image: no weights, nothing to train.

    z is the input's minimum (the nearest surface, as a fraction of the camera's range) over each of ``rows x
    cols`` equal cells, row-major: what the teacher's range rays read, in the student's field of view, where an
    autoencoder's reconstruction loss weighs a near obstacle no more than the far wall behind it.

    Args:
        height, width: image size in pixels (the camera's; each must divide by ``rows``, ``cols``).
        rows, cols: the grid.
    """

    def __init__(self, height: int, width: int, rows: int = 6, cols: int = 8) -> None:
        super().__init__()
        if rows < 1 or cols < 1 or height % rows or width % cols:
            raise ValueError(f"encoder.rows / encoder.cols: {rows} x {cols} cells must divide the camera's "
                             f"{height} x {width} image")
        self.height, self.width, self.rows, self.cols = int(height), int(width), int(rows), int(cols)
        self.latent_dim = self.rows * self.cols
        self.encoder = _MinPool(self.height // self.rows, self.width // self.cols)

    def decode(self, z: torch.Tensor) -> torch.Tensor:
        """``(N, rows * cols)`` -> ``(N, 1, H, W)``: each cell filled with its nearest return."""
        cells = z.view(-1, 1, self.rows, self.cols)
        return cells.repeat_interleave(self.height // self.rows, 2).repeat_interleave(self.width // self.cols, 3)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.decode(self.encoder(x))

    def loss(self, x: torch.Tensor) -> torch.Tensor:
        return nn.functional.mse_loss(self(x), x)


def build_encoder(spec: dict[str, Any], height: int, width: int) -> nn.Module:
    """``{"name": ..., **params}`` (no ``train`` key) -> an untrained encoder entry for ``height x width``."""
    return ENCODERS.build_section(spec, "encoder", height=height, width=width)


def _batches(n: int, batch_size: int, g: torch.Generator | None):
    order = torch.randperm(n, generator=g) if g is not None else torch.arange(n)
    for i in range(0, n, batch_size):
        yield order[i:i + batch_size]


def mean_loss(model: nn.Module, frames: torch.Tensor, max_range: float, batch_size: int = 1024) -> float:
    """Mean per-pixel squared error of ``model`` on ``frames`` (``(N, 1, H, W)`` metres)."""
    model.eval()
    total = 0.0
    with torch.no_grad():
        for idx in _batches(len(frames), batch_size, None):
            x = depth_to_input(frames[idx], max_range)
            total += float(nn.functional.mse_loss(model(x), x, reduction="sum"))
    return total / max(1, frames[:1].numel() * len(frames))


def train_autoencoder(model: nn.Module, frames: np.ndarray, max_range: float, epochs: int = 10,
                      batch_size: int = 256, lr: float = 1e-3, val_fraction: float = 0.1, seed: int = 0,
                      progress: bool = True) -> dict[str, float]:
    """Fit ``model`` to ``frames`` with its L2 loss; the last ``val_fraction`` of the records is held out.

    The held-out tail is later in time than every training frame (records are stored step by step),
    so the held-out error is not inflated by near-duplicate neighbouring frames.

    Args:
        frames: ``(N, 1, H, W)`` z-depth in metres (float16 from a :class:`~pafl.vision.data.FrameStore`).

    Returns:
        ``train_mse`` and ``val_mse`` (per pixel, inputs in [0, 1]), ``val_mse_mean_image`` (the error of
        predicting the training set's mean image: what the autoencoder must beat), and sizes.
    """
    from tqdm import tqdm

    data = torch.from_numpy(np.ascontiguousarray(frames))
    n_val = max(1, int(round(val_fraction * len(data)))) if len(data) > 1 else 0
    train, val = data[: len(data) - n_val], data[len(data) - n_val:]
    g = torch.Generator().manual_seed(seed)
    params = [p for p in model.parameters() if p.requires_grad]
    opt = torch.optim.Adam(params, lr=lr) if params else None
    epochs = epochs if params else 0  # an encoder without weights (min_grid) has nothing to fit
    bar = tqdm(total=epochs, desc="autoencoder", disable=not progress, leave=False)
    for _ in range(epochs):
        model.train()
        for idx in _batches(len(train), batch_size, g):
            loss = model.loss(depth_to_input(train[idx], max_range))
            opt.zero_grad()
            loss.backward()
            opt.step()
        bar.update(1)
        bar.set_postfix(loss=f"{float(loss.detach()):.4f}")
    bar.close()
    mean_img = depth_to_input(train, max_range).mean(0, keepdim=True)
    val_x = depth_to_input(val, max_range)
    return {"train_mse": mean_loss(model, train, max_range), "val_mse": mean_loss(model, val, max_range),
            "val_mse_mean_image": float(((val_x - mean_img) ** 2).mean()), "train_frames": len(train),
            "val_frames": len(val), "epochs": epochs}


def reconstruction_png(model: nn.Module, frames: np.ndarray, max_range: float, path: str | Path,
                       count: int = 6) -> Path:
    """A PNG of ``count`` frames (top row) beside their reconstructions (bottom row), in metres."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    idx = np.linspace(0, len(frames) - 1, min(count, len(frames))).astype(int)
    x = depth_to_input(torch.from_numpy(np.ascontiguousarray(frames[idx])), max_range)
    model.eval()
    with torch.no_grad():
        rec = model(x)
    fig, axes = plt.subplots(2, len(idx), figsize=(2.2 * len(idx), 3.6), squeeze=False)
    for j in range(len(idx)):
        for row, img in enumerate((x[j, 0], rec[j, 0])):
            ax = axes[row, j]
            im = ax.imshow(img.numpy() * max_range, cmap="viridis", vmin=0.0, vmax=max_range)
            ax.set_xticks([])
            ax.set_yticks([])
        axes[0, j].set_title(f"frame {idx[j]}", fontsize=8)
    axes[0, 0].set_ylabel("depth")
    axes[1, 0].set_ylabel("reconstruction")
    fig.colorbar(im, ax=axes, shrink=0.8, label="z-depth [m]")
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def frozen_encoder(model: nn.Module) -> nn.Module:
    """A frozen copy of the model's ``encoder`` (eval mode, no gradients)."""
    enc = copy.deepcopy(model.encoder).eval()
    for p in enc.parameters():
        p.requires_grad_(False)
    return enc
