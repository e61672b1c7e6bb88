"""A short GIF of one evaluated flight: the top view with the world, the guiding path and the vehicle's track so
far, and, when depth frames are given (a vision student's camera), the depth image beside it.

The world is drawn once with Matplotlib (the same drawing as the PNG plots, :mod:`pafl.eval.plots`); each frame
then draws only the track onto that image with Pillow, so a GIF takes a fraction of a second rather than one
full Matplotlib render per frame. GIF rather than MP4: Pillow (a Matplotlib dependency) writes it without
ffmpeg, and wandb shows it as a video (``wandb.Video(path)``).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image, ImageDraw  # noqa: E402

from pafl.eval.plots import _draw_top, _side_axis  # noqa: E402  (the same world drawing as the PNG plots)
from pafl.worlds.world import Case, World  # noqa: E402

MAX_FRAMES = 60  # a flight is subsampled to at most this many frames
FPS = 15
SIZE_PX = 420  # the top view's longer side
TRACK = (31, 119, 180)  # matplotlib's tab:blue


def flight_gif(world: World, case: Case, pos: np.ndarray, out: str | Path, path: np.ndarray | None = None,
               depth: np.ndarray | None = None, max_range: float | None = None, title: str = "") -> Path:
    """Write ``out`` (.gif) and return it.

    Args:
        world, case: what is drawn (obstacles, start, goal).
        pos: ``(T, 3)`` positions of the flight, m.
        path: guiding-path vertices ``(K, 3)``, or None.
        depth: ``(T, H, W)`` depth frames, m, one per position (a student's camera), or None.
        max_range: the camera's range, m (the colour scale of ``depth``; default: the frames' maximum).
    """
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    frames = np.unique(np.linspace(0, len(pos) - 1, min(MAX_FRAMES, len(pos))).round().astype(int))
    background, to_px = _top_view(world, case, path, title)
    px = to_px(np.asarray(pos)[:, :2])
    panel = None
    if depth is not None:
        cmap, vmax = plt.get_cmap("magma_r"), float(max_range or np.max(depth))
        h = background.height
        w = int(round(h * depth.shape[-1] / depth.shape[-2]))
        panel = [Image.fromarray((cmap(np.clip(d / vmax, 0, 1))[..., :3] * 255).astype(np.uint8)).resize(
            (w, h), Image.NEAREST) for d in depth]
    images = []
    for i in frames:
        im = background.copy()
        draw = ImageDraw.Draw(im)
        if i > 0:
            draw.line([tuple(p) for p in px[: i + 1]], fill=TRACK, width=3)
        x, y = px[i]
        draw.ellipse((x - 5, y - 5, x + 5, y + 5), fill=TRACK)
        if panel is not None:
            both = Image.new("RGB", (im.width + panel[i].width, im.height), "white")
            both.paste(im, (0, 0))
            both.paste(panel[i], (im.width, 0))
            im = both
        images.append(im)
    palette = images[-1].quantize(colors=255)  # one palette, from the last frame (the whole track, depth included)
    images = [im.quantize(palette=palette, dither=Image.Dither.NONE) for im in images]
    images[0].save(out, save_all=True, append_images=images[1:], duration=int(1000 / FPS), loop=0)
    return out


def _top_view(world: World, case: Case, path: np.ndarray | None, title: str):
    """The static top view as an RGB image, and the map from world x-y (m) to its pixels."""
    lo, hi = np.array(world.bounds_min), np.array(world.bounds_max)
    span = hi[:2] - lo[:2]
    dpi = 100
    scale = SIZE_PX / dpi / max(span)
    fig = plt.figure(figsize=(span[0] * scale, span[1] * scale), dpi=dpi)
    ax = fig.add_axes((0, 0, 1, 1))
    _draw_top(ax, world, _side_axis(case))
    if path is not None:
        ax.plot(path[:, 0], path[:, 1], "--", color="0.4", linewidth=0.8)
    ax.plot(*case.start[:2], "o", color="tab:green")
    ax.plot(*case.goal[:2], "*", color="tab:red", markersize=10)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_axis_off()
    if title:
        ax.text(0.01, 0.99, title, transform=ax.transAxes, va="top", fontsize=7)
    fig.canvas.draw()
    image = Image.fromarray(np.asarray(fig.canvas.buffer_rgba())[..., :3].copy())
    height = image.height
    transform = ax.transData

    def to_px(xy: np.ndarray) -> np.ndarray:
        d = transform.transform(xy)
        return np.stack((d[:, 0], height - d[:, 1]), axis=-1)

    plt.close(fig)
    return image, to_px
