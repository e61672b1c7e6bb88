"""The numba point/tangent kernel (pafl.path.fast) against its torch reference, bit for bit."""

from __future__ import annotations

import torch

from pafl.path.guide import GuidingPath


def _same(a: torch.Tensor, b: torch.Tensor) -> bool:
    """Equal values, NaN where NaN (and the same shape)."""
    return a.shape == b.shape and bool(((a == b) | (a.isnan() & b.isnan())).all())


def test_the_kernel_gives_the_reference_floats(guide):
    g = torch.Generator().manual_seed(0)
    walk = GuidingPath(torch.cumsum(torch.randn(40, 3, generator=g), 0), torch.tensor([1.0]))  # 39 odd segments
    paths = [walk, guide("columns", 0), guide("racing", 1)]
    stacked = GuidingPath.stack(paths)  # padded to one segment count
    for path, case in [(p, None) for p in paths] + [(stacked, None), (stacked, torch.arange(3000) % 3)]:
        top = float(path.lengths.max())
        for shape in ((3000,), (3000, 4)):
            s = torch.rand(*shape, generator=g) * (top + 4.0) - 2.0  # past both ends too
            s.view(-1)[:5] = torch.tensor([0.0, -0.0, top, float("nan"), float("inf")])
            s.view(-1)[5:5 + len(path.cum)] = path.cum  # on the vertices
            fast = path.point_and_tangent_at(s, case)
            ref = path._point_and_tangent_torch(s, case)
            for f, r in zip(fast, ref, strict=True):
                assert f.dtype == torch.float32 and _same(f, r)
            assert _same(path.point_at(s, case), ref[0]) and _same(path.tangent_at(s, case), ref[1])


def test_other_dtypes_take_the_reference():
    path = GuidingPath(torch.tensor([[0.0, 0.0, 1.0], [2.0, 0.0, 1.0]], dtype=torch.float64),
                       torch.tensor([2.0], dtype=torch.float64))
    pts = path.point_at(torch.tensor([0.5, 3.0], dtype=torch.float64))
    assert pts.dtype == torch.float64
    torch.testing.assert_close(pts, torch.tensor([[0.5, 0.0, 1.0], [2.0, 0.0, 1.0]], dtype=torch.float64))
