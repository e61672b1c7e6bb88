"""A bank of layouts (Geometry.stack): every query answers against the row's own layout, in one call, and equals
the layout queried alone (numba and torch kernels alike)."""

import pytest
import torch

from pafl.geometry import Geometry
from pafl.registry import WORLDS


@pytest.fixture(scope="module")
def layouts():
    forests = [WORLDS.build("forest", seed=s, num_columns=20 + 15 * s).geometry for s in range(3)]
    return [*forests, WORLDS.build("map", file="racing").geometry, Geometry.empty()]


def _points(n, seed=0):
    g = torch.Generator().manual_seed(seed)
    p = torch.rand(n, 3, generator=g) * torch.tensor([20.0, 20.0, 2.8]) - torch.tensor([10.0, 10.0, 0.0])
    return p, p + torch.randn(n, 3, generator=g), torch.randint(0, 5, (n,), generator=g)


@pytest.mark.parametrize("fast", [True, False])
def test_bank_queries_equal_each_layout_alone(layouts, fast):
    bank = Geometry.stack(layouts)
    bank = Geometry(*bank._tensors(), fast=fast, offsets=bank.offsets)
    p, q, lay = _points(600)
    sdf = bank.sdf(p, layout=lay)
    clear = bank.segment_clear(p, q, 0.15, layout=lay)
    for i, g in enumerate(layouts):
        mine = lay == i
        torch.testing.assert_close(sdf[mine], g.sdf(p[mine]), atol=1e-5, rtol=0)
        assert torch.equal(clear[mine], g.segment_clear(p[mine], q[mine], 0.15))
    assert torch.isinf(sdf[lay == 4]).all() and clear[lay == 4].all()  # the empty layout


def test_layout_index_broadcasts_over_each_row(layouts):
    bank = Geometry.stack(layouts)
    p, _, lay = _points(40)
    rows = p[:, None, :] + torch.linspace(0, 1, 7)[None, :, None]  # (40, 7, 3): 7 points per row
    out = bank.sdf(rows, layout=lay)
    assert out.shape == (40, 7)
    torch.testing.assert_close(out[:, 3], bank.sdf(rows[:, 3], layout=lay))


def test_a_bank_refuses_queries_without_a_layout(layouts):
    bank = Geometry.stack(layouts)
    with pytest.raises(ValueError, match="holds 5 layouts; give layout="):
        bank.sdf(torch.zeros(2, 3))
    with pytest.raises(ValueError, match="give layout="):
        bank.segment_clear(torch.zeros(2, 3), torch.ones(2, 3), 0.1)


def test_layout_round_trip_and_digest(layouts):
    bank = Geometry.stack(layouts)
    assert bank.num_layouts == 5
    for i, g in enumerate(layouts):
        assert bank.layout(i).digest() == g.digest()  # a single layout keeps its own digest (path caches)
    assert bank.digest() != Geometry.stack(layouts[::-1]).digest()


def test_nearest_points_hand_computed():
    from pafl.worlds.world import geometry_from_lists

    geo = geometry_from_lists([[3.0, 0.0, 0.5, 0.0, 2.0]], [[0.0, 0.0, -0.05, 10.0, 10.0, 0.05, 0.0]], [])
    for g in (geo, Geometry(*geo._tensors(), fast=False)):
        pts, d = g.nearest(torch.tensor([[0.0, 0.0, 1.0], [3.0, 0.0, 2.5]]), 3, 5.0)
        # the column's side at (2.5, 0, 1) 2.5 m away, the floor's top at (0, 0, 0) 1 m away; nothing else: padded
        torch.testing.assert_close(d[0], torch.tensor([1.0, 2.5, 5.0]))
        torch.testing.assert_close(pts[0], torch.tensor([[0.0, 0.0, 0.0], [2.5, 0.0, 1.0], [0.0, 0.0, 1.0]]))
        torch.testing.assert_close(pts[1, 0], torch.tensor([3.0, 0.0, 2.0]))  # above the column: its top face


@pytest.mark.parametrize("fast", [True, False])
def test_nearest_on_a_bank_matches_each_layout_and_the_sdf(layouts, fast):
    n = 4 if fast else 3  # the torch reference leaves annuli out (the Racing map's gates)
    bank = Geometry.stack(layouts[:n])
    bank = Geometry(*bank._tensors(), fast=fast, offsets=bank.offsets)
    p, _, lay = _points(300)
    lay = lay % n
    pts, d = bank.nearest(p, 6, 5.0, layout=lay)
    sdf = bank.sdf(p, layout=lay)
    outside = sdf > 0
    torch.testing.assert_close(d[outside, 0], sdf[outside].clamp(max=5.0), atol=1e-5, rtol=0)
    assert (d[:, 1:] >= d[:, :-1]).all()  # nearest first
    torch.testing.assert_close((pts - p[:, None, :]).norm(dim=-1)[d < 5.0], d[d < 5.0], atol=1e-5, rtol=0)
    for i in range(n):
        mine = lay == i
        p1, d1 = layouts[i].nearest(p[mine], 6, 5.0)
        torch.testing.assert_close(d[mine], d1, atol=1e-5, rtol=0)
