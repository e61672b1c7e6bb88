"""docs/results.md is generated: make results (pafl.cli.results) renders it unchanged from the shipped JSON."""

from __future__ import annotations

from pafl.cli.results import PAGE, render


def test_make_results_regenerates_the_page_unchanged():
    assert PAGE.read_text() == render(), "docs/results.md differs from what its JSON gives: run make results"


def test_the_page_is_short():
    assert PAGE.read_text().count("\n") <= 400


def test_readme_and_findings_stay_short():
    root = PAGE.parents[1]
    readme = (root / "README.md").read_text().splitlines()
    assert len(readme) <= 100 and max(len(line) for line in readme) <= 200
    assert (root / "docs" / "findings.md").read_text().count("\n") <= 300
