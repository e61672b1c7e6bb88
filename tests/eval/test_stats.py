"""Wilson intervals against hand-computed values."""

import pytest

from pafl.eval.stats import wilson_interval


def test_wilson_all_successes_of_twenty():
    lo, hi = wilson_interval(20, 20)
    # centre (1 + z²/40) / (1 + z²/20), half z·sqrt(z²/1600) / (1 + z²/20), z = 1.96
    assert lo == pytest.approx(0.8389, abs=1e-3) and hi == 1.0


def test_wilson_bound_is_exactly_the_rate_at_zero_or_all_successes():
    """At 50/50 centre + half rounds to 1 - 1e-16; a plot's error bar (hi - rate) must not be negative."""
    for n in (1, 7, 20, 50, 64, 150):
        assert wilson_interval(n, n)[1] == 1.0 and wilson_interval(0, n)[0] == 0.0


def test_wilson_half_of_twenty():
    lo, hi = wilson_interval(10, 20)
    assert (lo, hi) == pytest.approx((0.2993, 0.7007), abs=1e-3)


def test_wilson_rejects_impossible_counts():
    assert wilson_interval(0, 0) == (0.0, 1.0)
    with pytest.raises(ValueError):
        wilson_interval(5, 4)


def test_difference_interval_matches_newcombes_examples():
    from pafl.eval.stats import difference_interval

    d, lo, hi = difference_interval(56, 70, 48, 80)  # Newcombe (1998), Stat. Med. 17:873, method 10
    assert d == pytest.approx(0.2) and lo == pytest.approx(0.0524, abs=1e-4) and hi == pytest.approx(0.3339, abs=1e-4)
    d, lo, hi = difference_interval(9, 10, 3, 10)
    assert lo == pytest.approx(0.1705, abs=1e-4) and hi == pytest.approx(0.8090, abs=1e-4)
    d, lo, hi = difference_interval(50, 50, 50, 50)  # equal and at the edge: the interval still has width
    assert d == 0.0 and lo < 0.0 < hi
