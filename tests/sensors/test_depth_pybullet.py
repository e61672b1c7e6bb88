"""Outside check: PyBullet's TinyRenderer sees the same depth as pafl's ray caster.

The same primitives are built in PyBullet (cylinders as GEOM_CYLINDER, yawed boxes as GEOM_BOX;
annuli are left out on both sides, PyBullet has no such shape) and the same camera pose is rendered
with ``getCameraImage`` (DIRECT, ER_TINY_RENDERER); its depth buffer is linearised to z-depth
(:func:`pafl.sensors.bench_depth.pybullet_depth`). On pixels both see, the median difference must
stay within the issue's 2 cm; tessellated cylinders and sub-pixel edge rules make the tail wider.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from pafl.geometry import Geometry
from pafl.math3d import quat_from_yaw
from pafl.sensors import CameraConfig, DepthCamera, camera_pose
from pafl.sensors.bench_depth import bench_poses, pybullet_depth, pybullet_scene
from pafl.worlds.world import geometry_from_lists
from tests.helpers import shipped_world

p = pytest.importorskip("pybullet")
pytestmark = pytest.mark.pybullet
MEDIAN_BAR = 0.02  # m, the bar on pixels both renderers see


def _without_annuli(g: Geometry) -> Geometry:
    return Geometry(g.cylinders, g.box_center, g.box_half, g.box_yaw, g.annuli[:0])


def _compare(geometry: Geometry, pos: torch.Tensor, quat: torch.Tensor, cam: CameraConfig):
    """Per pose: (|pafl - PyBullet| on pixels both see, fraction of pixels whose hit status differs)."""
    ours = DepthCamera(geometry, cam).render(pos, quat).numpy()
    origin, rot = camera_pose(cam, pos, quat)
    client = p.connect(p.DIRECT)
    try:
        pybullet_scene(geometry, client)
        out = []
        for k in range(len(pos)):
            z, seen = pybullet_depth(client, cam, origin[k], rot[k])
            seen &= z < cam.max_range
            mine = ours[k] < cam.max_range
            out.append((np.abs(z - ours[k])[seen & mine], float(np.mean(seen != mine))))
        return out
    finally:
        p.disconnect(client)


@pytest.mark.parametrize("world_name", ["columns", "racing"])
def test_pybullet_renderer_agrees_on_shipped_worlds(world_name):
    world = shipped_world(world_name)
    pos, quat = bench_poses(world, 6, torch.Generator().manual_seed(1))
    starts = torch.tensor([c.start for c in world.cases])
    pos = torch.cat((pos, starts))
    quat = torch.cat((quat, quat_from_yaw(torch.tensor([c.start_yaw for c in world.cases]))))
    cam = CameraConfig(mount_pitch_deg=10.0, mount_pos=(0.05, 0.0, 0.03))
    rows = _compare(_without_annuli(world.geometry), pos, quat, cam)
    diffs = np.concatenate([d for d, _ in rows])
    assert len(diffs) > 0.3 * len(pos) * cam.width * cam.height
    assert np.median(diffs) <= MEDIAN_BAR
    assert np.percentile(diffs, 90) <= 0.05  # tessellation of the 0.1 m columns, a few edge pixels
    assert max(m for _, m in rows) < 0.01  # hit masks differ on under 1 % of pixels per frame


def test_pybullet_renderer_agrees_on_yawed_boxes_and_caps():
    boxes = [[4.0, 0.5, 0.0, 0.3, 1.0, 0.8, 0.6], [7.0, -2.0, 1.0, 0.5, 0.5, 2.0, -0.9],
             [0.0, 0.0, -1.0, 20.0, 20.0, 0.05, 0.0]]
    cyl = [[5.0, 2.5, 0.6, -1.0, 0.4], [3.0, -1.5, 0.3, -1.0, 1.5]]
    g = geometry_from_lists(cyl, boxes, [])
    pos = torch.tensor([[0.0, 0.0, 0.5], [1.0, 1.0, 1.5], [-1.0, -2.0, 0.2]])
    quat = quat_from_yaw(torch.tensor([0.0, -0.4, 0.5]))
    for square in (False, True):
        cam = CameraConfig(width=48 if square else 64, height=48, vfov_deg=70.0, mount_pitch_deg=-15.0)
        rows = _compare(g, pos, quat, cam)
        diffs = np.concatenate([d for d, _ in rows])
        assert np.median(diffs) <= MEDIAN_BAR and len(diffs) > 1000
        assert max(m for _, m in rows) < 0.01
