"""Numba's kernels run on torch's intra-op thread count, and return the same numbers on any count."""

from __future__ import annotations

import numba as nb
import pytest
import torch

from pafl.geometry import Geometry, fast
from pafl.sensors.depth import DepthCamera
from pafl.sensors.ranges import RangeRing

two_threads = pytest.mark.skipif(nb.config.NUMBA_NUM_THREADS < 2 or fast._FIXED_THREADS is not None,
                                 reason="numba's pool has one thread here, or PAFL_NUMBA_THREADS fixes it")


@pytest.fixture
def torch_threads():
    before = torch.get_num_threads()
    yield torch.set_num_threads
    torch.set_num_threads(before)
    fast.follow_torch_threads()


def _queries():
    from pafl.registry import WORLDS

    bank = Geometry.stack([WORLDS.build("forest", seed=s, num_columns=80).geometry for s in range(3)])
    g = torch.Generator().manual_seed(3)
    pos = torch.rand(128, 3, generator=g) * torch.tensor([16.0, 16.0, 1.6]) - torch.tensor([8.0, 8.0, -0.6])
    quat = torch.randn(128, 4, generator=g) * torch.tensor([1.0, 0.15, 0.15, 1.0])
    return bank, pos, quat / quat.norm(dim=-1, keepdim=True), torch.randint(0, 3, (128,), generator=g)


@two_threads
def test_kernels_follow_torch_threads_and_agree_bit_for_bit(torch_threads):
    bank, pos, quat, lay = _queries()
    ring, cam = RangeRing(bank, backend="numba"), DepthCamera(bank, backend="numba")
    ends = pos + torch.randn(pos.shape, generator=torch.Generator().manual_seed(4))
    out = {}
    for n in (1, 2):
        torch_threads(n)
        out[n] = (bank.sdf(pos, layout=lay), bank.segment_clear(pos, ends, 0.15, layout=lay),
                  *bank.nearest(pos, 4, 3.0, layout=lay), ring.measure(pos, quat, lay),
                  cam.render(pos, quat, noise=False, layout=lay))
        assert nb.get_num_threads() == n  # the last kernel ran on torch's count
    for one, two in zip(out[1], out[2]):
        assert torch.equal(one, two)


def test_pafl_numba_threads_fixes_the_count(monkeypatch, torch_threads):
    monkeypatch.setattr(fast, "_FIXED_THREADS", "1")
    torch_threads(2)
    assert fast.numba_threads() == 1
    monkeypatch.setattr(fast, "_FIXED_THREADS", None)
    assert fast.numba_threads() == min(2, nb.config.NUMBA_NUM_THREADS)
