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
