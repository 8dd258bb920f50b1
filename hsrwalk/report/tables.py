"""The results table, beside the paper's values (paper section 3, method notes section 5)."""

from __future__ import annotations

import math

import pandas as pd

#: The paper's results: f [N] over seven steps and the maximum step length [cm].
PAPER = {
    "constant": {"f_N": 15341.43, "max_step_cm": 5.5},
    "cpg": {"f_N": 20199.36, "max_step_cm": 6.5},
    "cpg-feedback": {"f_N": 13513.12, "max_step_cm": 6.5},
}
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

    t = Table(title="hsrwalk results", highlight=False)
    for col in (
        "repeat",
        "protocol",
        "condition",
        "S [cm]",
        "f [N]",
        "ZMP var x [cm^2]",
        "ZMP var y [cm^2]",
        "max step [cm]",
        "fell",
        "outcome",
    ):
        t.add_column(col, justify="right" if "[" in col else "left")
    for _, r in table.iterrows():
        t.add_row(
            str(r["perturbation"]), str(r["protocol"]), str(r["condition"]), _fmt(r["step_length_cm"], 1),
            _fmt(r["f_N"]), _fmt(r["zmp_var_x_cm2"], 4), _fmt(r["zmp_var_y_cm2"], 4),
            _fmt(r["max_step_cm"], 1) + ("+" if r["max_step_capped"] else ""), str(r["fell"]), str(r["outcome"]),
        )  # fmt: skip
    Console().print(t, markup=False)
