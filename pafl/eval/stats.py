"""Intervals for success rates: a claim about a rate carries its sample size and an interval."""

from __future__ import annotations

import math


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """Wilson score interval of a binomial rate (95 % for the default ``z``); ``(0, 1)`` for ``n = 0``.

    Unlike the normal approximation it stays inside [0, 1] and is not degenerate at 0 or n successes:
    20 of 20 gives (0.839, 1.0).
    """
    if n <= 0:
        return 0.0, 1.0
    if not 0 <= successes <= n:
        raise ValueError(f"wilson_interval: {successes} successes out of {n}")
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    # at 0 or n successes the bound is the rate itself: exact, not centre -/+ half rounded (1 - 1e-16 < 50/50)
    lo = 0.0 if successes == 0 else max(0.0, centre - half)
    hi = 1.0 if successes == n else min(1.0, centre + half)
    return lo, hi


def difference_interval(k1: int, n1: int, k2: int, n2: int, z: float = 1.959964) -> tuple[float, float, float]:
    """The difference of two independent rates ``k1/n1 - k2/n2`` and its 95 % interval by Newcombe's hybrid
    score method (his method 10, 1998), built from each rate's Wilson interval: ``(difference, low, high)``.

    Unlike the Wald interval it stays inside [-1, 1] and does not collapse when a rate is 0 or 1: 50/50 vs
    45/50 gives (0.10, 0.009, 0.214), where Wald's (0.017, 0.183) ignores the 50/50 rate's uncertainty.
    Newcombe's own examples: 56/70 vs 48/80 -> (0.0524, 0.3339); 9/10 vs 3/10 -> (0.1705, 0.8090).
    """
    p1, p2 = k1 / n1, k2 / n2
    l1, u1 = wilson_interval(k1, n1, z)
    l2, u2 = wilson_interval(k2, n2, z)
    d = p1 - p2
    return d, d - math.sqrt((p1 - l1) ** 2 + (u2 - p2) ** 2), d + math.sqrt((u1 - p1) ** 2 + (p2 - l2) ** 2)


# two-sided 95 % quantiles of Student's t, by degrees of freedom (1..30); beyond 30 the normal 1.96 is within 2 %
_T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
         2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


def t_interval(values: list[float], lo: float = 0.0, hi: float = 1.0) -> tuple[float, float, float]:
    """Mean of ``values`` (e.g. one success rate per seed) and its 95 % t interval over them, clipped to
    ``[lo, hi]``: ``(mean, low, high)``. One value has no spread to estimate: its interval is ``[lo, hi]``."""
    if not values:
        raise ValueError("t_interval: no values")
    k = len(values)
    mean = sum(values) / k
    if k == 1:
        return mean, lo, hi
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (k - 1))
    t = _T975[k - 2] if k - 1 <= len(_T975) else 1.959964
    half = t * sd / math.sqrt(k)
    return mean, max(lo, mean - half), min(hi, mean + half)
