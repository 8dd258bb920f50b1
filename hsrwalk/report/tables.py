"""The results table, beside the paper's values (paper section 3, method notes section 5)."""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import TYPE_CHECKING, Any

import pandas as pd

from hsrwalk.experiment.findings import FACTORS, LEVEL

if TYPE_CHECKING:
    from hsrwalk.cpg.analysis import CpgAnalysis
    from hsrwalk.robot.model import RobotModel
    from hsrwalk.sim.engines.stand import StandReport

LABELS = {
    "constant": "constant COM height, cycloid foot",
    "cpg": "CPG vertical COM + foot, no feedback",
    "cpg-feedback": "CPG vertical COM + foot, with feedback",
    "constant-mean": "constant COM height at the CPG walk's mean",
    "constant-low": "constant COM height at the CPG walk's lowest",
    "cpg-com": "CPG vertical COM, cycloid foot (ablation)",
    "cpg-foot": "constant COM height, CPG foot (ablation)",
}


def _fmt(x: object, nd: int = 2) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if isinstance(x, float):
        return f"{x:.{nd}f}"
    return str(x)


#: Short condition names, so that tables fit 80 columns (the legend under each table says so).
_OPEN_LOOP = {
    "constant": "const", "cpg": "cpg", "cpg-feedback": "cpg-fb", "constant-mean": "const-mean",
    "constant-low": "const-low", "cpg-com": "cpg-com", "cpg-foot": "cpg-foot",
}  # fmt: skip
SHORT = {**_OPEN_LOOP, **{f"{k}+dcm": f"{v}+dcm" for k, v in _OPEN_LOOP.items()}}
LEGEND = (
    "const: constant COM height; cpg: CPG, no feedback; cpg-fb: CPG with feedback; "
    "const-mean, const-low: constant at the CPG walk's mean, lowest height; cpg-com, cpg-foot: "
    "the CPG's COM, foot alone; +dcm: under the DCM stabilizer"
)


def short(text: str) -> str:
    """``text`` with the condition names shortened (see :data:`SHORT`)."""
    for long, abbrev in (
        ("cpg-feedback", "cpg-fb"),
        ("constant", "const"),
        ("ZMP var", "var"),
        ("max step ", "max S "),
    ):
        text = text.replace(long, abbrev)
    return text


def _table(title: str, cols: list[str], left: int) -> Any:
    """A results table (condition legend below) whose cells fold rather than being cut; the
    first ``left`` columns text."""
    from rich import box

    return _plain_table(title, cols, cols[:left], box=box.SIMPLE_HEAD, caption=LEGEND)


def _plain_table(title: str, cols: list[str], text: Collection[str], **kwargs: Any) -> Any:
    """A rich table whose cells fold rather than being cut; the ``text`` columns left-justified,
    the others (numbers) right-justified. ``kwargs`` go to :class:`rich.table.Table`."""
    from rich.table import Table

    t = Table(title=title, highlight=False, **kwargs)
    for col in cols:
        t.add_column(col, justify="left" if col in text else "right", overflow="fold")
    return t


def _pm(row: Any, key: str, nd: int) -> tuple[str, str]:
    """A mean and its 95 % interval half-width, formatted."""
    half = (row[f"{key}_high"] - row[f"{key}_low"]) / 2
    return _fmt(float(row[key]), nd), _fmt(float(half), nd)


def means_tables(m: pd.DataFrame) -> list[Any]:
    """The means with their 95 % intervals, as two tables that fit 80 columns."""
    t1 = _table("f and the maximum step (means, +- 95 % interval)", ["protocol", "cond", "S cm",
                "done", "f N", "+-", "paper\nf N", "max S\ncm", "paper\ncm"], 2)  # fmt: skip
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


def phase_table(pm: pd.DataFrame) -> Any:
    """f by gait phase and the CPG's lag behind the gait (:func:`hsrwalk.report.report.phase_means`)."""
    t = _table("f by gait phase, N (means); CPG lag behind touchdown, ms",
               ["protocol", "cond", "f", "touch", "lift", "single", "double", "other", "lag"], 2)  # fmt: skip
    parts = ("f_touchdown_N", "f_liftoff_N", "f_single_N", "f_double_N", "f_other_N")
    for _, r in pm.iterrows():
        cond = SHORT.get(str(r["condition"]), str(r["condition"]))
        t.add_row(str(r["protocol"]), cond, _fmt(r["f_N"], 0),
                  *(_fmt(r.get(c, math.nan), 0) for c in parts), _fmt(r.get("cpg_lag_mean_ms", math.nan), 1))  # fmt: skip
    return t


#: Short names of the drawn factors (:data:`~hsrwalk.experiment.findings.FACTORS`) in tables.
FACTOR_LABELS = dict(
    zip(FACTORS, ("COM x", "COM y", "mass", "mass L-R", "pad k", "pad c", "servo Kp", "friction",
                  "FSR noise", "thigh", "shank", "hips", "ankle h", "sole L", "sole W", "zeros",
                  "joint c", "joint fric", "FSR gain"),
        strict=True)
)  # fmt: skip


#: A factor is named among a finding's main factors when it explains at least this share.
SHARE_SHOWN = 0.2


def sensitivity_wide(sens: pd.DataFrame) -> pd.DataFrame:
    """One row per finding and protocol: n, the ratio's spread and each factor's share of it."""
    rows = []
    for (finding, protocol), g in sens.groupby(["finding", "protocol"], sort=False):
        shares = dict(zip(g["factor"], g["share"], strict=True))
        ps = dict(zip(g["factor"], g["p"] if "p" in g else [math.nan] * len(g), strict=True))
        rows.append(
            {"finding": finding, "protocol": protocol, "n": int(g["n"].iloc[0]),
             "ratio_sd": float(g["ratio_sd"].iloc[0]),
             **{FACTOR_LABELS[k]: shares.get(k, math.nan) for k in FACTORS},
             **{f"p {FACTOR_LABELS[k]}": ps.get(k, math.nan) for k in FACTORS}}
        )  # fmt: skip
    return pd.DataFrame(rows)


def main_factors(row: pd.Series) -> str:
    """A :func:`sensitivity_wide` row in words: the ratio's sd and the factors explaining at least
    :data:`SHARE_SHOWN` of its variance, largest first (e.g. ``sd 0.123: pad c 0.61``), each
    marked ``?`` when its permutation test does not put it below p = 0.05 (exploratory)."""
    shares = row[list(FACTOR_LABELS.values())].astype(float)
    top = shares[shares >= SHARE_SHOWN].sort_values(ascending=False)
    sure = {k: float(row.get(f"p {k}", math.nan)) < LEVEL for k in top.index}
    named = ", ".join(f"{k} {v:.2f}{'' if sure[k] else '?'}" for k, v in top.items())
    return f"sd {row['ratio_sd']:.3f}: " + (named or f"none >= {SHARE_SHOWN:g}")


def shares_table(wide: pd.DataFrame) -> Any:
    """Model replicates: per finding, the ratio's spread (sd) and the drawn factors that explain
    most of its variance (see :func:`main_factors`)."""
    t = _table("which uncertainty matters (first-order shares of each finding's variance; "
               "?: exploratory, permutation p >= 0.05)",
               ["finding", "protocol", "n", "sd and main factors"], 2)  # fmt: skip
    for _, r in wide.iterrows():
        t.add_row(short(str(r["finding"])), str(r["protocol"]), str(r["n"]), main_factors(r))
    return t


def print_report(
    m: pd.DataFrame,
    f: pd.DataFrame,
    sens: pd.DataFrame | None = None,
    pm: pd.DataFrame | None = None,
) -> str:
    """Print the means and the findings of a replicated experiment, for model replicates the
    sensitivity (:func:`hsrwalk.experiment.findings.sensitivity`), and (``pm``) f by gait phase;
    returns the text."""
    extra = []
    if sens is not None:
        extra.append(shares_table(sensitivity_wide(sens)))
    if pm is not None and len(pm):
        extra.append(phase_table(pm))
    return print_tables([*means_tables(m), findings_table(f), *extra])


def robot_table(name: str, model: RobotModel, com_height: float, report: StandReport) -> Any:
    """`hsrwalk robot`: mass, height, nominal COM height and the standing test of a robot.

    Args:
        name: The robot's name.
        model: Its kinematic model (mass [kg], height [m]).
        com_height: The nominal COM height Zc [m].
        report: The standing test's result.
    """
    t = _plain_table(f"robot {name}", ["quantity", "value"], ["quantity"])
    t.add_row("mass [kg]", f"{model.mass:.4f}")
    t.add_row("height [cm]", f"{100 * model.height():.2f}")
    t.add_row("nominal COM height Zc [cm]", f"{100 * com_height:.2f}")
    t.add_row("standing: max |F_l+F_r-mg| after settle [N]", f"{report.max_grf_error:.3g}")
    t.add_row("standing: ZMP inside support", str(report.zmp_inside))
    t.add_row("standing: torso drift [mm]", f"{1000 * report.drift:.3f}")
    t.add_row("standing: outcome", report.outcome or "stood")
    return t


def cpg_table(result: CpgAnalysis, duration: float, t_ss: float, t_ds: float) -> Any:
    """`hsrwalk cpg`: both oscillators' half periods, peak times and amplitudes beside the targets.

    Args:
        result: The open-loop analysis.
        duration: Open-loop time [s].
        t_ss: Single-support time Tss [s] (the positive half's target).
        t_ds: Double-support time Tds [s] (the negative half's target).
    """
    t = _plain_table(
        f"CPG open loop, {duration:g} s",
        ["quantity", "o1 (COM)", "o2 (foot)", "target"],
        ["quantity"],
    )
    rows = [
        ("positive half [s]", "positive_half_s", t_ss),
        ("negative half [s]", "negative_half_s", t_ds),
        ("start to maximum [s]", "time_to_max_s", t_ss / 2),
        ("start to minimum [s]", "time_to_min_s", t_ds / 2),
        ("amplitude, first period", "amplitude_first", 1.0),
        ("amplitude, final period", "amplitude_final", 1.0),
    ]
    for label, key, target in rows:
        t.add_row(
            label, f"{getattr(result.o1, key):.4f}", f"{getattr(result.o2, key):.4f}", f"{target:g}"
        )
    return t


def constraints_line(result: CpgAnalysis) -> str:
    """The constraints c1..c12 of a CPG analysis on one line, e.g. ``c1=+0.0012  c2=...``."""
    cons = "  ".join(f"c{i + 1}={v:+.4f}" for i, v in enumerate(result.constraints))
    return f"constraints: {cons}"


def metrics_table(m: dict[str, Any]) -> Any:
    """`hsrwalk simulate`: one walk's outcome, f and ZMP variances (``metrics.json``'s keys)."""
    t = _plain_table(
        f"{m['condition']} walk, S = {m['step_length_cm']:g} cm", ["metric", "value"], ["metric"]
    )
    rows = [
        ("outcome", str(m["outcome"])),
        ("steps completed", str(m["n_steps"])),
        ("f = sum |F_l + F_r - m g| [N]", f"{m['f_N']:.2f}"),
        ("ZMP variance x (vs planned) [cm^2]", f"{m['zmp_var_x_cm2']:.4f}"),
        ("ZMP variance y (vs planned) [cm^2]", f"{m['zmp_var_y_cm2']:.4f}"),
        ("fell", str(m["fell"])),
        ("singularity", str(m["singularity"])),
    ]
    dcm = m.get("dcm_error_rms_mm")
    if dcm is not None and math.isfinite(dcm):  # a stabilized walk
        rows += [
            ("DCM error rms (xi - xi_ref) [mm]", f"{dcm:.2f}"),
            ("COM reference shift, largest [mm]", f"{m['com_shift_max_mm']:.2f}"),
            ("estimator: COM error rms [mm]", f"{m['est_com_rms_mm']:.2f}"),
            ("estimator: DCM error rms [mm]", f"{m['est_dcm_rms_mm']:.2f}"),
        ]
    for k, v in rows:
        t.add_row(k, v)
    return t


def sensitivity_table(result: dict[str, object]) -> Any:
    """A sensitivity result: per condition, the spread of f and of the ZMP variances."""
    cols = ["condition", "S cm", "done", "f N", "CV f", "CV var x", "CV var y"]
    t = _plain_table("spread under micro-perturbations (CV = std / mean)", cols, ["condition"])
    conditions: dict[str, dict[str, object]] = result["conditions"]  # type: ignore[assignment]
    for c, s in conditions.items():
        f: dict[str, float] = s["f_N"]  # type: ignore[assignment]
        vx: dict[str, float] = s["zmp_var_x_cm2"]  # type: ignore[assignment]
        vy: dict[str, float] = s["zmp_var_y_cm2"]  # type: ignore[assignment]
        outcomes: dict[str, int] = s["outcomes"]  # type: ignore[assignment]
        done = f"{outcomes.get('completed', 0)}/{sum(outcomes.values())}"
        pct = [_fmt(100 * d["cv"], 1) + " %" for d in (f, vx, vy)]
        t.add_row(c, _fmt(s["step_length_cm"], 1), done, _fmt(f["mean"], 1), *pct)
    return t


def print_sensitivity(result: dict[str, object]) -> str:
    """Print :func:`sensitivity_table`; returns the text."""
    return print_tables([sensitivity_table(result)])


def _value(v: object) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def sweep_table(summary: pd.DataFrame) -> Any:
    """A sweep's summary: one row per point and condition, f and the ZMP variances."""
    from rich import box

    fixed = {"point", "condition", "step_length_cm", "metric", "walks", "n", "mean", "std", "cv",
             "ci_low", "ci_high", "s_per_walk", "max_step_cm"}  # fmt: skip
    fields = [c for c in summary.columns if c not in fixed]
    heads = [f if f == "case" else f"x{i + 1}" for i, f in enumerate(fields)]  # paths: caption
    cols = ["#", *heads, "cond", "S cm", "done", "f N", "+-", "CV f", "var x", "var y"]
    legend = [f"{h} = {f}" for h, f in zip(heads, fields, strict=True) if h != f]
    t = _plain_table(
        "sweep: means of completed replicates +- 95 % interval half-width", cols, [*heads, "cond"],
        box=box.SIMPLE_HEAD, collapse_padding=True, pad_edge=False, caption="; ".join([*legend, LEGEND]),
    )  # fmt: skip
    for (point, cond, step), g in summary.groupby(
        ["point", "condition", "step_length_cm"], sort=False
    ):
        by = {r["metric"]: r for _, r in g.iterrows()}
        f, vx, vy = by["f_N"], by["zmp_var_x_cm2"], by["zmp_var_y_cm2"]
        t.add_row(
            str(point), *[_value(f[c]) for c in fields], SHORT.get(str(cond), str(cond)), _fmt(step, 1),
            f"{int(f['n'])}/{int(f['walks'])}", _fmt(f["mean"], 1),
            _fmt((f["ci_high"] - f["ci_low"]) / 2, 1),
            _fmt(100 * f["cv"], 1) + " %", _fmt(vx["mean"], 3), _fmt(vy["mean"], 3),
        )  # fmt: skip
    return t


def gain_map_table(gmap: pd.DataFrame, fields: list[str]) -> Any:
    """A gain map's summary: per map, its best point (all walks completed) and the points whose
    interval excludes 1 on either side (:mod:`hsrwalk.experiment.gain_map`)."""
    from hsrwalk.experiment.gain_map import GAINS, best_points, map_groups, maps

    groups = map_groups(gmap, fields)
    from rich import box

    t = _plain_table("gain map: f with feedback / f without, paired with the zero-gain point",
                     ["map", "best k_com", "k_foot", "ratio", "95 % CI", "<1", ">1", "fail"],
                     ["map"], box=box.SIMPLE_HEAD, collapse_padding=True, pad_edge=False,
                     caption="<1, >1: points whose 95 % interval lies below, above 1; fail: points with a "
                     "walk that did not complete")  # fmt: skip
    for col in t.columns:  # about 70 characters: nothing needs folding
        col.no_wrap = True
    best = dict(maps(best_points(gmap, fields), groups))
    for key, g in maps(gmap, groups):
        b = best.get(key)
        row = b.iloc[0] if b is not None and len(b) else None
        below = int((g["excludes_1"] & (g["ratio"] < 1)).sum())
        above = int((g["excludes_1"] & (g["ratio"] > 1)).sum())
        cells = ("-",) * 4 if row is None else (
            f"{row[GAINS[0]]:.4g}", f"{row[GAINS[1]]:.4g}", _fmt(row["ratio"], 3),
            f"{_fmt(row['ci_low'], 3)}-{_fmt(row['ci_high'], 3)}",
        )  # fmt: skip
        failed = int((g["completed"] < g["walks"]).sum())
        t.add_row("/".join(str(v) for v in key) or "-", *cells, str(below), str(above), str(failed))
    return t


def print_sweep(
    summary: pd.DataFrame, gmap: pd.DataFrame | None = None, fields: list[str] | None = None
) -> str:
    """Print :func:`sweep_table`, or for a gain map :func:`gain_map_table`; returns the text."""
    if gmap is not None and fields is not None:
        return print_tables([gain_map_table(gmap, fields)])
    return print_tables([sweep_table(summary)])


def compare_findings_table(f: pd.DataFrame, labels: tuple[str, str]) -> Any:
    """Two runs' findings: under each finding (and the paper's ratio, as run "paper"), per protocol
    one row per run with its ratio, 95 % interval and verdict; ``*`` before a protocol marks
    verdicts that differ."""
    t = _table("the paper's findings in two runs (paired ratios of means)",
               ["finding, protocol", "run", "ours", "95 % CI", "verdict"], 2)  # fmt: skip
    for finding, g in f.groupby("finding", sort=False):
        paper = _fmt(float(g["paper_ratio"].iloc[0]), 2)
        t.add_row(short(str(finding)), "paper", paper, "", "")
        for i, (_, r) in enumerate(g.iterrows()):
            for k, label in enumerate(labels):
                ci = f"{_fmt(r[f'ci_low_{label}'], 3)}-{_fmt(r[f'ci_high_{label}'], 3)}"
                last = i == len(g) - 1 and k == len(labels) - 1
                mark = "  " if r["agree"] else "* "
                t.add_row(f"{mark}{r['protocol']}" if k == 0 else "", label,
                          _fmt(r[f"ratio_{label}"], 3), ci, str(r[f"verdict_{label}"]),
                          end_section=last)  # fmt: skip
    t.caption = LEGEND + "; * verdicts differ"
    return t


def compare_means_table(m: pd.DataFrame, labels: tuple[str, str]) -> Any:
    """Two runs' means (f, ZMP variances, maximum step) with 95 % interval half-widths."""
    names = {"f_N": "f N", "zmp_var_x_cm2": "var x", "zmp_var_y_cm2": "var y",
             "max_step_cm": "max S cm"}  # fmt: skip
    a, b = labels
    t = _table("means in two runs (+- 95 % interval)",
               ["proto", "cond", "metric", a, "+-", b, "+-"], 3)  # fmt: skip
    for _, r in m.iterrows():
        nd = 1 if r["metric"] in ("f_N", "max_step_cm") else 3
        cells = []
        for label in labels:
            half = (r[f"ci_high_{label}"] - r[f"ci_low_{label}"]) / 2
            cells += [_fmt(float(r[f"mean_{label}"]), nd), _fmt(float(half), nd)]
        t.add_row(str(r["protocol"]), SHORT.get(str(r["condition"]), str(r["condition"])),
                  names[str(r["metric"])], *cells)  # fmt: skip
    return t


#: How the robustness tables name the summary's measures.
MEASURE_SHORT = {"first_failure": "first fail", "last_survived": "last ok",
                 "max_survived": "max ok", "area": "area",
                 "eta_first_failure": "eta first"}  # fmt: skip


def robustness_tables(summary: pd.DataFrame, found: pd.DataFrame) -> list[Any]:
    """The robustness protocol's measures per test and condition (means with 95 % intervals)
    and its findings (paired ratios), as two tables that fit 80 columns."""
    t1 = _table("disturbance survived (means over the units, +- 95 % interval)",
                ["test", "cond", "measure", "unit", "n", "mean", "+-"], 4)  # fmt: skip
    for _, r in summary.iterrows():
        half = (r["ci_high"] - r["ci_low"]) / 2
        t1.add_row(str(r["test"]), SHORT.get(str(r["condition"]), str(r["condition"])),
                   MEASURE_SHORT.get(str(r["measure"]), str(r["measure"])), str(r["unit"]),
                   str(r["n"]), _fmt(r["mean"], 4), _fmt(half, 4))  # fmt: skip
    t2 = _table("robustness findings: paired ratios (claim: > 1)",
                ["measure, test, ratio", "ratio", "95 % CI", "+-%", "verdict"], 1)  # fmt: skip
    for _, r in found.iterrows():
        name = short(str(r["finding"])).removesuffix(" > 1")
        name = name.replace(" (bisect: assumes monotone outcomes)", " (bisect)")
        ci = f"{_fmt(r['ci_low'], 3)}-{_fmt(r['ci_high'], 3)}"
        half = _fmt(100 * r["half_width"], 0) if math.isfinite(r["half_width"]) else "-"
        t2.add_row(name, _fmt(r["ratio"], 3), ci, half, str(r["verdict"]))
    return [t1, t2]
