"""Geometry: hand-computed SDF values and segment tests per primitive; numba kernels == torch reference."""

from __future__ import annotations

import math

import pytest
import torch

from pafl.geometry import Geometry
from pafl.geometry.primitives import ANNULUS_STEP, _segment_cylinder_distance
from pafl.worlds.world import geometry_from_lists
from tests.helpers import shipped_world

BACKENDS = [True, False]  # Geometry.fast: numba kernels (CPU float32) / torch reference


def _geo(cyl=(), boxes=(), ann=(), fast=True) -> Geometry:
    g = geometry_from_lists(list(cyl), list(boxes), list(ann))
    return Geometry(*g._tensors(), fast=fast)


def _pts(*rows) -> torch.Tensor:
    return torch.tensor(rows, dtype=torch.float32)


def _torch(geo: Geometry) -> Geometry:
    return Geometry(*geo._tensors(), fast=False)


# ---------------------------------------------------------------------- sdf
@pytest.mark.parametrize("fast", BACKENDS)
def test_cylinder_sdf(fast):
    geo = _geo(cyl=[[1.0, 2.0, 0.5, 0.0, 2.0]], fast=fast)  # centre (1, 2), r 0.5, z 0..2
    p = _pts([2.0, 2.0, 1.0],  # beside the side wall: 1.0 - 0.5
             [1.0, 2.0, 3.0],  # above the cap: 3 - 2
             [1.2, 2.0, 1.0],  # inside, nearest the side wall: -(0.5 - 0.2)
             [1.0, 2.0, 1.9],  # inside, nearest the top cap: -(2 - 1.9)
             [2.0, 2.0, 3.0],  # off the rim: hypot(0.5, 1)
             [1.0 + 0.3 / math.sqrt(2), 2.0 - 0.3 / math.sqrt(2), -0.4])  # under the base: 0.4
    torch.testing.assert_close(geo.sdf(p), torch.tensor([0.5, 1.0, -0.3, -0.1, math.hypot(0.5, 1.0), 0.4]))


@pytest.mark.parametrize("fast", BACKENDS)
def test_yawed_box_sdf(fast):
    yaw = math.radians(30.0)
    c, s = math.cos(yaw), math.sin(yaw)
    geo = _geo(boxes=[[1.0, 2.0, 1.0, 1.0, 0.2, 0.5, yaw]], fast=fast)  # half extents 1 x 0.2 x 0.5
    p = _pts([1.0 + 1.5 * c, 2.0 + 1.5 * s, 1.0],  # 1.5 along the box's x axis: 1.5 - 1
             [1.0 - 0.5 * s, 2.0 + 0.5 * c, 1.0],  # 0.5 along its y axis: 0.5 - 0.2
             [1.0 + 1.5 * s, 2.0 - 1.5 * c, 1.0],  # 1.5 along -y
             [1.0, 2.0, 1.0],  # centre: -min(half)
             [1.0 + 1.5 * c - 0.6 * s, 2.0 + 1.5 * s + 0.6 * c, 1.0],  # beyond the corner: hypot(0.5, 0.4)
             [1.0, 2.0, 2.25])  # above: 1.25 - 0.5
    torch.testing.assert_close(geo.sdf(p), torch.tensor([0.5, 0.3, 1.3, -0.2, math.hypot(0.5, 0.4), 0.75]))


@pytest.mark.parametrize("fast", BACKENDS)
def test_annulus_sdf(fast):
    # ring in the world x-z plane (normal +y, yaw 90 deg) centred (0, 0, 2): r 0.75..1.0, 0.03 thick
    geo = _geo(ann=[[0.0, 0.0, 2.0, math.pi / 2, 0.75, 1.0, 0.015]], fast=fast)
    p = _pts([0.0, 0.0, 2.0],  # centre of the hole: the inner radius
             [0.875, 0.0, 2.0],  # inside the ring material, mid-width: -half thickness
             [0.0, 0.0, 3.5],  # in the ring plane outside: 1.5 - 1.0
             [0.0, 0.5, 2.0],  # on the axis 0.5 in front: hypot(0.75, 0.5 - 0.015)
             [0.875, 0.3, 2.0],  # in front of the ring material: 0.3 - 0.015
             [0.0, 0.0, 2.6])  # in the hole, 0.6 off centre: 0.75 - 0.6
    expect = torch.tensor([0.75, -0.015, 0.5, math.hypot(0.75, 0.485), 0.285, 0.15])
    torch.testing.assert_close(geo.sdf(p), expect)


@pytest.mark.parametrize("fast", BACKENDS)
def test_sdf_is_min_over_primitives_and_keeps_shape(fast):
    geo = _geo(cyl=[[0.0, 0.0, 0.1, 0.0, 3.0]], boxes=[[2.0, 0.0, 1.0, 0.5, 0.5, 0.5, 0.0]],
               ann=[[-3.0, 0.0, 1.0, 0.0, 0.5, 0.7, 0.05]], fast=fast)
    p = _pts([1.0, 0.0, 1.0],  # cylinder 0.9, box 0.5
             [0.3, 0.0, 1.0],  # cylinder 0.2
             [-3.0, 0.0, 1.0],  # annulus hole centre 0.5, cylinder 2.9
             [-1.5, 0.0, 1.0])  # cylinder 1.4, annulus hypot(0.5, 1.45), box 3.0
    d = geo.sdf(p)
    torch.testing.assert_close(d[:3], torch.tensor([0.5, 0.2, 0.5]))
    torch.testing.assert_close(d[3], torch.tensor(min(1.4, math.hypot(0.5, 1.45))))
    assert geo.sdf(p.reshape(2, 2, 3)).shape == (2, 2)


@pytest.mark.parametrize("fast", BACKENDS)
def test_empty_world_is_infinitely_far(fast):
    geo = Geometry(*Geometry.empty()._tensors(), fast=fast)
    assert torch.isinf(geo.sdf(torch.zeros(3, 3))).all()
    assert geo.segment_clear(torch.zeros(3, 3), torch.ones(3, 3), 0.5).all()


# ---------------------------------------------------------------------- segments
@pytest.mark.parametrize("fast", BACKENDS)
def test_segment_passing_a_cylinder(fast):
    geo = _geo(cyl=[[0.0, 0.0, 0.1, 0.0, 3.0]], fast=fast)  # r 0.1: the surface is 0.2 from the segment
    a, b = _pts([-2.0, 0.3, 1.5]), _pts([2.0, 0.3, 1.5])
    assert geo.segment_clear(a, b, 0.15)
    assert not geo.segment_clear(a, b, 0.25)
    # stopping short of the column: only the endpoint distance counts (hypot(1, 0.3) - 0.1)
    a2, b2 = _pts([-2.0, 0.3, 1.5]), _pts([-1.0, 0.3, 1.5])
    assert geo.segment_clear(a2, b2, math.hypot(1.0, 0.3) - 0.1 - 1e-3)
    assert not geo.segment_clear(a2, b2, math.hypot(1.0, 0.3) - 0.1 + 1e-3)
    # straight through it and a segment that starts inside
    assert not geo.segment_clear(_pts([-2.0, 0.0, 1.5]), _pts([2.0, 0.0, 1.5]), 0.0)
    assert not geo.segment_clear(_pts([0.0, 0.05, 1.0]), _pts([5.0, 0.05, 1.0]), 0.0)
    # broadcasting one start against several ends
    ends = _pts([2.0, 0.3, 1.5], [2.0, 0.0, 1.5], [-2.0, 0.5, 1.5])
    assert geo.segment_clear(a, ends, 0.15).tolist() == [True, False, True]


@pytest.mark.parametrize("fast", BACKENDS)
def test_capsule_distance_hand_values(fast):
    cyl = torch.tensor([[0.0, 0.0, 0.1, 0.0, 3.0]])
    a = _pts([-2.0, 0.3, 1.5], [0.0, 0.5, 4.0], [1.0, 1.0, 1.0], [0.4, 0.0, 0.5])
    b = _pts([2.0, 0.3, 1.5], [0.0, 0.5, 6.0], [1.0, 1.0, 1.0], [0.4, 0.0, 2.5])
    # perpendicular pass, above the axis top (hypot(0.5, 1) to (0,0,3)), a point, parallel to the axis
    expect = torch.tensor([[0.2], [math.hypot(0.5, 1.0) - 0.1], [math.sqrt(2) - 0.1], [0.3]])
    torch.testing.assert_close(_segment_cylinder_distance(a, b, cyl), expect)


@pytest.mark.parametrize("fast", BACKENDS)
def test_segment_through_and_past_a_yawed_box(fast):
    yaw = math.radians(45.0)
    geo = _geo(boxes=[[0.0, 0.0, 1.0, 1.0, 0.25, 0.5, yaw]], fast=fast)  # 2 x 0.5 x 1 m, long axis diagonal
    n = torch.tensor([-math.sin(yaw), math.cos(yaw), 0.0])  # the box's y axis
    t = torch.tensor([math.cos(yaw), math.sin(yaw), 0.0])
    c = torch.tensor([0.0, 0.0, 1.0])
    assert not geo.segment_clear(c - 2 * n, c + 2 * n, 0.1)  # through the centre, across
    past = c + 0.55 * n  # 0.3 beyond the face at 0.25, parallel to the long side
    assert geo.segment_clear(past - 2 * t, past + 2 * t, 0.25)
    assert not geo.segment_clear(past - 2 * t, past + 2 * t, 0.35)
    over = c + torch.tensor([0.0, 0.0, 0.8])  # 0.3 above the top face, across it
    assert geo.segment_clear(over - 2 * n, over + 2 * n, 0.25)
    assert not geo.segment_clear(over - 2 * n, over + 2 * n, 0.35)
    # along the world x axis 0.6 m beside the centre: the yawed box's long axis crosses it
    assert not geo.segment_clear(_pts([-2.0, 0.6, 1.0]), _pts([2.0, 0.6, 1.0]), 0.0)


@pytest.mark.parametrize("fast", BACKENDS)
def test_segment_through_the_hole_of_an_annulus(fast):
    geo = _geo(ann=[[0.0, 0.0, 2.0, 0.0, 0.75, 1.0, 0.015]], fast=fast)  # normal +x
    assert geo.segment_clear(_pts([-2.0, 0.0, 2.0]), _pts([2.0, 0.0, 2.0]), 0.15)  # centre: 0.75 away
    assert geo.segment_clear(_pts([-2.0, 0.0, 2.55]), _pts([2.0, 0.0, 2.55]), 0.15)  # 0.2 from the rim
    assert not geo.segment_clear(_pts([-2.0, 0.0, 2.55]), _pts([2.0, 0.0, 2.55]), 0.25)
    assert not geo.segment_clear(_pts([-2.0, 0.0, 2.875]), _pts([2.0, 0.0, 2.875]), 0.0)  # into the ring
    assert not geo.segment_clear(_pts([-2.0, 0.9, 2.0]), _pts([2.0, 0.9, 2.0]), 0.0)
    assert geo.segment_clear(_pts([-2.0, 0.0, 3.2]), _pts([2.0, 0.0, 3.2]), 0.15)  # passes outside: 0.2


# ---------------------------------------------------------------------- numba == torch
def _random_queries(world, n: int, seed: int):
    g = torch.Generator().manual_seed(seed)
    lo, hi = torch.tensor(world.bounds_min), torch.tensor(world.bounds_max)
    a = lo + torch.rand(n, 3, generator=g) * (hi - lo)
    d = torch.randn(n, 3, generator=g)
    b = a + d / d.norm(dim=-1, keepdim=True) * 3.0 * torch.rand(n, 1, generator=g)
    return a, b


def _dense_sdf(geo: Geometry, a: torch.Tensor, b: torch.Tensor, k: int = 200) -> torch.Tensor:
    t = torch.linspace(0.0, 1.0, k)
    return geo.sdf(a[:, None] + t[None, :, None] * (b - a)[:, None]).amin(-1)


@pytest.mark.parametrize("name", ["columns", "racing"])
def test_numba_matches_torch(name):
    world = shipped_world(name)
    fast = Geometry(*world.geometry._tensors(), fast=True)
    ref = _torch(world.geometry)
    a, b = _random_queries(world, 2000, seed={"columns": 11, "racing": 12}[name])
    torch.testing.assert_close(fast.sdf(a), ref.sdf(a), atol=1e-5, rtol=0)
    c = 0.15
    got, want = fast.segment_clear(a, b, c), ref.segment_clear(a, b, c)
    assert 200 < int(want.sum()) < 1900  # a mix of clear and blocked segments
    differ = got != want
    if differ.any():
        da, db = a[differ], b[differ]
        caps = _segment_cylinder_distance(da, db, ref.cylinders).amin(-1) if len(ref.cylinders) else None
        near_caps = (caps - c).abs() <= 1e-4 if caps is not None else torch.zeros(len(da), dtype=torch.bool)
        # boxes: the torch answer flips within 1e-4 of the clearance
        flips = ref.segment_clear(da, db, c - 1e-4) != ref.segment_clear(da, db, c + 1e-4)
        # annuli: both are conservative by up to half a sample step, on different samples
        ann_only = Geometry(ref.cylinders[:0], ref.box_center[:0], ref.box_half[:0], ref.box_yaw[:0], ref.annuli,
                            fast=False)
        d_ann = _dense_sdf(ann_only, da, db, 400) if len(ref.annuli) else torch.full((len(da),), float("inf"))
        near_ann = (d_ann >= c - 1e-3) & (d_ann <= c + ANNULUS_STEP + 1e-3)
        assert (near_caps | flips | near_ann).all(), (da, db)
    assert int(differ.sum()) <= 5


@pytest.mark.parametrize("name", ["columns", "racing"])
def test_segment_clear_is_conservative(name):
    """A segment called clear keeps the clearance at every point (dense SDF samples)."""
    world = shipped_world(name)
    a, b = _random_queries(world, 500, seed=7)
    clear = world.geometry.segment_clear(a, b, 0.15)
    d = _dense_sdf(world.geometry, a[clear], b[clear], 150)
    assert (d >= 0.15 - 1e-5).all()


def _random_geometry(seed: int) -> Geometry:
    g = torch.Generator().manual_seed(seed)
    u = lambda *s: torch.rand(*s, generator=g)  # noqa: E731
    cyl = torch.cat((u(8, 2) * 8 - 4, 0.05 + 0.3 * u(8, 1), u(8, 1), 1.5 + u(8, 1)), 1)
    boxes = torch.cat((u(6, 3) * 8 - 4, 0.05 + 0.8 * u(6, 3), (u(6, 1) * 2 - 1) * math.pi), 1)
    r_in = 0.3 + 0.5 * u(4, 1)
    ann = torch.cat((u(4, 3) * 8 - 4, (u(4, 1) * 2 - 1) * math.pi, r_in, r_in + 0.05 + 0.3 * u(4, 1),
                     0.01 + 0.05 * u(4, 1)), 1)
    return geometry_from_lists(cyl.tolist(), boxes.tolist(), ann.tolist())


@pytest.mark.parametrize("seed", [0, 1])
def test_numba_matches_torch_for_arbitrary_yaws(seed):
    """Random cylinders, boxes and annuli at any yaw (the shipped maps have annuli at 0 and 180 deg only)."""
    fast = _random_geometry(seed)
    ref = _torch(fast)
    g = torch.Generator().manual_seed(100 + seed)
    a = torch.rand(2000, 3, generator=g) * 10 - 5
    b = a + torch.randn(2000, 3, generator=g)
    torch.testing.assert_close(fast.sdf(a), ref.sdf(a), atol=1e-5, rtol=0)
    assert (ref.sdf(a) < 0).any() and (ref.sdf(a) > 0).any()
    got, want = fast.segment_clear(a, b, 0.1), ref.segment_clear(a, b, 0.1)
    assert (got != want).float().mean() < 0.005  # differences only at the annuli's sampling band
    # a zero-length segment is clear exactly where its point keeps the clearance; capsules equal the
    # cylinders beside their side walls, so only heights every cylinder spans (z_min <= 1, z_max >= 1.5)
    pts = a[(a[:, 2] > 1.0) & (a[:, 2] < 1.5)]
    assert len(pts) > 100
    for geo in (fast, ref):
        side = Geometry(geo.cylinders, geo.box_center[:0], geo.box_half[:0], geo.box_yaw[:0], geo.annuli[:0],
                        fast=geo.fast)
        d = side.sdf(pts)
        sure = (d - 0.1).abs() > 1e-4
        assert torch.equal(side.segment_clear(pts, pts, 0.1)[sure], (d >= 0.1)[sure])
        boxes = Geometry(geo.cylinders[:0], geo.box_center, geo.box_half, geo.box_yaw, geo.annuli[:0],
                         fast=geo.fast)
        d = boxes.sdf(pts)
        # inflated boxes are conservative: blocked wherever the point is within the clearance
        assert not boxes.segment_clear(pts, pts, 0.1)[d < 0.1 - 1e-4].any()


def test_digest_names_the_values_not_the_object():
    a = geometry_from_lists([[1.0, 2.0, 0.1, 0.0, 3.0]], [], [])
    same = geometry_from_lists([[1.0, 2.0, 0.1, 0.0, 3.0]], [], [])
    moved = geometry_from_lists([[1.0, 2.05, 0.1, 0.0, 3.0]], [], [])
    assert a.digest() == same.digest() == a.to("cpu").digest()
    assert moved.digest() != a.digest()
    assert shipped_world("columns").geometry.digest() != shipped_world("office").geometry.digest()
