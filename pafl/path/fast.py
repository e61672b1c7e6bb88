"""Numba CPU kernel for the guiding path's point and tangent lookups (:meth:`GuidingPath.point_and_tangent_at`).

The torch code in :mod:`pafl.path.guide` stays the reference and serves every other device; this kernel does the
same float32 operations in the same order (clamp, right-sided search of the cumulative lengths, ``a + (s - cum)
* dir`` as a rounded subtraction, product and sum: no fused multiply-add, ``fastmath`` off), so its points are
bit for bit the reference's (``tests/path/test_fast.py``). Why: the torch lookup is about 14 small ops per call,
each a few microseconds of dispatch whatever the batch, and an env step makes two or three of them; the kernel
is one call without temporaries. Single-threaded (no ``prange``): it launches no thread pool beside torch's
(see :mod:`pafl.geometry.fast` for what a second pool costs on 2 cores).
"""

from __future__ import annotations

import numba as nb
import numpy as np


@nb.njit(cache=True, fastmath=False, nogil=True)
def point_tangent_kernel(s, case, a, d, cum, length, pts, tan):  # pragma: no cover - compiled
    """``s`` ``(N, k)`` f32 arc lengths, ``case`` ``(N,)`` i64 rows of the stacked ``a``/``d`` ``(C, S, 3)``,
    ``cum`` ``(C, S + 1)``, ``length`` ``(C,)`` -> ``pts``, ``tan`` ``(N, k, 3)`` f32, written in place."""
    n_seg = a.shape[1]
    zero = np.float32(0.0)
    for r in range(s.shape[0]):
        c = case[r]
        row = cum[c]
        for q in range(s.shape[1]):
            v = s[r, q]
            v = zero if v < zero else v  # torch's clamp(min=0), then minimum(., length): NaN passes through
            v = length[c] if v > length[c] else v
            i = np.searchsorted(row, v, side="right") - 1
            i = min(max(i, 0), n_seg - 1)
            off = v - row[i]
            for j in range(3):
                tan[r, q, j] = d[c, i, j]
                pts[r, q, j] = a[c, i, j] + off * d[c, i, j]
