"""``pafl-bench --only depth``: depth frames/s of the numba kernel, the torch reference and PyBullet.

The scene is a shipped world (``--world``, Columns by default), the camera the default
:class:`~pafl.sensors.depth.CameraConfig` (64 x 48), the poses ``min(--num-envs, 256)`` random
vehicles in free space. PyBullet renders the same primitives (annuli left out: PyBullet has no such
shape) with ``getCameraImage`` (ER_TINY_RENDERER, DIRECT), one frame per pose, which is also the
outside oracle of ``tests/sensors/test_depth_pybullet.py`` (:func:`pybullet_scene`,
:func:`pybullet_depth`).
"""

from __future__ import annotations

import math

import numpy as np
import torch

from pafl.bench import BenchArgs, emit, median_rate
from pafl.geometry import Geometry
from pafl.math3d import quat_mul
from pafl.registry import BENCHMARKS
from pafl.sensors.depth import CameraConfig, DepthCamera, camera_pose

BENCH_ENVS = 256  # the reference batch
CLEARANCE = 0.3  # m, bench poses keep at least this from every obstacle
TILT = math.radians(15.0)  # rad, bench poses' roll and pitch are uniform in [-TILT, TILT]
TORCH_THREADS = 1  # the torch reference is timed single-threaded: beside a busy process, 2 threads ran ~10x slower
PB_NEAR = 0.05  # m, PyBullet's near plane (depth-buffer precision falls as far / near grows)
PB_SHIFT = (1.0, 1.0)  # half pixels: TinyRenderer samples pixel (i, j) at (u, v) = (j, i + 1), moved to the centre


def bench_poses(world, n: int, generator: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
    """``n`` vehicle poses in the world's free space: ``pos (n, 3)``, ``quat (n, 4)`` (tilted, any yaw)."""
    lo = torch.tensor(world.bounds_min) + 0.5
    hi = torch.tensor(world.bounds_max) - 0.5
    pos = torch.empty(0, 3)
    while len(pos) < n:
        p = lo + (hi - lo) * torch.rand(4 * n, 3, generator=generator)
        pos = torch.cat((pos, p[world.geometry.sdf(p) > CLEARANCE]))
    yaw, pitch, roll = (a * torch.rand(n, generator=generator) - 0.5 * a for a in (2 * math.pi, 2 * TILT, 2 * TILT))
    half = lambda ang, axis: torch.stack([torch.cos(0.5 * ang)] + [torch.sin(0.5 * ang) * (k == axis)  # noqa: E731
                                                                   for k in range(3)], -1)
    return pos[:n].contiguous(), quat_mul(quat_mul(half(yaw, 2), half(pitch, 1)), half(roll, 0))


# ---------------------------------------------------------------------- PyBullet, the outside oracle
def pybullet_scene(geometry: Geometry, client: int) -> int:
    """Add cylinders (GEOM_CYLINDER) and yawed boxes (GEOM_BOX) as static visual bodies; annuli are skipped.

    Returns:
        The number of bodies added.
    """
    import pybullet as p

    count = 0
    for cx, cy, r, z0, z1 in geometry.cylinders.tolist():
        vis = p.createVisualShape(p.GEOM_CYLINDER, radius=r, length=z1 - z0, physicsClientId=client)
        p.createMultiBody(0.0, -1, vis, [cx, cy, 0.5 * (z0 + z1)], physicsClientId=client)
        count += 1
    for c, h, yaw in zip(geometry.box_center.tolist(), geometry.box_half.tolist(), geometry.box_yaw.tolist()):
        vis = p.createVisualShape(p.GEOM_BOX, halfExtents=h, physicsClientId=client)
        p.createMultiBody(0.0, -1, vis, c, p.getQuaternionFromEuler([0.0, 0.0, yaw]), physicsClientId=client)
        count += 1
    return count


def pybullet_depth(client: int, cam: CameraConfig, origin_w: torch.Tensor, rot_wc: torch.Tensor,
                   segmentation: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
    """One PyBullet frame (ER_TINY_RENDERER) as z-depth.

    Args:
        client: a PyBullet client holding the scene.
        cam: intrinsics; PyBullet's far plane is put beyond ``max_range`` (the corner ray's reach).
        origin_w: ``(3,)`` camera centre; rot_wc: ``(3, 3)`` camera -> world (columns: optical axis, left, up).
        segmentation: also return the mask of pixels that saw a body.

    Returns:
        ``(H, W)`` z-depth in metres (row 0 at the top; background reads the far plane) and the
        ``(H, W)`` bool mask of pixels that saw a body (None without ``segmentation``).
    """
    import pybullet as p

    far = cam.cull_radius() + 1.0
    eye = origin_w.tolist()
    view = p.computeViewMatrix(eye, (origin_w + rot_wc[:, 0]).tolist(), rot_wc[:, 2].tolist(), physicsClientId=client)
    proj = list(p.computeProjectionMatrixFOV(cam.vfov_deg, cam.width / cam.height, PB_NEAR, far,
                                             physicsClientId=client))
    proj[8], proj[9] = PB_SHIFT[0] / cam.width, PB_SHIFT[1] / cam.height  # P[0][2], P[1][2]: 1/W = half a pixel
    flags = 0 if segmentation else p.ER_NO_SEGMENTATION_MASK
    _, _, _, zbuf, seg = p.getCameraImage(cam.width, cam.height, view, proj, renderer=p.ER_TINY_RENDERER,
                                          flags=flags, physicsClientId=client)
    zbuf = np.asarray(zbuf, dtype=np.float64).reshape(cam.height, cam.width)
    depth = far * PB_NEAR / (far - (far - PB_NEAR) * zbuf)  # OpenGL depth buffer -> eye-space z
    mask = np.asarray(seg).reshape(cam.height, cam.width) >= 0 if segmentation else None
    return depth, mask


@BENCHMARKS.register("depth")
def bench_depth(args: BenchArgs) -> None:
    """Frames/s at 64 x 48: numba (PAFL_NUMBA_THREADS), torch, PyBullet TinyRenderer, and numba / PyBullet."""
    import numba as nb

    from pafl.worlds.world import load_world

    n = min(args.num_envs, BENCH_ENVS)
    world = load_world(args.world)
    cam = CameraConfig()
    pos, quat = bench_poses(world, n, torch.Generator().manual_seed(0))
    common = {"world": args.world, "num_envs": n, "width": cam.width, "height": cam.height}
    fast = DepthCamera(world.geometry, cam, backend="numba")
    rate_nb, runs = median_rate(lambda: fast.render(pos, quat, noise=False), n, args.steps, args.repeats)
    emit("depth_numba_frames_per_s", rate_nb, "frames/s", **common, numba_threads=nb.get_num_threads(),
         runs=[round(r) for r in runs])
    ref = DepthCamera(world.geometry, cam, backend="torch")
    threads = torch.get_num_threads()
    torch.set_num_threads(TORCH_THREADS)
    try:
        rate, runs = median_rate(lambda: ref.render(pos, quat, noise=False), n, 1, min(args.repeats, 3))
    finally:
        torch.set_num_threads(threads)
    emit("depth_torch_frames_per_s", rate, "frames/s", **common, torch_threads=TORCH_THREADS,
         runs=[round(r) for r in runs])
    try:
        import pybullet as p
    except ImportError:
        print("# depth: pybullet is not installed, its renderer is not measured", flush=True)
        return
    client = p.connect(p.DIRECT)
    try:
        bodies = pybullet_scene(world.geometry, client)
        origin, rot = camera_pose(cam, pos, quat)

        def frames() -> None:
            for k in range(n):
                pybullet_depth(client, cam, origin[k], rot[k], segmentation=False)

        rate_pb, runs = median_rate(frames, n, 1, args.repeats)
    finally:
        p.disconnect(client)
    emit("depth_pybullet_frames_per_s", rate_pb, "frames/s", **common, renderer="ER_TINY_RENDERER",
         bodies=bodies, runs=[round(r) for r in runs])
    emit("depth_numba_over_pybullet", rate_nb / rate_pb, "x", **common, numba_threads=nb.get_num_threads())
