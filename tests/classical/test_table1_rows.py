"""pafl-table1's classical row: the cases planned and flown in a process pool give the rows of one process."""

from __future__ import annotations

import pytest

from pafl.cli.table1 import classical_rows


def _key(rows):
    return [(r["world"], r["case"], r["policy"], r["runs"], r["success_rate"], round(r["time_mean_s"] or 0.0, 3))
            for r in rows]


def test_classical_rows_in_two_processes_match_one(tmp_path):
    one = classical_rows(runs=1, plots=False, safe=False, workers=1)("racing", tmp_path / "one")
    two = classical_rows(runs=1, plots=False, safe=False, workers=2)("racing", tmp_path / "two")
    assert [r["case"] for r in one] == [0, 1, 2, 3]  # every case, in order
    assert all(r["plan_time_s"] for r in one)  # each got a plan
    assert _key(two) == _key(one)
    assert [r["plan_time_s"] for r in two] == pytest.approx([r["plan_time_s"] for r in one], abs=1e-3)
