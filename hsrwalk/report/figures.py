"""The paper's figures drawn from our runs (PNG, written atomically)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hsrwalk.geometry import sole_corners
from hsrwalk.plotting import finish, save, subplots
from hsrwalk.report.tables import LABELS, SHORT
from hsrwalk.spec.experiment import ORDER as CONDITIONS


def _walking(tr: pd.DataFrame) -> pd.DataFrame:
    return tr[tr["phase"].isin([1, 2])]


def zmp_figure(traces: dict[str, pd.DataFrame], foot: tuple[float, float], path: Path) -> Path:
    """Measured and planned ZMP against the footprints, one panel per condition (Figs. 7, 10, 12)."""
    fig, axes = subplots(len(traces), 1, figsize=(9, 2.6 * len(traces)), squeeze=False)
    for ax, (cond, tr) in zip(axes[:, 0], traces.items(), strict=True):
        for side, color in (("l", "0.55"), ("r", "0.75")):
            poses = tr[
                [f"foot_{side}_x", f"foot_{side}_y", f"foot_{side}_z", f"foot_{side}_yaw"]
            ].to_numpy()
            grounded = np.unique(
                np.round(poses[np.abs(poses[:, 2]) < 1e-9][:, [0, 1, 3]], 6), axis=0
            )
            for x, y, yaw in grounded:
                c = sole_corners(x, y, yaw, *foot) * 100
                ax.fill(c[:, 0], c[:, 1], color=color, alpha=0.35, lw=0.8, ec="0.3")
        w = _walking(tr)
        ax.plot(100 * w["zmp_plan_x"], 100 * w["zmp_plan_y"], color="C2", lw=1, label="planned ZMP")
        ax.plot(100 * w["zmp_x"], 100 * w["zmp_y"], color="C3", lw=0.8, label="measured ZMP")
        ax.set_aspect("equal")
        ax.set_title(LABELS.get(cond, cond), fontsize=9)
        ax.set_ylabel("y [cm]")
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("x [cm]")
    return finish(fig, path, "Measured ZMP against the footprints (paper Figs. 7, 10, 12)")


def grf_figure(traces: dict[str, pd.DataFrame], mg: float, path: Path) -> Path:
    """Left and right GRFs over the walk, one panel per condition (Figs. 8, 11, 13)."""
    fig, axes = subplots(len(traces), 1, figsize=(9, 2.3 * len(traces)), sharex=True, squeeze=False)
    for ax, (cond, tr) in zip(axes[:, 0], traces.items(), strict=True):
        ax.plot(tr["t"], tr["F_l"], lw=0.8, label="F_l")
        ax.plot(tr["t"], tr["F_r"], lw=0.8, label="F_r")
        ax.plot(tr["t"], tr["F_l"] + tr["F_r"], lw=0.6, color="0.3", label="F_l + F_r")
        ax.axhline(mg, color="k", ls="--", lw=0.6, label="m g")
        ax.set_ylabel("GRF [N]")
        ax.set_title(LABELS.get(cond, cond), fontsize=9)
        ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.005, 1.0), borderaxespad=0.0)
    axes[-1, 0].set_xlabel("time [s]")
    return finish(fig, path, "Left and right GRFs (paper Figs. 8, 11, 13)")


def cpg_figure(tr: pd.DataFrame, path: Path) -> Path:
    """The CPG's z_com and z_foot during a walk (Fig. 9)."""
    w = _walking(tr)
    fig, (a1, a2) = subplots(2, 1, figsize=(9, 4.5), sharex=True)
    single = w["phase"] == 1
    a1.plot(
        w["t"],
        np.where(single, 100 * w["z_com_plan"], np.nan),
        lw=2.4,
        color="C0",
        label="single support",
    )
    a1.plot(
        w["t"],
        np.where(~single, 100 * w["z_com_plan"], np.nan),
        lw=1.0,
        color="C0",
        label="double support",
    )
    a1.set_ylabel("z_com [cm]")
    a1.legend(fontsize=7)
    a2.plot(w["t"], 100 * w["foot_l_z"], label="left foot", color="C1")
    a2.plot(w["t"], 100 * w["foot_r_z"], label="right foot", color="C2")
    a2.set_ylabel("z_foot [cm]")
    a2.set_xlabel("time [s]")
    a2.legend(fontsize=7)
    return finish(fig, path, "Vertical COM and foot trajectories from the CPG (paper Fig. 9)")


def feedback_figure(tr: pd.DataFrame, path: Path) -> Path:
    """The feedback signals feed_1^e and feed_2^e during the walk (Fig. 14)."""
    w = _walking(tr)
    fig, ax = subplots(figsize=(9, 3))
    ax.plot(w["t"], w["feed1"], lw=0.8, label="feed_1 (k_com |F_l+F_r-mg|)")
    ax.plot(w["t"], w["feed2"], lw=0.8, label="feed_2 (k_foot |F_l+F_r-mg|)")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("feedback [1]")
    ax.legend(fontsize=7)
    return finish(fig, path, "Sensory feedback signals in the CPG (paper Fig. 14)")


def convergence_figure(history: pd.DataFrame, path: Path) -> Path:
    """TPEP convergence: best f and its largest constraint violation per evaluation count."""
    fig, (a1, a2) = subplots(2, 1, figsize=(8, 4.5), sharex=True)
    for phase, style in ((1, "-"), (2, "-")):
        h = history[history["phase"] == phase]
        a1.plot(h["n_evals"], h["best_f"], style, label=f"phase {phase}")
        a2.semilogy(
            h["n_evals"], np.maximum(h["max_violation"], 1e-12), style, label=f"phase {phase}"
        )
    a1.set_ylabel("best f [N]")
    a2.set_ylabel("max |c_i|")
    a2.set_xlabel("walks simulated")
    a1.legend(fontsize=7)
    return finish(fig, path, "TPEP convergence")


def _axis_values(summary: pd.DataFrame, field: str) -> tuple[str, list[Any], bool]:
    """The summary column of a swept field, its values in order, and whether they are numeric."""
    col = "step_length_cm" if field == "step_length" else field
    values = list(dict.fromkeys(summary[col].tolist()))
    numeric = all(isinstance(v, int | float) and not isinstance(v, bool) for v in values)
    return col, values, numeric


def sweep_figures(
    out: Path, summary: pd.DataFrame, fields: list[str], table: pd.DataFrame | None = None
) -> list[Path]:
    """One :func:`sweep_figure` per swept field (the condition aside) into ``out/figures``, named
    ``sweep-<field>.png`` (dots as underscores); with the walks ``table`` and two or more numeric
    fields swept, :func:`~hsrwalk.report.sweep_map.sweep_map_figure` (``sweep-map.png``) instead;
    for a gain map (both feedback gains swept, and
    the sweep's walks ``table`` given), :func:`gain_map_figure` and ``gain-map.csv`` instead
    (:func:`hsrwalk.experiment.gain_map.write_gain_map`)."""
    from hsrwalk.experiment.gain_map import is_gain_map, write_gain_map
    from hsrwalk.report.sweep_map import numeric_fields, sweep_map_figure

    if table is not None and is_gain_map(fields):  # the map; a line per gain pair would not read
        gmap = write_gain_map(out, table, fields)
        return [gain_map_figure(gmap, fields, out / "figures" / "gain-map.png")]
    if table is not None and len(numeric_fields(table, fields)) >= 2:  # nor a line per point
        return [sweep_map_figure(table, fields, out / "figures" / "sweep-map.png")]
    return [
        sweep_figure(summary, f, out / "figures" / f"sweep-{f.replace('.', '_')}.png")
        for f in fields
        if f != "condition"
    ]


def _map_panel(ax: Any, g: pd.DataFrame, axes: tuple[list[float], list[float]], norm: Any) -> Any:
    """One map's heatmap of ratios on ``ax``, each cell written (bold where the 95 % interval
    excludes 1, "x" where a walk did not complete; see :func:`gain_map_figure`)."""
    from hsrwalk.experiment.gain_map import GAINS

    kc, kf = axes
    grid = np.full((len(kf), len(kc)), np.nan)
    for _, r in g.iterrows():
        i, j = kf.index(r[GAINS[1]]), kc.index(r[GAINS[0]])
        grid[i, j] = r["ratio"]
        text = "x" if r["completed"] < r["walks"] else f"{r['ratio']:.2f}"
        weight = "bold" if r["excludes_1"] and text != "x" else "normal"
        ax.text(j, i, text, ha="center", va="center", fontsize=6, weight=weight)
    im = ax.imshow(grid, origin="lower", cmap="RdBu_r", norm=norm, aspect="auto")
    ax.set_xticks(range(len(kc)), [f"{v:.4g}" for v in kc], rotation=60, fontsize=7)
    ax.set_yticks(range(len(kf)), [f"{v:.4g}" for v in kf], fontsize=7)
    ax.set_xlabel("k_com [1/N]")
    return im


def gain_map_figure(gmap: pd.DataFrame, fields: list[str], path: Path, title: str = "") -> Path:
    """Heatmaps of f with feedback relative to f without, over (k_com, k_foot), a panel per
    combination of the other swept fields (e.g. the law): every cell's ratio (bold where the 95 %
    interval excludes 1, "x" where not every walk completed), a ring at the best point; the colour
    scale is clipped to [0.4, 2.5]."""
    from matplotlib.colors import LogNorm

    from hsrwalk.experiment.gain_map import GAINS, best_points, map_groups, maps

    groups = map_groups(gmap, fields)
    panels = maps(gmap, groups)
    axes_values = (sorted(set(gmap[GAINS[0]])), sorted(set(gmap[GAINS[1]])))
    norm = LogNorm(vmin=0.4, vmax=2.5, clip=True)
    fig, axs = subplots(
        1, len(panels), figsize=(5.0 * len(panels) + 1.0, 4.6), squeeze=False,
        constrained_layout=True,
    )  # fmt: skip
    best = dict(maps(best_points(gmap, fields), groups))
    for ax, (key, g) in zip(axs[0], panels, strict=True):
        im = _map_panel(ax, g, axes_values, norm)
        for _, r in best.get(key, g.iloc[:0]).iterrows():
            x, y = axes_values[0].index(r[GAINS[0]]), axes_values[1].index(r[GAINS[1]])
            ax.plot(x, y, "o", ms=18, mfc="none", color="k")
        ax.set_title(", ".join(str(v) for v in key) or "map", fontsize=9)
    axs[0][0].set_ylabel("k_foot [1/N]")
    bar = fig.colorbar(im, ax=axs[0].tolist(), label="f with feedback / f without")
    ticks = [0.5, 0.7, 1.0, 1.4, 2.0]
    bar.set_ticks(ticks, labels=[f"{t:g}" for t in ticks])
    bar.minorticks_off()
    fig.suptitle(title or "f with feedback / f without (bold: 95 % interval excludes 1; x: a walk "
                 "did not complete; ring: best)", fontsize=9)  # fmt: skip
    return save(fig, path)


def sweep_figure(summary: pd.DataFrame, field: str, path: Path) -> Path:
    """Mean and 95 % interval of f and of the ZMP variances against one swept field, one line per
    combination of the other swept fields and the condition; the CV of f below."""
    col, values, numeric = _axis_values(summary, field)
    others = [
        c for c in summary.columns
        if c not in ("point", col, "metric", "walks", "n", "mean", "std", "cv", "ci_low",
                     "ci_high", "s_per_walk", "step_length_cm", "max_step_cm")
    ]  # fmt: skip
    if col != "step_length_cm" and summary["step_length_cm"].nunique() > 1:
        others.append("step_length_cm")
    fig, axes = subplots(2, 2, figsize=(10, 6.5))
    panels = (("f_N", "f [N]"), ("zmp_var_x_cm2", "ZMP var x [cm^2]"),
              ("zmp_var_y_cm2", "ZMP var y [cm^2]"))  # fmt: skip
    x_of = {v: (v if numeric else i) for i, v in enumerate(values)}
    for key, g in summary.groupby(others, sort=False) if others else [((), summary)]:
        label = ", ".join(str(k) for k in (key if isinstance(key, tuple) else (key,)))
        for ax, (metric, name) in zip(axes.flat, panels, strict=False):
            m = g[g["metric"] == metric]
            x = [x_of[v] for v in m[col]]
            err = [m["mean"] - m["ci_low"], m["ci_high"] - m["mean"]]
            ax.errorbar(x, m["mean"], yerr=err, marker="o", ms=3, capsize=3, label=label)
            ax.set_ylabel(name)
        m = g[g["metric"] == "f_N"]
        axes[1, 1].plot([x_of[v] for v in m[col]], 100 * m["cv"], marker="o", ms=3, label=label)
    axes[1, 1].set_ylabel("CV of f [%]")
    for ax in axes.flat:
        ax.set_xlabel(field)
        if not numeric:
            ax.set_xticks(range(len(values)), [str(v) for v in values], fontsize=7)
        elif min(values) > 0 and max(values) / min(values) > 20:
            ax.set_xscale("log")
    axes[0, 0].legend(fontsize=7)
    return finish(fig, path, f"sweep over {field}: means with 95 % bootstrap intervals")


def grf_band_figure(traces: dict[str, list[pd.DataFrame]], path: Path) -> Path:
    """F_l + F_r - m g over the walk: the mean over the replicates with their min-max band, one
    panel per condition (the spread that one walk cannot show)."""
    fig, axes = subplots(len(traces), 1, figsize=(9, 2.3 * len(traces)), sharex=True, squeeze=False)
    for ax, (cond, trs) in zip(axes[:, 0], traces.items(), strict=True):
        n = min(len(tr) for tr in trs)
        err = np.array([tr["grf_error"].to_numpy()[:n] for tr in trs])
        t = trs[0]["t"].to_numpy()[:n]
        ax.fill_between(t, err.min(axis=0), err.max(axis=0), color="C0", alpha=0.3, lw=0,
                        label=f"min-max over {len(trs)} replicates")  # fmt: skip
        ax.plot(t, err.mean(axis=0), lw=0.7, color="C0", label="mean")
        ax.set_ylabel("F_l+F_r-mg [N]")
        ax.set_title(LABELS.get(cond, cond), fontsize=9)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel("time [s]")
    return finish(fig, path, "GRF error across the replicates (paper protocol)")


def f_box_figure(table: pd.DataFrame, path: Path) -> Path:
    """Box plots of f, one panel per condition (each with its own scale, so the spread shows),
    one box per protocol, every completed walk as a dot."""
    done = table[table["outcome"] == "completed"]
    conds = [c for c in CONDITIONS if c in set(table["condition"])]
    protocols = list(dict.fromkeys(table["protocol"]))
    fig, axes = subplots(1, len(conds), figsize=(3.4 * len(conds), 3.4), squeeze=False)
    for ax, cond in zip(axes[0], conds, strict=True):
        d = done[done["condition"] == cond]
        data = [d[d["protocol"] == p]["f_N"].to_numpy() for p in protocols]
        ax.boxplot(data, showfliers=False)
        steps = [d[d["protocol"] == p]["step_length_cm"].mean() for p in protocols]
        ax.set_xticks(range(1, len(protocols) + 1),
                      [f"{p}\nS {s:.1f} cm" for p, s in zip(protocols, steps, strict=True)])  # fmt: skip
        for i, v in enumerate(data, start=1):
            jitter = np.linspace(-0.12, 0.12, len(v)) if len(v) > 1 else np.zeros(len(v))
            ax.plot(i + jitter, v, "o", ms=3, color="C3", alpha=0.7)
        ax.set_title(LABELS.get(cond, cond), fontsize=8)
        ax.set_ylabel("f [N]")
    return finish(fig, path, "f over the replicates, per condition and protocol")


#: f's parts (:data:`hsrwalk.sim.walk.phases.F_PARTS`) as results.csv names them, and their labels.
F_PART_COLUMNS = {
    "f_touchdown_N": "touchdown", "f_liftoff_N": "lift-off", "f_single_N": "single support",
    "f_double_N": "double support", "f_other_N": "weight shift, closing",
}  # fmt: skip


def f_phases_figure(table: pd.DataFrame, path: Path) -> Path:
    """Stacked bars of f's mean parts by gait phase (:mod:`hsrwalk.sim.walk.phases`), one bar per
    condition and protocol, over the completed walks."""
    done = table[table["outcome"] == "completed"]
    groups = [
        (p, c) for p in dict.fromkeys(done["protocol"]) for c in CONDITIONS
        if len(done[(done["protocol"] == p) & (done["condition"] == c)])
    ]  # fmt: skip
    fig, ax = subplots(figsize=(1.3 * len(groups) + 2.5, 3.6))
    bottom = np.zeros(len(groups))
    for col, label in F_PART_COLUMNS.items():
        rows = [done[(done["protocol"] == p) & (done["condition"] == c)] for p, c in groups]
        v = np.array([r[col].mean() for r in rows])
        ax.bar(range(len(groups)), v, bottom=bottom, label=label)
        bottom += v
    names = [f"{SHORT.get(c, c)}\n{p}" for p, c in groups]
    ax.set_xticks(range(len(groups)), names, fontsize=8)
    ax.set_ylabel("f [N]")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title("f by gait phase (means over the replicates)", fontsize=10)
    return finish(fig, path)


#: Tests per row of the survival figure.
SURVIVAL_COLUMNS = 3


def survival_figure(survival: pd.DataFrame, units: pd.DataFrame, path: Path) -> Path:
    """Survival against the disturbance's magnitude, one cell per test (in the spec's order).

    Top of a cell: per condition, the share of the walks that survive each magnitude of the grid
    (from the walks, ``robustness_survival.csv``) with Wilson's 95 % band. Below it: each unit's
    first failure (``robustness.csv``), one row of dots per condition; a unit that survives the
    whole grid is an open circle past its end. Heights are drawn in mm.
    """
    tests = list(dict.fromkeys(units["test"])) or list(dict.fromkeys(survival["test"]))
    conds = [c for c in CONDITIONS if c in set(survival["condition"])]
    units_of = dict(zip(survival["test"], survival["unit"], strict=False))
    rows = -(-len(tests) // SURVIVAL_COLUMNS)
    cols = min(len(tests), SURVIVAL_COLUMNS)
    fig, axes = subplots(2 * rows, cols, figsize=(4.2 * cols, 4.6 * rows), squeeze=False,
                         gridspec_kw={"height_ratios": [2.3, 1] * rows})  # fmt: skip
    for j, test in enumerate(tests):
        top, bottom = axes[2 * (j // cols), j % cols], axes[2 * (j // cols) + 1, j % cols]
        scale = 1e3 if units_of.get(test) == "m" else 1.0
        for i, cond in enumerate(conds):
            s = survival[(survival["test"] == test) & (survival["condition"] == cond)]
            s = s.groupby("magnitude", sort=True)[["survived", "n"]].sum()
            x, p = s.index.to_numpy(float) * scale, (s["survived"] / s["n"]).to_numpy(float)
            lo, hi = _wilson(s["survived"].to_numpy(int), s["n"].to_numpy(int))
            top.step(x, p, where="mid", color=f"C{i}", label=SHORT.get(cond, cond), lw=1.4)
            top.fill_between(x, lo, hi, step="mid", color=f"C{i}", alpha=0.07, lw=0)
            _first_failures(bottom, units, test, cond, i, scale)
        top.set_title(test, fontsize=9)
        top.set_ylabel("share surviving", fontsize=8)
        top.set_ylim(-0.03, 1.03)
        bottom.set_yticks(range(len(conds)), [SHORT.get(c, c) for c in conds], fontsize=6)
        bottom.set_ylim(-0.6, len(conds) - 0.4)
        u = units[units["test"] == test]
        right = float((u["high"] + 1.5 * u["resolution"]).max()) * scale if len(u) else None
        if right is not None:
            top.set_xlim(top.get_xlim()[0], max(top.get_xlim()[1], right))
        bottom.set_xlim(top.get_xlim())
        unit = "mm" if scale != 1.0 else units_of.get(test, "")
        bottom.set_xlabel(f"magnitude [{unit}]; dots: each unit's first failure", fontsize=8)
    for k in range(len(tests), rows * cols):
        axes[2 * (k // cols), k % cols].set_axis_off()
        axes[2 * (k // cols) + 1, k % cols].set_axis_off()
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(conds), fontsize=8, frameon=False)
    fig.suptitle("share of walks surviving each magnitude (95 % Wilson band), and each unit's "
                 "first failure", fontsize=10)  # fmt: skip
    fig.tight_layout(rect=(0, 0.04, 1, 0.97))
    return save(fig, path)


def _wilson(k: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Wilson's 95 % interval of each ``k / n``."""
    from hsrwalk.stats import proportion_interval

    ivs = [proportion_interval(int(a), int(b)) for a, b in zip(k, n, strict=True)]
    return np.array([v.low for v in ivs]), np.array([v.high for v in ivs])


def _first_failures(
    ax: Any, units: pd.DataFrame, test: str, cond: str, row: int, scale: float = 1.0
) -> None:
    """One condition's first failures (times ``scale``) as a row of dots (open circles past the
    grid: capped)."""
    u = units[(units["test"] == test) & (units["condition"] == cond)]
    capped = u["capped"].astype(bool).to_numpy()
    x = scale * np.where(capped, u["high"] + u["resolution"], u["first_failure"]).astype(float)
    jitter = np.linspace(-0.25, 0.25, len(x)) if len(x) > 1 else np.zeros(len(x))
    ax.plot(x[~capped], row + jitter[~capped], "o", ms=3, color=f"C{row}", alpha=0.8)
    ax.plot(x[capped], row + jitter[capped], "o", ms=4, mfc="none", color=f"C{row}")
