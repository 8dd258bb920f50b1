"""A sweep over two or more numeric fields as heat maps: which points walk, and how well.

A line per combination of the other fields (:func:`hsrwalk.report.figures.sweep_figure`) stops
reading beyond a few lines; a gain sweep such as ``experiments/sweep-dcm.yaml`` has dozens. Here
the first two numeric fields are a panel's rows and columns, and every combination of the others
(the case, the condition, further fields) a panel of its own. A cell's colour is the share of its
walks that completed; its text is the ZMP's standard deviation about the plan over the completed
walks, sqrt((var x + var y) / 2) [cm] ("-" when none completed).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hsrwalk.plotting import save, subplots

#: Panels per row of the figure.
COLUMNS = 4


def numeric_fields(table: pd.DataFrame, fields: list[str]) -> list[str]:
    """The swept fields with numeric values (not ``case``, ``condition``), in sweep order."""
    return [
        f for f in fields
        if f not in ("case", "condition") and pd.api.types.is_numeric_dtype(table[f])
    ]  # fmt: skip


def cells(table: pd.DataFrame, rows: str, cols: str) -> pd.DataFrame:
    """Per (``rows``, ``cols``) value: walks, the completed share [1] and the ZMP's standard
    deviation over the completed walks [cm] (NaN when none completed)."""
    done = table["outcome"] == "completed"
    sd = np.sqrt((table["zmp_var_x_cm2"] + table["zmp_var_y_cm2"]) / 2).where(done)
    frame = pd.DataFrame({rows: table[rows], cols: table[cols], "done": done, "sd": sd})
    g = frame.groupby([rows, cols])
    return pd.DataFrame(
        {"walks": g.size(), "completed": g["done"].mean(), "zmp_sd_cm": g["sd"].mean()}
    ).reset_index()


def _panel(ax: Any, c: pd.DataFrame, rows: str, cols: str, title: str) -> Any:
    ys, xs = sorted(set(c[rows])), sorted(set(c[cols]))
    share = np.full((len(ys), len(xs)), np.nan)
    for y, x, done, sd in zip(c[rows], c[cols], c["completed"], c["zmp_sd_cm"], strict=True):
        i, j = ys.index(y), xs.index(x)
        share[i, j] = done
        text = "-" if math.isnan(sd) else f"{sd:.2f}"
        ax.text(j, i, text, ha="center", va="center", fontsize=7,
                color="white" if done < 0.5 else "black")  # fmt: skip
    im = ax.imshow(share, origin="lower", cmap="viridis", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(xs)), [f"{v:.4g}" for v in xs], fontsize=7)
    ax.set_yticks(range(len(ys)), [f"{v:.4g}" for v in ys], fontsize=7)
    ax.set_xlabel(cols, fontsize=8)
    ax.set_ylabel(rows, fontsize=8)
    ax.set_title(title, fontsize=8)
    return im


def sweep_map_figure(table: pd.DataFrame, fields: list[str], path: Path) -> Path:
    """Heat maps of the sweep's walks ``table`` over its first two numeric ``fields``, a panel
    per combination of the other fields (see the module docstring).

    Raises:
        ValueError: Fewer than two numeric fields are swept.
    """
    num = numeric_fields(table, fields)
    if len(num) < 2:
        raise ValueError(f"a sweep map needs two numeric swept fields, got {num}")
    rows, cols = num[0], num[1]
    rest = [f for f in fields if f not in (rows, cols)]
    groups = list(table.groupby(rest, sort=False)) if rest else [((), table)]
    n = len(groups)
    ncols = min(COLUMNS, n)
    nrows = math.ceil(n / ncols)
    fig, axs = subplots(nrows, ncols, figsize=(3.4 * ncols + 1.0, 3.0 * nrows + 0.6),
                        squeeze=False, constrained_layout=True)  # fmt: skip
    im = None
    for ax, (key, g) in zip(axs.flat, groups, strict=False):
        im = _panel(ax, cells(g, rows, cols), rows, cols, _title(rest, key))
    for ax in list(axs.flat)[n:]:
        ax.set_visible(False)
    fig.colorbar(im, ax=axs, shrink=0.6, label="share of walks completed")
    fig.suptitle("colour: share completed; text: ZMP sd about the plan [cm], completed walks",
                 fontsize=10)  # fmt: skip
    return save(fig, path)


def _title(fields: list[str], key: Any) -> str:
    """A panel's title: the case and condition as they are, the other fields named (the last
    part of a dotted path)."""
    keys = key if isinstance(key, tuple) else (key,)
    plain = [str(k) for f, k in zip(fields, keys, strict=True) if f in ("case", "condition")]
    named = [f"{f.rpartition('.')[2]} {k}" for f, k in zip(fields, keys, strict=True)
             if f not in ("case", "condition")]  # fmt: skip
    return "\n".join(x for x in (", ".join(plain), ", ".join(named)) if x)
