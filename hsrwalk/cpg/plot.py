"""Figures of CPG outputs: z_com and z_foot like the paper's Fig. 9."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from hsrwalk.cpg.matsuoka import z_com, z_foot
from hsrwalk.plotting import finish, subplots
from hsrwalk.spec.cpg import CpgParams


def plot_fig9(
    trace: np.ndarray, params: CpgParams, com_height: float, t_ss: float, path: str | Path
) -> Path:
    """Plot z_com (thick in single support, thin in double support) and z_foot of both legs.

    Args:
        trace: Rows (t [s], o1, o2), e.g. from :func:`hsrwalk.cpg.matsuoka.run_open_loop`.
        params: The CPG parameters (amplitudes and reading).
        com_height: Zc [m].
        t_ss: Single-support time [s] (only for the title).
        path: Output PNG.
    """
    t, o1, o2 = trace[:, 0], trace[:, 1], trace[:, 2]
    zc = np.array([z_com(v, com_height, params) for v in o1]) * 100
    zf = np.array([z_foot(v, params) for v in o2]) * 100
    single = o1 > 0
    fig, (ax1, ax2) = subplots(2, 1, figsize=(8, 5), sharex=True)
    ax1.plot(t, np.where(single, zc, np.nan), lw=2.5, color="C0", label="single support")
    ax1.plot(t, np.where(~single, zc, np.nan), lw=1.0, color="C0", label="double support")
    ax1.set_ylabel("z_com [cm]")
    ax1.legend(loc="lower right", fontsize=8)
    ax1.set_title(f"CPG vertical motions (Fig. 9), Tss = {t_ss:g} s")
    # alternate legs: one positive half of o2 per step
    step = np.cumsum(np.diff(np.concatenate([[0], (o2 > 0).astype(int)])) == 1)
    left = np.where((step % 2 == 1) & (o2 > 0), zf, 0.0)
    right = np.where((step % 2 == 0) & (o2 > 0), zf, 0.0)
    ax2.plot(t, left, color="C1", label="left foot")
    ax2.plot(t, right, color="C2", label="right foot")
    ax2.set_ylabel("z_foot [cm]")
    ax2.set_xlabel("time [s]")
    ax2.legend(loc="upper right", fontsize=8)
    return finish(fig, Path(path), dpi=120)
