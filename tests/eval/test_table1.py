"""Table I's markdown: each cell's ratio to the PMM bound, and the sentence that reads the bar."""

from __future__ import annotations

from pafl.eval.table1 import bar_summary, markdown, table_rows


def _row(world, case, policy, success, time_s, bound):
    return {"world": world, "case": case, "policy": policy, "success_rate": success, "success_ci95": (0.8, 1.0),
            "time_mean_s": time_s, "time_std_s": 0.01, "pmm_bound_s": bound,
            "time_over_pmm": time_s / bound if time_s else None, "paper_success_pct": None, "paper_time_s": None}


def test_cells_show_the_ratio_and_the_bar_names_what_misses_it():
    rows = [_row("columns", 0, "teacher_pa", 1.0, 1.10, 1.0),      # at the bar
            _row("columns", 0, "state_nonpa", 1.0, 1.30, 1.0),     # too slow: 1.30 x
            _row("columns", 1, "teacher_pa", 0.90, 1.00, 1.0),     # too few successes
            _row("columns", 1, "student_pa", 0.50, 2.00, 1.0)]     # a student: not a state policy
    md = markdown(rows, runs=20)
    assert "1.10 ± 0.01 (1.10×)" in md and "1.30 ± 0.01 (1.30×)" in md
    summary = bar_summary(rows)
    assert summary in md
    assert "1 of 3 cells" in summary
    assert "Below 95 %: Columns 1 teacher_pa." in summary
    assert "Over 1.25 × PMM: Columns 0 state_nonpa (1.30×)." in summary
    assert "student_pa" not in summary
    assert "not read" in bar_summary([rows[-1]])


def test_an_empty_table_says_so():
    assert "no rows" in markdown([], runs=20)


def test_the_classical_plan_time_is_a_column_and_slow_cells_are_read_against_it():
    classical = _row("office", 1, "classical", 0.0, None, 1.0) | {"plan_time_s": 2.0}
    rows = [classical, _row("office", 1, "teacher_pa", 1.0, 2.6, 1.0), _row("office", 2, "teacher_pa", 1.0, 1.1, 1.0)]
    md = markdown(rows, runs=20)
    assert "| PMM bound [s] | PMM plan [s] |" in md
    line = next(x for x in md.splitlines() if x.startswith("| Office | 1 |"))
    assert line.split(" | ")[3] == "2.00"  # the plan column, before the policies
    assert "| Office | 2 | 1.00 | – |" in md  # no classical row for case 2: no plan
    assert "Office 1 teacher_pa (2.60×; 1.30× plan)" in bar_summary(rows, {("office", 1): 2.0})
    assert "PMM plan" not in markdown(rows[1:], runs=20)  # without a classical row the column is left out


def test_office_is_judged_against_its_doorway_bound_with_the_straight_line_beside_it():
    """A row with a doorway bound (Office): the PMM bound column shows it, the straight-line bound sits beside it,
    and the cell's ratio and the bar read the time against the doorway bound."""
    office = table_rows("office", "teacher_pa", [{"case": 0, "runs": 20, "success_rate": 1.0, "time_mean_s": 1.50,
                                                  "time_std_s": 0.01, "pmm_bound_s": 1.00, "doorway_bound_s": 1.25}])
    columns = table_rows("columns", "teacher_pa", [{"case": 0, "runs": 20, "success_rate": 1.0, "time_mean_s": 1.10,
                                                    "time_std_s": 0.01, "pmm_bound_s": 1.00}])
    assert office[0]["time_over_pmm"] == 1.2 and "doorway_bound_s" not in columns[0]
    md = markdown(office + columns, runs=20)
    assert "| PMM bound [s] | straight-line bound [s] |" in md
    assert "| Office | 0 | 1.25 | 1.00 | 100 [84–100], 1.50 ± 0.01 (1.20×)" in md
    assert "| Columns | 0 | 1.00 | 1.00 |" in md
    assert "2 of 2 cells" in bar_summary(office + columns)  # 1.5 s is 1.5 x the straight line, 1.2 x the doorways
    assert "straight-line bound" not in markdown(columns, runs=20)
