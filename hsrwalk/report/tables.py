"""The results table, beside the paper's values (paper section 3, method notes section 5)."""

from __future__ import annotations

import math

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


def print_results(table: pd.DataFrame) -> None:
    """Print the experiment's results (one row per repeat, condition and protocol)."""
    from rich.console import Console
    from rich.table import Table

    repeats = table["perturbation"].nunique() > 1
    t = Table(
        title="hsrwalk results (f = sum |F_l+F_r-mg| in N, ZMP variances in cm^2)", highlight=False
    )
    cols = [
        *(["repeat"] if repeats else []),
        "protocol",
        "condition",
        "S cm",
        "f N",
        "var x",
        "var y",
        "max S cm",
        "outcome",
    ]
    for col in cols:
        t.add_column(
            col,
            justify="left" if col in ("repeat", "protocol", "condition", "outcome") else "right",
        )
    for _, r in table.iterrows():
        cells = [
            str(r["protocol"]), str(r["condition"]), _fmt(r["step_length_cm"], 1), _fmt(r["f_N"], 1),
            _fmt(r["zmp_var_x_cm2"], 3), _fmt(r["zmp_var_y_cm2"], 3),
            _fmt(r["max_step_cm"], 1) + ("+" if r["max_step_capped"] else ""), str(r["outcome"]),
        ]  # fmt: skip
        t.add_row(*([str(r["perturbation"])] if repeats else []), *cells)
    Console().print(t, markup=False)


def print_report(summary: pd.DataFrame, ratios: pd.DataFrame) -> None:
    """Print the report's tables: ours beside the paper's, and the ratios between conditions."""
    from rich.console import Console
    from rich.table import Table

    console = Console()
    t = Table(title="hsrwalk against Hong & Lee 2016", highlight=False)
    for col in (
        "protocol",
        "condition",
        "S cm",
        "f N",
        "paper f N",
        "ZMPvar x cm2",
        "ZMPvar y cm2",
        "max step cm",
        "paper cm",
        "falls",
    ):
        t.add_column(col, justify="left" if col in ("protocol", "condition") else "right")
    for _, r in summary.iterrows():
        sd = "" if math.isnan(r["f_N_sd"]) else f" +-{r['f_N_sd']:.0f}"
        t.add_row(
            str(r["protocol"]), str(r["condition"]), _fmt(r["step_length_cm"], 1), _fmt(r["f_N"], 1) + sd,
            _fmt(r["paper_f_N"], 1), _fmt(r["zmp_var_x_cm2"], 3), _fmt(r["zmp_var_y_cm2"], 3),
            _fmt(r["max_step_cm"], 1), _fmt(r["paper_max_step_cm"], 1), str(r["falls"]),
        )  # fmt: skip
    console.print(t, markup=False)
    t2 = Table(title="ratios between conditions", highlight=False)
    for col in ("protocol", "ratio", "ours", "paper"):
        t2.add_column(col)
    for _, r in ratios.iterrows():
        t2.add_row(str(r["protocol"]), str(r["ratio"]), _fmt(r["ours"], 3), _fmt(r["paper"], 3))
    console.print(t2, markup=False)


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
