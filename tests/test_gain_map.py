"""The feedback gain map: each point paired with its law's zero-gain point, ratios of means with
intervals, the best point, and a grid without a zero point refused by name."""

from __future__ import annotations

import pandas as pd
import pytest

from hsrwalk.errors import SpecError
from hsrwalk.experiment.gain_map import best_points, gain_map, is_gain_map

FIELDS = ["cpg.feedback.law", "cpg.k_com", "cpg.k_foot", "condition"]


def _table(f: dict[tuple[str, float, float], list[float]], fell: set = frozenset()) -> pd.DataFrame:
    rows = []
    for (law, kc, kf), fs in f.items():
        for r, v in enumerate(fs):
            out = "fall" if (law, kc, kf, r) in fell else "completed"
            rows.append({"cpg.feedback.law": law, "cpg.k_com": kc, "cpg.k_foot": kf,
                         "condition": "cpg-feedback", "replicate": r, "f_N": v, "outcome": out})  # fmt: skip
    return pd.DataFrame(rows)


def test_points_pair_with_their_laws_zero():
    """The ratio is mean(f) / mean(f at (0, 0)) of the same law over the replicates both
    completed; a fallen replicate is left out of both and the point marked incomplete."""
    t = _table(
        {("absolute", 0.0, 0.0): [10.0, 20.0], ("absolute", 0.001, 0.0): [5.0, 10.0],
         ("signed", 0.0, 0.0): [40.0, 40.0], ("signed", 0.001, 0.0): [20.0, 30.0]},
        fell={("signed", 0.001, 0.0, 1)},
    )  # fmt: skip
    g = gain_map(t, FIELDS).set_index(["cpg.feedback.law", "cpg.k_com"])
    assert g.loc[("absolute", 0.001), "ratio"] == 0.5
    assert g.loc[("absolute", 0.0), "ratio"] == 1.0
    assert g.loc[("signed", 0.001), "ratio"] == 0.5  # replicate 0 only
    assert g.loc[("signed", 0.001), "completed"] == 1 and g.loc[("signed", 0.001), "n"] == 1
    best = best_points(gain_map(t, FIELDS), FIELDS)
    assert best["cpg.k_com"].tolist() == [0.001, 0.0]  # the signed point did not all complete
    assert is_gain_map(FIELDS) and not is_gain_map(["cpg.k_com", "condition"])


def test_a_clear_improvement_excludes_1():
    """Four replicates all lowered by 30 %: the interval excludes 1."""
    t = _table({("absolute", 0.0, 0.0): [10.0, 11.0, 12.0, 13.0],
                ("absolute", 0.0, 0.1): [7.0, 7.7, 8.4, 9.1]})  # fmt: skip
    g = gain_map(t, FIELDS)
    row = g[g["cpg.k_foot"] == 0.1].iloc[0]
    assert row["ratio"] == pytest.approx(0.7) and row["excludes_1"]


def test_a_grid_without_zero_is_refused():
    """Without the (0, 0) point there is nothing to pair with: a one-line error naming the grid."""
    t = _table({("absolute", 0.001, 0.0): [1.0, 2.0]})
    with pytest.raises(SpecError) as exc:
        gain_map(t, FIELDS)
    assert str(exc.value) == "sweep.grid: cpg.k_com and cpg.k_foot need the point (0, 0)"


def test_the_map_table_prints_whole_at_80_columns():
    """The sweep command's gain-map table: per map its best point and how many points lie
    below and above 1, every cell whole at 80 columns."""
    from hsrwalk.report.tables import gain_map_table, print_tables

    t = _table({("absolute", 0.0, 0.0): [10.0, 11.0, 12.0, 13.0],
                ("absolute", 0.0, 0.1): [7.0, 7.7, 8.4, 9.1],
                ("signed", 0.0, 0.0): [10.0, 11.0, 12.0, 13.0],
                ("signed", -0.001959, -0.000165): [12.0, 13.2, 14.4, 15.6]})  # fmt: skip
    text = print_tables([gain_map_table(gain_map(t, FIELDS), FIELDS)], width=80)
    assert max(len(line) for line in text.splitlines()) <= 80 and "…" not in text
    assert "absolute" in text and "0.700" in text and "-0.001959" not in text  # best: 0 (ratio 1)
