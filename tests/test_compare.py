"""hsrwalk report RUN_A RUN_B: both runs' means and verdicts aligned, disagreements marked, 80
columns."""

from __future__ import annotations

import pandas as pd
import pytest

from hsrwalk.report.compare import make_comparison, run_labels

from .test_report import _assert_whole_at_80, _table


@pytest.fixture()
def runs(tmp_path):
    a, b = tmp_path / "bullet", tmp_path / "other"
    a.mkdir()
    b.mkdir()
    t = _table()
    fb = t["condition"] == "cpg-feedback"
    # +-1 % of replicate-to-replicate spread in the feedback walks, so that the intervals are
    # not points (which give no verdict)
    t.loc[fb, "f_N"] = t.loc[fb, "f_N"] * (1.0 + 0.01 * (-1.0) ** t.loc[fb, "replicate"])
    t.to_csv(a / "results.csv", index=False)
    t.loc[fb, "f_N"] = t.loc[fb, "f_N"] * 1400.0 / 900.0  # feedback now raises f over cpg's 1300
    t.to_csv(b / "results.csv", index=False)
    return a, b


def test_findings_side_by_side_with_agreement(runs):
    """Each finding has both runs' ratios; a flipped verdict is marked as a disagreement, the
    others agree, and the files land in RUN_A."""
    a, b = runs
    c = make_comparison(a, b)
    assert c["labels"] == ("bullet", "other") == run_labels(a, b)
    f = c["findings"].set_index(["finding", "protocol"])
    row = f.loc[("f cpg-feedback/cpg < 1", "paper")]
    assert row["ratio_bullet"] == pytest.approx(900.0 / 1300.0, rel=0.01)
    assert row["ratio_other"] == pytest.approx(1400.0 / 1300.0, rel=0.01)
    assert (row["verdict_bullet"], row["verdict_other"]) == ("reproduced", "contradicted")
    assert not row["agree"]
    assert bool(f.loc[("f cpg/constant > 1", "paper"), "agree"])
    m = c["means"].set_index(["protocol", "condition", "metric"])
    assert m.loc[("paper", "cpg-feedback", "f_N"), "mean_other"] == pytest.approx(
        1400.0 * sum(pd.Series([1.0, 1.1, 0.95, 1.05, 0.9, 1.02])) / 6, rel=0.01
    )
    for name in ("compare-other.md", "compare-other.csv", "compare-other-means.csv"):
        assert (a / name).exists()


def test_comparison_tables_whole_at_80_columns(runs):
    """Both comparison tables print every cell whole at 80 columns; the protocols of the flipped
    finding carry the disagreement mark, an agreeing one does not."""
    from hsrwalk.report.tables import compare_findings_table, compare_means_table

    c = make_comparison(*runs)
    labels = c["labels"]
    text = _assert_whole_at_80(
        [compare_means_table(c["means"], labels), compare_findings_table(c["findings"], labels)]
    )
    assert "* paper" in text and "* common" in text and "  search" in text


def test_report_command_with_two_runs(runs):
    """`hsrwalk report A B` exits 0 and names the comparison it wrote."""
    from typer.testing import CliRunner

    from hsrwalk.cli import app

    a, b = runs
    result = CliRunner().invoke(app, ["report", str(a), str(b)], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    assert f"wrote {a / 'compare-other.md'}" in result.output
