"""`hsrwalk report RUN_DIR` as a library call: tables beside the paper's numbers, and figures."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from hsrwalk.errors import RunDirError
from hsrwalk.io import atomic_write, atomic_write_text
from hsrwalk.paper import PAPER
from hsrwalk.record.trace import read_trace
from hsrwalk.report import figures
from hsrwalk.spec.base import load_yaml, validate
from hsrwalk.spec.experiment import ExperimentSpec

REQUIRED = (
    "condition",
    "protocol",
    "step_length_cm",
    "f_N",
    "zmp_var_x_cm2",
    "zmp_var_y_cm2",
    "max_step_cm",
    "fell",
)
#: The paper's ratios between conditions, which are what can carry over to a simulation.
PAPER_RATIOS = {
    "f cpg / constant": PAPER["cpg"]["f_N"] / PAPER["constant"]["f_N"],
    "f cpg-feedback / cpg": PAPER["cpg-feedback"]["f_N"] / PAPER["cpg"]["f_N"],
    "f cpg-feedback / constant": PAPER["cpg-feedback"]["f_N"] / PAPER["constant"]["f_N"],
    "max step cpg / constant": PAPER["cpg"]["max_step_cm"] / PAPER["constant"]["max_step_cm"],
}


def load_results(run_dir: Path) -> pd.DataFrame:
    """The results table of an experiment run directory.

    Raises:
        RunDirError: Not a run directory, or its results are missing or corrupt.
    """
    if not run_dir.is_dir():
        raise RunDirError(f"{run_dir}: not a directory")
    f = run_dir / "results.csv"
    if not f.exists():
        raise RunDirError(f"{run_dir}: not an experiment run directory (no results.csv)")
    try:
        table = pd.read_csv(f)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise RunDirError(f"{f}: corrupt results file ({type(exc).__name__})") from None
    missing = [c for c in REQUIRED if c not in table.columns]
    if missing:
        raise RunDirError(f"{f}: corrupt results file (missing columns: {', '.join(missing)})")
    return table


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per protocol and condition: mean (and spread over repeats) beside the paper's values."""
    rows = []
    for (protocol, cond), g in table.groupby(["protocol", "condition"], sort=False):
        n = len(g)

        def stat(col: str, g: pd.DataFrame = g) -> tuple[float, float]:
            v = g[col].astype(float)
            return float(v.mean()), float(v.std(ddof=1)) if len(v) > 1 else math.nan

        f, f_sd = stat("f_N")
        vx, vx_sd = stat("zmp_var_x_cm2")
        vy, vy_sd = stat("zmp_var_y_cm2")
        ms, ms_sd = stat("max_step_cm")
        rows.append(
            {
                "protocol": protocol, "condition": cond, "repeats": n,
                "step_length_cm": float(g["step_length_cm"].mean()),
                "f_N": f, "f_N_sd": f_sd, "paper_f_N": PAPER.get(str(cond), {}).get("f_N", math.nan),
                "zmp_var_x_cm2": vx, "zmp_var_x_cm2_sd": vx_sd, "zmp_var_y_cm2": vy, "zmp_var_y_cm2_sd": vy_sd,
                "max_step_cm": ms, "max_step_cm_sd": ms_sd,
                "paper_max_step_cm": PAPER.get(str(cond), {}).get("max_step_cm", math.nan),
                "falls": int(g["fell"].astype(bool).sum()),
            }
        )  # fmt: skip
    return pd.DataFrame(rows)


def ratios(s: pd.DataFrame) -> pd.DataFrame:
    """Ours against the paper's ratios between conditions, per protocol."""
    rows = []
    for protocol, g in s.groupby("protocol", sort=False):
        by = {r["condition"]: r for _, r in g.iterrows()}

        def r(a: str, b: str, col: str, by: dict = by) -> float:
            if a in by and b in by and by[b][col]:
                return float(by[a][col] / by[b][col])
            return math.nan

        ours = {
            "f cpg / constant": r("cpg", "constant", "f_N"),
            "f cpg-feedback / cpg": r("cpg-feedback", "cpg", "f_N"),
            "f cpg-feedback / constant": r("cpg-feedback", "constant", "f_N"),
            "max step cpg / constant": r("cpg", "constant", "max_step_cm"),
        }
        for name, value in ours.items():
            rows.append(
                {"protocol": protocol, "ratio": name, "ours": value, "paper": PAPER_RATIOS[name]}
            )
    return pd.DataFrame(rows)


def _md(df: pd.DataFrame, floatfmt: str = ".3f") -> str:
    cols = list(df.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, row in df.iterrows():
        cells = []
        for c in cols:
            v = row[c]
            if isinstance(v, float):
                cells.append("-" if math.isnan(v) else format(v, floatfmt))
            else:
                cells.append(str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def make_report(run_dir: Path, history: Path | None = None) -> dict[str, object]:
    """Write ``report.md``, ``report.csv``, ``ratios.csv`` and ``figures/*.png`` into ``run_dir``."""
    table = load_results(run_dir)
    s = summary(table)
    rt = ratios(s)
    atomic_write(run_dir / "report.csv", lambda tmp: s.to_csv(tmp, index=False))
    atomic_write(run_dir / "ratios.csv", lambda tmp: rt.to_csv(tmp, index=False))
    figs = _figures(run_dir, table, history)
    cols = ["protocol", "condition", "step_length_cm", "f_N", "paper_f_N", "zmp_var_x_cm2", "zmp_var_y_cm2",
            "max_step_cm", "paper_max_step_cm", "falls"]  # fmt: skip
    md = [
        f"# hsrwalk report: {run_dir.name}",
        "",
        "f = sum over the seven walking steps (5 ms samples) of |F_l + F_r - m g| [N]; ZMP variance of "
        "the measured minus the planned ZMP [cm^2]; maximum step length before the knee-stretch "
        "singularity or a fall [cm]. The paper's values are from the real HSR-IX.",
        "",
        _md(s[cols]),
        "",
        "## Ratios between conditions",
        "",
        _md(rt),
        "",
        "## Figures",
        "",
        *[f"![{p.stem}](figures/{p.name})" for p in figs],
        "",
    ]
    atomic_write_text(run_dir / "report.md", "\n".join(md))
    return {"summary": s, "ratios": rt, "figures": figs}


def _figures(run_dir: Path, table: pd.DataFrame, history: Path | None) -> list[Path]:
    out = run_dir / "figures"
    made: list[Path] = []
    spec_file = run_dir / "spec.resolved.yaml"
    spec = validate(ExperimentSpec, load_yaml(spec_file)) if spec_file.exists() else None
    paper = table[
        (table["protocol"] == "paper") & (table["perturbation"] == table["perturbation"].iloc[0])
    ]
    traces: dict[str, pd.DataFrame] = {}
    for _, row in paper.iterrows():
        f = run_dir / str(row.get("walk_dir", "")) / "trace.parquet"
        if isinstance(row.get("walk_dir"), str) and f.exists():
            traces[str(row["condition"])] = read_trace(f)
    if traces and spec is not None:
        foot = (spec.robot.legs.foot.length, spec.robot.legs.foot.width)
        made.append(figures.zmp_figure(traces, foot, out / "fig07_10_12_zmp.png"))
        made.append(
            figures.grf_figure(
                traces, spec.robot.mass * spec.sim.gravity, out / "fig08_11_13_grf.png"
            )
        )
    if "cpg" in traces:
        made.append(figures.cpg_figure(traces["cpg"], out / "fig09_cpg.png"))
    if "cpg-feedback" in traces:
        made.append(figures.feedback_figure(traces["cpg-feedback"], out / "fig14_feedback.png"))
    hist = history if history is not None else (run_dir / "history.parquet")
    if hist.exists():
        made.append(figures.convergence_figure(pd.read_parquet(hist), out / "tpep_convergence.png"))
    return made


__all__ = ["load_results", "make_report", "ratios", "summary"]
