"""A strip of what a vision student saw and did: depth frames of one flight with its actions beneath.

``pafl-eval <student> --depth-strip`` (and ``make demo``) writes ``<out>/<world>_case<c>_depth_strip.png``: the
student flies one episode of the case from the evaluation's first start (:func:`pafl.eval.flights.fly_case`,
the same flight as the evaluation's run 0) and every k-th frame it acted on is drawn with the time and the
action it chose (collective thrust and body-rate commands, in the env's normalised [-1, 1] units).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import torch

ACTION_NAMES = ("thrust", "ωx", "ωy", "ωz")


class _Recording:
    """A policy that flies ``actor`` and keeps vehicle 0's depth frame and action at every step."""

    def __init__(self, actor) -> None:
        self.actor = actor
        self.frames: list[torch.Tensor] = []
        self.actions: list[torch.Tensor] = []

    def __call__(self, obs) -> torch.Tensor:
        action = self.actor(obs)
        self.frames.append(obs["depth"][0, 0].detach().cpu().clone())
        self.actions.append(action[0].detach().cpu().clamp(-1.0, 1.0).clone())
        return action

    def reset(self, done: torch.Tensor | None = None) -> None:
        reset = getattr(self.actor, "reset", None)
        if reset is not None:
            reset(done)


def depth_strip(cfg: dict[str, Any], checkpoint: str | Path, out_dir: str | Path, case: int = 0,
                frames: int = 8) -> Path:
    """Fly the student ``checkpoint`` once on ``case`` and write ``frames`` of its depth images with actions.

    Returns the PNG's path. The figure's title gives the flight's outcome and time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from pafl.eval.flights import evaluation_env, fly_case
    from pafl.experiment import build_world
    from pafl.vision.student import student_policy_loader

    if frames < 1:
        raise ValueError(f"depth strip: frames must be >= 1 (got {frames})")
    world = build_world(cfg, str(cfg["device"]))
    env = evaluation_env(cfg, case, 1, world=world)
    rec = _Recording(student_policy_loader(cfg, checkpoint, env))
    flight = fly_case(env, rec)[0]
    max_range = float(env.sensor.cam.max_range)
    idx = torch.linspace(0, len(rec.frames) - 1, min(frames, len(rec.frames))).round().long().unique().tolist()
    fig, axes = plt.subplots(1, len(idx), figsize=(2.3 * len(idx), 2.9), squeeze=False)
    for ax, i in zip(axes[0], idx):
        im = ax.imshow(rec.frames[i].numpy(), cmap="viridis", vmin=0.0, vmax=max_range)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_title(f"t = {i * env.dt:.2f} s", fontsize=9)
        a = rec.actions[i].tolist()
        ax.set_xlabel("\n".join(f"{n} {v:+.2f}" for n, v in zip(ACTION_NAMES, a)), fontsize=7, family="monospace")
    fig.suptitle(f"{world.name} {world.case(case).name}: what the student saw and did "
                 f"({flight.outcome}, {flight.time_s:.2f} s)", fontsize=10)
    fig.colorbar(im, ax=axes, shrink=0.8, label="z-depth [m]")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{world.name}_case{case}_depth_strip.png"
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path
