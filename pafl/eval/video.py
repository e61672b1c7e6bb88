"""A short GIF of one evaluated flight: the top view with the world, the guiding path and the vehicle's track so
far, and, when depth frames are given (a vision student's camera), the depth image beside it.

GIF rather than MP4: Pillow (a Matplotlib dependency) writes it, no ffmpeg is needed, and wandb shows it as a
video (``wandb.Video(path)``).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402

from pafl.eval.plots import _draw_top, _side_axis  # noqa: E402  (the same world drawing as the PNG plots)
from pafl.worlds.world import Case, World  # noqa: E402

MAX_FRAMES = 60  # a flight is subsampled to at most this many frames (a few seconds at FPS)
FPS = 15


def flight_gif(world: World, case: Case, pos: np.ndarray, out: str | Path, path: np.ndarray | None = None,
               depth: np.ndarray | None = None, max_range: float | None = None, title: str = "") -> Path:
    """Write ``out`` (.gif) and return it.

    Args:
        world, case: what is drawn (obstacles, start, goal).
        pos: ``(T, 3)`` positions of the flight, m.
        path: guiding-path vertices ``(K, 3)``, or None.
        depth: ``(T, H, W)`` depth frames, m, one per position (a student's camera), or None.
        max_range: the camera's range, m (the colour scale of ``depth``).
    """
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    frames = np.unique(np.linspace(0, len(pos) - 1, min(MAX_FRAMES, len(pos))).round().astype(int))
    lo, hi = np.array(world.bounds_min), np.array(world.bounds_max)
    span = hi[:2] - lo[:2]
    panels = 2 if depth is not None else 1
    fig, axes = plt.subplots(1, panels, figsize=(5.0 * panels, 5.0 * max(0.5, min(2.0, span[1] / span[0]))))
    ax = axes[0] if panels == 2 else axes
    _draw_top(ax, world, _side_axis(case))
    if path is not None:
        ax.plot(path[:, 0], path[:, 1], "--", color="0.4", linewidth=0.8)
    ax.plot(*case.start[:2], "o", color="tab:green")
    ax.plot(*case.goal[:2], "*", color="tab:red", markersize=10)
    track, = ax.plot([], [], color="tab:blue", linewidth=1.5)
    head, = ax.plot([], [], "o", color="tab:blue")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_title(title or world.name, fontsize=9)
    image = None
    if depth is not None:
        image = axes[1].imshow(depth[0], cmap="magma_r", vmin=0.0, vmax=max_range or float(depth.max()))
        axes[1].set_title("depth camera [m]", fontsize=9)
        axes[1].axis("off")
        fig.colorbar(image, ax=axes[1], fraction=0.04)
    fig.tight_layout()

    def draw(k: int):
        i = frames[k]
        track.set_data(pos[: i + 1, 0], pos[: i + 1, 1])
        head.set_data([pos[i, 0]], [pos[i, 1]])
        if image is not None:
            image.set_data(depth[i])
        return (track, head) if image is None else (track, head, image)

    FuncAnimation(fig, draw, frames=len(frames), blit=False).save(out, writer=PillowWriter(fps=FPS))
    plt.close(fig)
    return out
