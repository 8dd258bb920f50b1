"""The results table, beside the paper's values (paper section 3, method notes section 5)."""

from __future__ import annotations

import math
from typing import Any

import pandas as pd

LABELS = {
    "constant": "constant COM height, cycloid foot",
    "cpg": "CPG vertical COM + foot, no feedback",
    "cpg-feedback": "CPG vertical COM + foot, with feedback",
}


def _fmt(x: object, nd: int = 2) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float):
        return f"{x:.{nd}f}"
    return str(x)


#: Short condition names, so that tables fit 80 columns (the legend under each table says so).
SHORT = {"constant": "const", "cpg": "cpg", "cpg-feedback": "cpg-fb"}
LEGEND = "const: constant COM height; cpg: CPG, no feedback; cpg-fb: CPG with feedback"


def short(text: str) -> str:
    """``text`` with the condition names shortened (see :data:`SHORT`)."""
    for long, abbrev in (
        ("cpg-feedback", "cpg-fb"),
        ("constant", "const"),
        ("ZMP var", "var"),
        ("max step", "max S"),
    ):
        text = text.replace(long, abbrev)
    return text


def _table(title: str, cols: list[str], left: int) -> Any:
    """A rich table whose cells fold rather than being cut; the first ``left`` columns text."""
    from rich import box
    from rich.table import Table

    t = Table(title=title, box=box.SIMPLE_HEAD, highlight=False, caption=LEGEND)
    for i, col in enumerate(cols):
        t.add_column(col, justify="left" if i < left else "right", overflow="fold")
    return t


def _pm(row: Any, key: str, nd: int) -> tuple[str, str]:
    """A mean and its 95 % interval half-width, formatted."""
    half = (row[f"{key}_high"] - row[f"{key}_low"]) / 2
    return _fmt(float(row[key]), nd), _fmt(float(half), nd)


def means_tables(m: pd.DataFrame) -> list[Any]:
    """The means with their 95 % intervals, as two tables that fit 80 columns."""
    t1 = _table("f and the maximum step (means, +- 95 % interval)", ["protocol", "cond", "S cm",
                "done", "f N", "+-", "paper f N", "max S cm", "paper cm"], 2)  # fmt: skip
    t2 = _table("ZMP variance vs planned, cm^2 (means, +- 95 % interval)",
                ["protocol", "cond", "var x", "+-", "var y", "+-"], 2)  # fmt: skip
    for _, r in m.iterrows():
        cond = SHORT.get(str(r["condition"]), str(r["condition"]))
        done = f"{r['completed']}/{r['walks']}"
        t1.add_row(str(r["protocol"]), cond, _fmt(r["step_length_cm"], 1), done,
                   *_pm(r, "f_N", 1), _fmt(r["paper_f_N"], 1), _fmt(r["max_step_cm"], 1),
                   _fmt(r["paper_max_step_cm"], 1))  # fmt: skip
        t2.add_row(str(r["protocol"]), cond, *_pm(r, "zmp_var_x_cm2", 3),
                   *_pm(r, "zmp_var_y_cm2", 3))  # fmt: skip
    return [t1, t2]


def findings_table(f: pd.DataFrame) -> Any:
    """The paper's findings: paired ratios, their 95 % intervals and the verdicts."""
    t = _table("the paper's findings (paired ratios of means)",
               ["finding", "protocol", "paper", "ours", "95 % CI", "verdict"], 2)  # fmt: skip
    for _, r in f.iterrows():
        ci = f"{_fmt(r['ci_low'], 3)}-{_fmt(r['ci_high'], 3)}"
        t.add_row(short(str(r["finding"])), str(r["protocol"]), _fmt(r["paper_ratio"], 2),
                  _fmt(r["ratio"], 3), ci, str(r["verdict"]))  # fmt: skip
    return t


def print_tables(tables: list[Any], width: int | None = None) -> str:
    """Print rich tables (at ``width`` columns, default the terminal's) and return the text."""
    from rich.console import Console

    console = Console(width=width, record=True)
    for t in tables:
        console.print(t, markup=False)
    return console.export_text()


def print_report(m: pd.DataFrame, f: pd.DataFrame) -> str:
    """Print the means and the findings of a replicated experiment; returns the text."""
    return print_tables([*means_tables(m), findings_table(f)])


def print_sensitivity(result: dict[str, object]) -> None:
    """Print a sensitivity result: per condition, the spread of f and of the ZMP variances."""
    from rich.console import Console
    from rich.table import Table

    t = Table(title="spread under micro-perturbations (CV = std / mean)", highlight=False)
    for col in ("condition", "S cm", "done", "f N", "CV f", "CV var x", "CV var y"):
        t.add_column(col, justify="left" if col == "condition" else "right")
    conditions: dict[str, dict[str, object]] = result["conditions"]  # type: ignore[assignment]
    for c, s in conditions.items():
        f: dict[str, float] = s["f_N"]  # type: ignore[assignment]
        vx: dict[str, float] = s["zmp_var_x_cm2"]  # type: ignore[assignment]
        vy: dict[str, float] = s["zmp_var_y_cm2"]  # type: ignore[assignment]
        outcomes: dict[str, int] = s["outcomes"]  # type: ignore[assignment]
        done = f"{outcomes.get('completed', 0)}/{sum(outcomes.values())}"
        pct = [_fmt(100 * d["cv"], 1) + " %" for d in (f, vx, vy)]
        t.add_row(c, _fmt(s["step_length_cm"], 1), done, _fmt(f["mean"], 1), *pct)
    Console().print(t, markup=False)


def _value(v: object) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def print_sweep(summary: pd.DataFrame) -> None:
    """Print a sweep's summary: one row per point and condition, f and the ZMP variances."""
    from rich.console import Console
    from rich.table import Table

    fixed = {"point", "condition", "step_length_cm", "metric", "walks", "n", "mean", "std", "cv",
             "ci_low", "ci_high", "s_per_walk", "max_step_cm"}  # fmt: skip
    fields = [c for c in summary.columns if c not in fixed]
    t = Table(
        title="sweep: means of completed replicates +- 95 % interval half-width", highlight=False
    )
    heads = [f if f == "case" else f"x{i + 1}" for i, f in enumerate(fields)]  # paths: caption
    t.caption = "; ".join(f"{h} = {f}" for h, f in zip(heads, fields, strict=True) if h != f)
    for col in ("#", *heads, "condition", "S cm", "done", "f N", "+-", "CV f", "var x", "var y"):
        left = col in ("condition", *heads)
        t.add_column(col, justify="left" if left else "right", overflow="fold")
    for (point, cond, step), g in summary.groupby(
        ["point", "condition", "step_length_cm"], sort=False
    ):
        by = {r["metric"]: r for _, r in g.iterrows()}
        f, vx, vy = by["f_N"], by["zmp_var_x_cm2"], by["zmp_var_y_cm2"]
        t.add_row(
            str(point), *[_value(f[c]) for c in fields], str(cond), _fmt(step, 1),
            f"{int(f['n'])}/{int(f['walks'])}", _fmt(f["mean"], 1),
            _fmt((f["ci_high"] - f["ci_low"]) / 2, 1),
            _fmt(100 * f["cv"], 1) + " %", _fmt(vx["mean"], 3), _fmt(vy["mean"], 3),
        )  # fmt: skip
    Console().print(t, markup=False)
