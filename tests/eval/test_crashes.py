"""What a crash hit and whether the camera saw it: hand-built worlds, hand-placed vehicles."""

from __future__ import annotations

import math
from types import SimpleNamespace

import pytest
import torch

from pafl.eval import crashes
from pafl.eval.flights import Flight
from pafl.math3d import quat_from_yaw
from pafl.sensors.camera import CameraConfig
from pafl.worlds.world import world_from_spec

SPEC = {"name": "crash_test", "bounds": {"min": [-5, -5, 0], "max": [5, 5, 3]},
        "obstacles": {"cylinders": [[2.0, 0.0, 0.2, 0.0, 3.0]],
                      "boxes": [{"name": "desk", "center": [0, 3, 0.375], "size": [1.6, 0.8, 0.75], "yaw_deg": 90.0},
                                {"name": "wall", "center": [-4, 0, 1.5], "size": [0.2, 6.0, 3.0], "yaw_deg": 0.0},
                                {"name": "floor", "center": [0, 0, -0.05], "size": [10, 10, 0.1], "yaw_deg": 0.0}]},
        "cases": [{"start": [-3, -3, 1.5], "goal": [3, -3, 1.5]}]}


@pytest.fixture(scope="module")
def world():
    return world_from_spec(SPEC, "test")


def test_the_nearest_primitive_and_its_name(world):
    g = world.geometry
    kind, row, d = g.nearest_primitive(torch.tensor([1.7, 0.0, 1.0]))
    assert (kind, row) == ("cylinder", 0) and d == pytest.approx(0.1, abs=1e-5)
    assert crashes.shape_name(world, kind, row) == "cylinder r 0.2 m"
    names = [crashes.shape_name(world, *g.nearest_primitive(torch.tensor(p))[:2])
             for p in ([0.0, 2.3, 0.5], [-3.8, 0.0, 1.5], [0.0, -1.0, 0.1])]
    assert names == ["box 1.6 x 0.8 x 0.75 m", "wall", "floor or roof"]  # the desk is yawed 90 deg: its 0.8 m along x


def test_the_camera_sees_inside_its_image_and_range_only():
    cam = CameraConfig(width=64, height=48, vfov_deg=70.0, max_range=10.0, mount_pitch_deg=0.0)
    half_h = math.radians(cam.hfov_deg / 2)
    pts = torch.tensor([[5.0, 0.0, 0.0], [-5.0, 0.0, 0.0], [11.0, 0.0, 0.0],
                        [5.0, 5.0 * math.tan(half_h - 0.02), 0.0], [5.0, 5.0 * math.tan(half_h + 0.02), 0.0],
                        [5.0, 0.0, 5.0 * math.tan(math.radians(34.0))], [5.0, 0.0, 5.0 * math.tan(math.radians(36.0))]])
    assert cam.sees(pts).tolist() == [True, False, False, True, False, True, False]


def test_a_camera_tilted_up_sees_less_below(world):
    cam = CameraConfig(width=64, height=48, vfov_deg=70.0, max_range=10.0, mount_pitch_deg=15.0)
    pos, q = torch.tensor([0.0, 0.0, 1.5]), quat_from_yaw(torch.tensor([0.0]))[0]
    below = lambda deg: torch.tensor([4.0, 0.0, 1.5 - 4.0 * math.tan(math.radians(deg))])  # noqa: E731
    assert crashes.in_view(cam, pos, q, below(18.0)) and not crashes.in_view(cam, pos, q, below(22.0))


def _flight(yaw: float, start: list[float], end: list[float], steps: int = 30) -> Flight:
    pos = torch.stack([torch.linspace(a, b, steps) for a, b in zip(start, end)], dim=1)
    return Flight(success=False, outcome="crash", time_s=steps * 0.02, pos=pos, vel=torch.zeros(steps, 3),
                  quat=quat_from_yaw(torch.full((steps,), yaw)))


def test_a_crash_seen_ahead_and_one_from_the_side(world):
    bank = SimpleNamespace(layouts=[world], case_layout=[0])
    cam = CameraConfig(width=64, height=48, vfov_deg=70.0, max_range=10.0, mount_pitch_deg=0.0)
    ahead = _flight(0.0, [0.0, 0.0, 1.0], [1.7, 0.0, 1.0])  # nose on to the column
    side = _flight(0.0, [2.0, -1.5, 1.0], [2.0, -0.3, 1.0])  # sliding along +y into it, nose along +x: beside it
    done = Flight(success=True, outcome="success", time_s=1.0, pos=torch.zeros(2, 3), vel=torch.zeros(2, 3),
                  quat=quat_from_yaw(torch.zeros(2)))
    found = crashes.find_crashes([ahead, done, side], torch.tensor([0, 0, 0]), bank, cam)
    assert [c.flight for c in found] == [0, 2] and {c.surface for c in found} == {"cylinder r 0.2 m"}
    assert found[0].seen == {5: True, 15: True, 25: True} and found[1].seen == {5: False, 15: False, 25: False}
    s = crashes.summary(found, flights=3, dt=0.02)
    assert s["crashes"] == 2 and s["surfaces"] == {"cylinder r 0.2 m": 2}
    assert [(r["s"], r["share"]) for r in s["in_view_before"]] == [(0.1, 0.5), (0.3, 0.5), (0.5, 0.5)]
    assert "| cylinder r 0.2 m | 2 |" in crashes.markdown(s, "t") and "| 0.3 s (15 steps) | 50 % |" in \
        crashes.markdown(s, "t")


def test_flights_without_attitude_are_refused(world):
    f = _flight(0.0, [0.0, 0.0, 1.0], [1.7, 0.0, 1.0])
    f.quat = None
    with pytest.raises(ValueError, match="no attitude"):
        crashes.find_crashes([f], torch.tensor([0]), SimpleNamespace(layouts=[world], case_layout=[0]),
                             CameraConfig())
