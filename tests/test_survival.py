"""Survival over a grid, from one row per walk: a unit's first failure, last survived, largest
survived and area are what its walks say (also when they are not monotone); the survival
probability is the share of walks with Wilson's interval; the findings pair units and compare the
first failure and the area, say why an interval is a bound, and give no verdict without spread."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from hsrwalk.experiment.survival import (
    WALK_COLUMNS,
    robustness_findings,
    robustness_summary,
    survival_table,
    unit_table,
    why_failed,
)
from hsrwalk.stats import proportion_interval

GRID = {"t": {"low": 0.0, "high": 0.4, "resolution": 0.1}}


def _walks(outcomes: dict[tuple[str, int], str], search: str = "grid") -> pd.DataFrame:
    """Walks of test ``t`` on the grid 0..0.4: per (condition, replicate) a string of ``s``
    (survived) and ``f`` (fell), one letter per magnitude."""
    rows = [
        {"perturbation": "nominal", "condition": c, "test": "t", "kind": "push", "unit": "N*s",
         "search": search, "replicate": r, "ground": 0, "terrain_seed": -1,
         "magnitude": round(0.1 * k, 9), "survived": o == "s", "why": "" if o == "s" else "fall",
         "advance_m": 0.2}
        for (c, r), seq in outcomes.items()
        for k, o in enumerate(seq)
    ]  # fmt: skip
    return pd.DataFrame(rows, columns=list(WALK_COLUMNS))


def test_a_unit_is_what_its_walks_say():
    """Survive, survive, fall, survive, fall: the first failure is 0.2, the last survived below it
    0.1, the largest survived 0.3 (not monotone), the area 3 x 0.1; a unit that survives all is
    capped with no first failure; one that falls at once has no last survived."""
    u = unit_table(_walks({("cpg", 0): "ssfsf", ("cpg", 1): "sssss", ("cpg", 2): "fssss"}), GRID)
    a, b, c = (u.iloc[i] for i in range(3))
    assert (a["first_failure"], a["last_survived"], a["max_survived"]) == (0.2, 0.1, 0.3)
    assert a["area"] == pytest.approx(0.3) and not a["monotone"] and not a["capped"]
    assert a["why_first"] == "fall" and a["walks"] == 5
    assert math.isnan(b["first_failure"]) and b["capped"] and b["monotone"]
    assert b["last_survived"] == 0.4 and b["area"] == pytest.approx(0.5)
    assert c["first_failure"] == 0.0 and math.isnan(c["last_survived"]) and not c["monotone"]


def test_why_a_walk_failed():
    """A survivor has no reason; a fall is a fall; a walk that completed without advancing was
    blocked."""
    assert why_failed({"outcome": "completed"}, True) == ""
    assert why_failed({"outcome": "fall"}, False) == "fall"
    assert why_failed({"outcome": "completed"}, False) == "blocked"


def test_survival_is_the_share_of_walks_with_wilsons_interval():
    """At each magnitude, the share of a condition's units that survive it, with the Wilson
    interval of that count: 2 of 3 survive 0.1, 1 of 3 survive 0.2."""
    s = survival_table(_walks({("cpg", 0): "ssfsf", ("cpg", 1): "sssss", ("cpg", 2): "fsfff"}))
    row = s.set_index("magnitude").loc[0.2]
    assert (row["n"], row["survived"]) == (3, 1)
    iv = proportion_interval(1, 3)
    assert (row["p"], row["ci_low"], row["ci_high"]) == pytest.approx((1 / 3, iv.low, iv.high))
    assert s.set_index("magnitude").loc[0.1, "survived"] == 3


@pytest.mark.parametrize(("k", "n"), [(0, 8), (3, 8), (8, 8), (40, 41)])
def test_wilson_interval_is_the_closed_form(k, n):
    """Wilson's score interval: (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)."""
    z, p = 1.959963984540054, k / n
    mid, half = p + z * z / (2 * n), z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    iv = proportion_interval(k, n)
    assert (iv.low, iv.high) == pytest.approx(((mid - half) / (1 + z * z / n),
                                               (mid + half) / (1 + z * z / n)), abs=1e-9)  # fmt: skip
    assert iv.low <= p <= iv.high


def _pairs(ratio: float, n: int = 8) -> pd.DataFrame:
    """cpg's units fail at 2, cpg-feedback's ``ratio`` times later (a grid of 0.01 to 1)."""
    seqs = {}
    for r in range(n):
        base = 20 + r
        seqs[("cpg", r)] = "s" * base + "f" * (100 - base)
        top = round(base * ratio * (1 + 0.02 * (-1) ** r))
        seqs[("cpg-feedback", r)] = "s" * top + "f" * (100 - top)
    rows = _walks(seqs)
    rows["magnitude"] = (rows.groupby(["condition", "replicate"]).cumcount() * 0.01).round(9)
    return rows


def test_findings_pair_units_and_compare_first_failure_and_area():
    """Feedback units failing 1.5 times later: both measures' ratios are about 1.5, above the
    margin band, reproduced and precise; the first failure's mean is the units' mean."""
    grid = {"t": {"low": 0.0, "high": 0.99, "resolution": 0.01}}
    units = unit_table(_pairs(1.5), grid)
    f = robustness_findings(units).set_index("finding")
    first = f.loc["first failure t cpg-feedback/cpg > 1"]
    area = f.loc["survival area t cpg-feedback/cpg > 1"]
    assert first["ratio"] == pytest.approx(1.5, rel=0.03) and first["verdict"] == "reproduced"
    assert area["ratio"] == pytest.approx(first["ratio"], rel=1e-9)  # the area is 0.01 x first
    assert bool(first["precise"]) and first["n"] == 8 and first["monotone"] == 1.0
    s = robustness_summary(units).set_index(["condition", "measure"])
    cpg = units[units["condition"] == "cpg"]["first_failure"].mean()
    assert s.loc[("cpg", "first_failure"), "mean"] == pytest.approx(cpg)


def test_equal_units_give_no_verdict_and_capped_units_a_bound():
    """Identical units in two conditions: a point interval, no spread, no verdict. A unit that
    survives the whole grid enters the first failure one step past the grid's end, and the
    reason says the ratio is a bound."""
    same = unit_table(_walks({(c, r): "ssfff" for c in ("cpg", "cpg-feedback") for r in range(4)}),
                      GRID)  # fmt: skip
    f = robustness_findings(same).set_index("finding")
    assert f.loc["first failure t cpg-feedback/cpg > 1", "verdict"] == "no spread"
    capped = unit_table(_walks({("cpg", 0): "ssfff", ("cpg", 1): "sfff",
                                ("cpg-feedback", 0): "sssss", ("cpg-feedback", 1): "ssfff"}),
                        GRID)  # fmt: skip
    g = robustness_findings(capped).set_index("finding").loc["first failure t cpg-feedback/cpg > 1"]
    assert g["reason"] == "a unit survives the whole grid (raise high): the ratio is a bound"
    assert g["ratio"] == pytest.approx((0.5 + 0.2) / (0.2 + 0.1))


def test_bisect_units_compare_the_largest_survived():
    """A bisection's units are compared on the largest survived alone, named as assuming
    monotone outcomes; they have no area."""
    units = unit_table(_walks({("cpg", 0): "ssf", ("cpg-feedback", 0): "sss"}, "bisect"), GRID)
    assert units["area"].isna().all()
    f = robustness_findings(units)
    assert list(f["measure"]) == ["max_survived"]
    assert f["finding"].iloc[0].startswith("max survived (bisect: assumes monotone outcomes)")
