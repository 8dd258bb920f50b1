"""report.sweep_map: a sweep over two numeric fields as heat maps of the completed share and the
ZMP's standard deviation over the completed walks."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from hsrwalk.report.sweep_map import cells, numeric_fields, sweep_map_figure


def _table() -> pd.DataFrame:
    rows = []
    for case in ("flat", "pushed"):
        for kp in (1.0, 2.0):
            for adm in (0.0, 3.0):
                for r in range(4):
                    done = not (case == "pushed" and kp == 1.0 and r < 3)
                    rows.append({"case": case, "balance.k_p": kp, "balance.com_admittance": adm,
                                 "condition": "cpg+dcm", "replicate": r,
                                 "outcome": "completed" if done else "fall",
                                 "zmp_var_x_cm2": 1.0 + r, "zmp_var_y_cm2": 1.0 + r})  # fmt: skip
    return pd.DataFrame(rows)


def test_cells_give_the_completed_share_and_the_sd_of_completed_walks():
    """A cell's share is completed / walks, and its sd the mean of sqrt((var x + var y) / 2) over
    the completed walks only: sqrt(r + 1) for replicates r = 0..3, or r = 3 alone."""
    t = _table()
    c = cells(t[t["case"] == "pushed"], "balance.k_p", "balance.com_admittance")
    low = c[c["balance.k_p"] == 1.0].iloc[0]
    assert low["walks"] == 4 and low["completed"] == 0.25
    assert low["zmp_sd_cm"] == pytest.approx(2.0)
    high = c[c["balance.k_p"] == 2.0].iloc[0]
    assert high["completed"] == 1.0
    assert high["zmp_sd_cm"] == pytest.approx(sum(math.sqrt(r + 1) for r in range(4)) / 4)


def test_cells_of_a_point_that_never_completes_have_no_sd():
    """No completed walk: share 0 and a NaN sd (drawn as "-")."""
    t = _table()
    t["outcome"] = "fall"
    assert cells(t, "balance.k_p", "balance.com_admittance")["zmp_sd_cm"].isna().all()


def test_the_map_takes_the_numeric_fields_and_a_panel_per_other_combination(tmp_path):
    """Rows and columns are the first two numeric fields; case and condition make the panels;
    a sweep of one numeric field is refused in one line."""
    t = _table()
    fields = ["case", "balance.k_p", "balance.com_admittance", "condition"]
    assert numeric_fields(t, fields) == ["balance.k_p", "balance.com_admittance"]
    path = sweep_map_figure(t, fields, tmp_path / "map.png")
    assert path.stat().st_size > 10_000
    with pytest.raises(
        ValueError, match=r"^a sweep map needs two numeric swept fields, got \['balance\.k_p'\]$"
    ):
        sweep_map_figure(t, ["case", "balance.k_p"], tmp_path / "one.png")
