"""Trajectory plots: two PNGs per call, for a simple and a two-storey world."""

import numpy as np
import pytest
import torch

from pafl.eval.plots import plot_trajectories
from tests.helpers import shipped_world


@pytest.mark.parametrize("name", ["columns", "racing_mw"])
def test_writes_top_and_side_png(tmp_path, name):
    world = shipped_world(name)
    case = world.case(0)
    pts = np.array([case.start, *case.waypoints, case.goal])
    legs = [np.linspace(a, b, 20, endpoint=False) for a, b in zip(pts[:-1], pts[1:], strict=True)]
    pos = np.concatenate([*legs, pts[-1:]])
    vel = np.gradient(pos, 0.02, axis=0)
    trajs = [{"pos": pos, "vel": vel, "success": True},
             {"pos": torch.tensor(pos[: len(pos) // 2] + 0.2), "vel": None, "success": False},
             torch.tensor(pos)]
    top, side = plot_trajectories(world, trajs, path=pts, title=f"{name} test",
                                  out_png_prefix=str(tmp_path / f"{name}_case0"))
    for f in (top, side):
        assert f.is_file() and f.suffix == ".png" and f.stat().st_size > 20_000
    assert top != side
