"""Depth camera: hand-computed images per primitive and mount, attitude, numba == torch, noise, config."""

from __future__ import annotations

import math

import pytest
import torch

from pafl.math3d import quat_from_yaw
from pafl.registry import SENSORS
from pafl.sensors import CameraConfig, DepthCamera, camera_pose
from pafl.sensors.bench_depth import bench_poses
from pafl.sensors.depth_fast import FastScene, render_numba
from pafl.sensors.depth_torch import render_torch
from pafl.worlds.world import geometry_from_lists
from tests.helpers import composed, shipped_world

BACKENDS = ["numba", "torch"]
IDENTITY = torch.tensor([[1.0, 0.0, 0.0, 0.0]])
ORIGIN = torch.zeros(1, 3)


def _render(backend, cyl=(), boxes=(), ann=(), pos=ORIGIN, quat=IDENTITY, **cam) -> torch.Tensor:
    g = geometry_from_lists(list(cyl), list(boxes), list(ann))
    return DepthCamera(g, CameraConfig(**cam), backend=backend).render(pos, quat)


def _roll(angle: float) -> torch.Tensor:
    h = 0.5 * angle
    return torch.tensor([[math.cos(h), math.sin(h), 0.0, 0.0]])


WALL = [5.0, 0.0, 0.0, 0.1, 5.0, 5.0, 0.0]  # box rows: cx, cy, cz, hx, hy, hz, yaw; near face at x = 4.9


# ---------------------------------------------------------------------- hand-computed images
@pytest.mark.parametrize("backend", BACKENDS)
def test_fronto_parallel_wall_reads_constant_z_depth(backend):
    d = _render(backend, boxes=[WALL])
    assert d.shape == (1, 48, 64) and d.dtype == torch.float32
    assert d[0, 24, 32].item() == pytest.approx(5.0 - 0.1, abs=1e-5)  # 5 m minus the half thickness
    assert torch.allclose(d, torch.full_like(d, 4.9), atol=1e-5)  # z-depth, not ray length


@pytest.mark.parametrize("backend", BACKENDS)
def test_yawed_wall_z_depth_is_a_plane(backend):
    # wall yawed by 30 deg, its near face passing through (4, 0, 0): z-depth along the pixel ray
    # (1, a, b) solves cos30 (t - 4) + sin30 (a t) = 0
    yaw = math.radians(30.0)
    c = [4.0 + 0.1 * math.cos(yaw), 0.1 * math.sin(yaw), 0.0]
    d = _render(backend, boxes=[[*c, 0.1, 20.0, 20.0, yaw]])
    a, _ = CameraConfig().pixel_slopes()
    want = 4.0 * math.cos(yaw) / (math.cos(yaw) + a * math.sin(yaw))
    assert torch.allclose(d[0], want.expand(48, 64), atol=1e-4)


@pytest.mark.parametrize("backend", BACKENDS)
def test_cylinder_silhouette_and_depth(backend):
    r, dist = 1.0, 2.0  # axis 2 m ahead: tangent rays at atan(r / sqrt(d^2 - r^2)) = asin(r / d) = 30 deg
    d = _render(backend, cyl=[[dist, 0.0, r, -5.0, 5.0]])
    a, _ = CameraConfig().pixel_slopes(dtype=torch.float64)
    half = math.atan(r / math.sqrt(dist * dist - r * r))
    assert half == pytest.approx(math.asin(r / dist))
    hit = d[0, 24] < 10.0
    assert torch.equal(hit, a.atan().abs() < half)
    assert hit.sum().item() == 40  # a flat plate's 2 atan(r / d) would give 34 columns here
    t = (dist - torch.sqrt((1 + a * a) * r * r - (dist * a) ** 2)) / (1 + a * a)  # (t - d)^2 + (a t)^2 = r^2
    assert torch.allclose(d[0, 24][hit].double(), t[hit], atol=1e-5)
    assert torch.allclose(d[0, :, 31], d[0, 24, 31].expand(48), atol=1e-6)  # a vertical wall: same along a column


@pytest.mark.parametrize("backend", BACKENDS)
def test_cylinder_caps_are_seen_from_above(backend):
    # looking straight down (pitch the vehicle 90 deg nose down) onto a cylinder top 2 m below
    q = torch.tensor([[math.cos(math.pi / 4), 0.0, math.sin(math.pi / 4), 0.0]])
    d = _render(backend, cyl=[[0.0, 0.0, 3.0, -10.0, -2.0]], quat=q)
    assert torch.allclose(d, torch.full_like(d, 2.0), atol=1e-5)


@pytest.mark.parametrize("backend", BACKENDS)
def test_pitch_and_position_of_the_mount(backend):
    th = math.radians(20.0)
    big_wall = [5.0, 0.0, 0.0, 0.1, 20.0, 20.0, 0.0]
    d = _render(backend, boxes=[big_wall], mount_pitch_deg=20.0, mount_pos=(0.2, 0.0, 0.0))
    _, b = CameraConfig().pixel_slopes()
    # ray (1, a, b) in a camera pitched up by th has world x component cos th - b sin th
    want = (4.9 - 0.2) / (math.cos(th) - b * math.sin(th))
    assert torch.allclose(d[0], want[:, None].expand(48, 64), atol=1e-4)
    target = [[5.0, 0.0, 5.0 * math.tan(th), 0.1, 0.2, 0.2, 0.0]]  # a block 20 deg above the horizon
    up = _render(backend, boxes=target, mount_pitch_deg=20.0)
    level = _render(backend, boxes=target)
    assert torch.allclose(up[0, 23:25, 31:33], 4.9 / (math.cos(th) - b[23:25, None] * math.sin(th)), atol=1e-4)
    assert (level[0, 23:25, 31:33] == 10.0).all()


@pytest.mark.parametrize("backend", BACKENDS)
def test_annulus_centre_looks_through_the_hole(backend):
    ring = [5.0, 0.0, 0.0, 0.0, 0.75, 1.0, 0.015]  # normal along x, faces at 5 -+ 0.015
    back = [8.1, 0.0, 0.0, 0.1, 5.0, 5.0, 0.0]  # a wall behind, face at 8
    d = _render(backend, boxes=[back], ann=[ring])
    assert torch.allclose(d[0, 23:25, 31:33], torch.full((2, 2), 8.0), atol=1e-5)
    # column 25: ray slope 6.5 / f, at 4.985 m it is 0.95 m off the axis, on the ring
    assert d[0, 24, 25].item() == pytest.approx(5.0 - 0.015, abs=1e-5)
    # a 1 m long tube (faces at 4.5 and 5.5): pixel (24, 26) enters the hole and meets the inner wall
    # where its distance from the axis, t sqrt(a^2 + b^2), reaches r_in
    tube = _render(backend, ann=[[5.0, 0.0, 0.0, 0.0, 0.75, 1.0, 0.5]])
    a, b = CameraConfig().pixel_slopes(dtype=torch.float64)
    t = 0.75 / math.hypot(a[26].item(), b[24].item())
    assert 4.5 < t < 5.5 and tube[0, 24, 26].item() == pytest.approx(t, abs=1e-5)
    assert tube[0, 24, 32].item() == 10.0 and tube[0, 24, 24].item() == pytest.approx(4.5, abs=1e-5)


@pytest.mark.parametrize("backend", BACKENDS)
def test_rolling_the_vehicle_90_deg_rotates_the_image(backend):
    # square image, 90 deg FOV, box edges halfway between pixel rays (rays at (k + 0.5) / 4 m at 4 m)
    cam = {"width": 32, "height": 32, "vfov_deg": 90.0}
    boxes = [[4.1, 1.25, 1.75, 0.1, 0.75, 0.75, 0.0], [6.0, -2.0, 0.0, 0.1, 0.5, 3.0, 0.0]]
    level = _render(backend, boxes=boxes, **cam)[0]
    rolled = _render(backend, boxes=boxes, quat=_roll(math.pi / 2), **cam)[0]
    assert not torch.equal(level, torch.rot90(level))
    # the camera's left axis now points up: what was at the top of the image moves to the left
    assert torch.allclose(rolled, torch.rot90(level, 1), atol=1e-4)


@pytest.mark.parametrize("backend", BACKENDS)
def test_vehicle_attitude_moves_the_camera(backend):
    # yaw 90 deg: the camera looks along +y; the wall placed there reads as in front of it
    wall_y = [0.0, 5.0, 0.0, 5.0, 0.1, 5.0, 0.0]
    d = _render(backend, boxes=[wall_y], quat=quat_from_yaw(torch.tensor([math.pi / 2])))
    assert torch.allclose(d, torch.full_like(d, 4.9), atol=1e-5)
    assert (_render(backend, boxes=[wall_y]) == 10.0).all()


@pytest.mark.parametrize("backend", BACKENDS)
def test_no_return_reads_max_range_and_inside_reads_zero(backend):
    assert (_render(backend) == 10.0).all()
    assert (_render(backend, boxes=[WALL], max_range=4.0) == 4.0).all()  # beyond the range
    assert (_render(backend, boxes=[[0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0]]) == 0.0).all()


# ---------------------------------------------------------------------- numba == torch
def _perturbed(rot: torch.Tensor, eps: float) -> list[torch.Tensor]:
    """The rotations turned by ``eps`` rad about the camera's y and z axes, both ways."""
    out = []
    for axis in (1, 2):
        for s in (-eps, eps):
            c, n = math.cos(s), math.sin(s)
            m = torch.eye(3)
            i, j = (0, 2) if axis == 1 else (0, 1)
            m[i, i], m[i, j], m[j, i], m[j, j] = c, -n, n, c
            out.append(rot @ m)
    return out


def _poses(world, n: int, seed: int) -> tuple[torch.Tensor, torch.Tensor]:
    pos, quat = bench_poses(world, n - len(world.cases), torch.Generator().manual_seed(seed))
    starts = torch.tensor([c.start for c in world.cases])
    yaws = quat_from_yaw(torch.tensor([c.start_yaw for c in world.cases]))
    return torch.cat((pos, starts)), torch.cat((quat, yaws))


@pytest.fixture
def one_torch_thread():
    """The torch reference casts many small blocks: on a shared 2-core machine one thread is the faster."""
    n = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(n)


def _assert_kernels_agree(geometry, origin, rot, cam) -> tuple[torch.Tensor, torch.Tensor]:
    """Numba and torch images: same hit masks and depths within 1e-4 m except on grazing pixels,
    those whose reference return jumps (> 1 mm) when the ray turns by 1e-5 rad."""
    fast = render_numba(FastScene.from_geometry(geometry), origin, rot, cam)
    ref = render_torch(geometry, origin, rot, cam)
    grazing = torch.zeros_like(ref, dtype=torch.bool)
    for r2 in _perturbed(rot, 1e-5):
        grazing |= (render_torch(geometry, origin, r2, cam) - ref).abs() > 1e-3
    assert grazing.float().mean() < 0.01
    keep = ~grazing
    hit_f, hit_r = fast < cam.max_range, ref < cam.max_range
    assert torch.equal(hit_f[keep], hit_r[keep])
    both = hit_f & hit_r & keep
    assert (fast - ref)[both].abs().max() <= 1e-4
    assert (hit_f != hit_r).float().mean() < 1e-3
    return ref, both


@pytest.mark.parametrize("world_name", ["columns", "racing"])
@pytest.mark.parametrize("pitch", [0.0, 25.0])
def test_numba_matches_torch_on_shipped_worlds(world_name, pitch, one_torch_thread):
    world = shipped_world(world_name)
    cam = CameraConfig(mount_pitch_deg=pitch, mount_pos=(0.05, 0.0, 0.02))
    pos, quat = _poses(world, 16, seed=3)
    origin, rot = camera_pose(cam, pos, quat)
    _, both = _assert_kernels_agree(world.geometry, origin, rot, cam)
    assert both.float().mean() > 0.3  # the comparison saw real returns


def test_numba_matches_torch_with_annuli_in_view(one_torch_thread):
    world = shipped_world("racing")
    ann = world.geometry.annuli
    assert len(ann) > 0
    n = 16  # cameras 3 m before each circular gate, up to 35 deg off its normal, looking at it
    gen = torch.Generator().manual_seed(5)
    k = torch.arange(n) % len(ann)
    yaw = ann[k, 3] + (torch.rand(n, generator=gen) - 0.5) * 1.2
    pos = ann[k, 0:3] - 3.0 * torch.stack((torch.cos(yaw), torch.sin(yaw), torch.zeros(n)), -1)
    pos[:, 2] += torch.rand(n, generator=gen) - 0.5
    cam = CameraConfig()
    origin, rot = camera_pose(cam, pos, quat_from_yaw(yaw))
    ref, both = _assert_kernels_agree(world.geometry, origin, rot, cam)
    assert ((ref - 3.0).abs() < 0.2).sum() > 500  # many returns from the gates themselves


# ---------------------------------------------------------------------- noise
def _noisy(k: float, p: float, seed: int, n: int = 64) -> torch.Tensor:
    g = geometry_from_lists([], [WALL], [])
    cam = DepthCamera(g, CameraConfig(noise_k=k, dropout=p), generator=torch.Generator().manual_seed(seed))
    return cam.render(ORIGIN.expand(n, 3), IDENTITY.expand(n, 4))


def test_noise_is_seeded_and_has_the_stated_statistics():
    k, p, z = 0.01, 0.1, 4.9
    d = _noisy(k, p, seed=1)
    assert torch.equal(d, _noisy(k, p, seed=1)) and not torch.equal(d, _noisy(k, p, seed=2))
    lost = d == 10.0
    n = d.numel()
    assert abs(lost.float().mean().item() - p) < 4 * math.sqrt(p * (1 - p) / n)
    kept = d[~lost].double()
    sigma = k * z * z
    assert abs(kept.mean().item() - z) < 4 * sigma / math.sqrt(kept.numel())
    assert kept.std().item() == pytest.approx(sigma, rel=0.02)


def test_noise_leaves_no_return_alone_and_can_be_switched_off():
    g = geometry_from_lists([], [], [])
    cam = DepthCamera(g, CameraConfig(noise_k=0.05, dropout=0.2))
    assert (cam.render(ORIGIN, IDENTITY) == 10.0).all()
    g = geometry_from_lists([], [WALL], [])
    cam = DepthCamera(g, CameraConfig(noise_k=0.05, dropout=0.2))
    assert torch.allclose(cam.render(ORIGIN, IDENTITY, noise=False), torch.full((1, 48, 64), 4.9), atol=1e-5)
    d = cam.render(ORIGIN, IDENTITY)
    assert d.min() >= 0.0 and d.max() <= 10.0 and not torch.allclose(d, torch.full_like(d, 4.9))


# ---------------------------------------------------------------------- config
def test_default_camera_and_the_config_group_build_a_registered_sensor():
    cam = CameraConfig()
    assert (cam.width, cam.height, cam.max_range) == (64, 48, 10.0)
    assert cam.hfov_deg == pytest.approx(86.0, abs=0.1)  # 70 deg vertical at 4:3
    section = composed("sensor=depth")["sensor"]
    params = {k: v for k, v in section.items() if k != "name"}
    SENSORS.check_params(section["name"], params, provided=("geometry", "generator"))
    world = shipped_world("columns")
    sensor = SENSORS.build(section["name"], geometry=world.geometry, **params)
    assert sensor.cam == cam and sensor.backend == "numba"
    start = torch.tensor([world.case(0).start])
    d = sensor.render(start, quat_from_yaw(torch.tensor([world.case(0).start_yaw])))
    assert d.shape == (1, 48, 64) and (d > 0).all() and (d < 10.0).any()


def test_bad_camera_settings_fail_with_the_allowed_keys():
    g = geometry_from_lists([], [], [])
    with pytest.raises(ValueError, match="unknown key.*'fov'.*allowed"):
        DepthCamera(g, {"fov": 90})
    with pytest.raises(ValueError, match="vfov_deg"):
        CameraConfig(vfov_deg=180.0)
    with pytest.raises(ValueError, match="unknown backend 'warp'"):
        DepthCamera(g, backend="warp")


@pytest.mark.gpu
def test_torch_backend_renders_on_cuda():
    if not torch.cuda.is_available():
        pytest.skip("no CUDA device")
    world = shipped_world("columns")
    pos, quat = _poses(world, 8, seed=0)
    gpu = DepthCamera(world.geometry.to("cuda"), backend="torch").render(pos.cuda(), quat.cuda())
    cpu = DepthCamera(world.geometry, backend="numba").render(pos, quat)
    both = (gpu.cpu() < 10.0) & (cpu < 10.0)
    assert ((gpu.cpu() - cpu).abs()[both] <= 1e-4).float().mean() > 0.999
