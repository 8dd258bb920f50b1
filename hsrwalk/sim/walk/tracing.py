"""The per-sample trace of a walk: what was planned, what the CPG did, what the robot sensed.

:class:`TraceWriter` fills one row per control sample into a preallocated array; :meth:`frame`
adds the measured whole-body COM (from the measured joint angles and torso pose) and returns the
table. Columns are in SI units; ``phase`` and ``support`` are integer codes into :data:`PHASES` and
:data:`SUPPORTS`.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from hsrwalk.gait.mwpg import Sample
from hsrwalk.robot.kinematics.ik import BodySolution
from hsrwalk.robot.kinematics.rotations import bullet_quat_matrix
from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.urdf import joint_names
from hsrwalk.sim.engines.engine import Sensing
from hsrwalk.sim.walk.vertical import CpgOutputs

Vec = NDArray[np.float64]
PHASES = ("init", "single", "double", "final", "rest")
SUPPORTS = ("both", "left", "right")

_SCALARS = (
    "t", "phase", "support", "step",
    "com_plan_x", "com_plan_y", "com_plan_z", "com_x", "com_y", "com_z",
    "zmp_plan_x", "zmp_plan_y", "zmp_x", "zmp_y",
    "cop_l_x", "cop_l_y", "cop_r_x", "cop_r_y",
    "F_l", "F_r", "grf_error",
    "o1", "o2", "feed1", "feed2", "z_com_plan", "z_foot_plan",
    "foot_l_x", "foot_l_y", "foot_l_z", "foot_l_yaw", "foot_r_x", "foot_r_y", "foot_r_z", "foot_r_yaw",
    "base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw",
    "stretch", "push_x", "push_y", "push_z",
    "dcm_x", "dcm_y", "dcm_ref_x", "dcm_ref_y", "zmp_des_x", "zmp_des_y", "com_est_x", "com_est_y",
    "com_shift_x", "com_shift_y", "sole_dz",
)  # fmt: skip
#: The stabilizer's columns (NaN open loop): the measured and reference DCM, the desired ZMP, the
#: estimated COM and the COM reference's shift (x, y) [m], and the soles' commanded height
#: difference, left minus right [m] (:mod:`hsrwalk.balance`).
BALANCE_TRACE = _SCALARS[_SCALARS.index("dcm_x") :]
_NO_BALANCE = (np.nan,) * len(BALANCE_TRACE)
_I_COM = _SCALARS.index("com_x")  # the measured COM's columns
_I_REST = _SCALARS.index("zmp_plan_x")  # the scalars after it
_I_ARRAYS = len(_SCALARS)  # fsr_l, fsr_r, qref, q
#: Columns of a rollout trace, SI units (phase and support as integer codes into PHASES/SUPPORTS).
TRACE_COLUMNS: tuple[str, ...] = (
    *_SCALARS,
    *(f"fsr_l_{i}" for i in range(4)),
    *(f"fsr_r_{i}" for i in range(4)),
    *(f"qref_{n}" for n in joint_names()),
    *(f"q_{n}" for n in joint_names()),
)
_COL = {name: i for i, name in enumerate(TRACE_COLUMNS)}


class TraceWriter:
    """Rows of :data:`TRACE_COLUMNS`, one per control sample.

    Args:
        n_max: The most samples the walk can have.
    """

    def __init__(self, n_max: int) -> None:
        self.rows = np.full((n_max, len(TRACE_COLUMNS)), np.nan)
        self.k = 0

    def add(
        self,
        smp: Sample,
        com: Vec,
        s: Sensing,
        sol: BodySolution,
        cpg: CpgOutputs,
        lift: tuple[float, float],
        grf_error: float,
        push: Vec | None = None,
        balance: np.void | None = None,
    ) -> None:
        """One sample's row.

        Args:
            smp: The pattern's sample (plan, feet, phase).
            com: The COM target given to the IK [m].
            s: The sensing after the physics steps.
            sol: The IK solution sent to the joints.
            cpg: The CPG's outputs and feedback of this sample.
            lift: The planned COM height and swing-foot lift [m].
            grf_error: F_l + F_r - m g [N].
            push: The push on the torso's COM through this sample (world frame) [N]; None: 0.
            balance: The stabilizer's record after this sample's step
                (:data:`~hsrwalk.balance.state.BALANCE`); None: open loop (NaN).
        """
        row = self.rows[self.k]
        # scalars up to the measured COM, which :meth:`frame` fills from the pose columns
        row[:_I_COM] = (smp.t, PHASES.index(smp.phase), SUPPORTS.index(smp.support), smp.step, *com)
        row[_I_REST:_I_ARRAYS] = (
            smp.zmp[0], smp.zmp[1], s.zmp[0], s.zmp[1],
            s.left.cop[0], s.left.cop[1], s.right.cop[0], s.right.cop[1],
            s.left.force, s.right.force, grf_error,
            cpg.o1, cpg.o2, cpg.feed1, cpg.feed2, *lift,
            *smp.left.pos, smp.left.yaw, *smp.right.pos, smp.right.yaw,
            *s.base_pos, *s.base_quat, sol.stretch, *(push if push is not None else (0.0,) * 3),
            *(_balance_row(balance) if balance is not None else _NO_BALANCE),
        )  # fmt: skip
        row[_I_ARRAYS : _I_ARRAYS + 4] = s.left.fsr
        row[_I_ARRAYS + 4 : _I_ARRAYS + 8] = s.right.fsr
        row[_I_ARRAYS + 8 : _I_ARRAYS + 20] = sol.q
        row[_I_ARRAYS + 20 : _I_ARRAYS + 32] = s.q
        self.k += 1

    def frame(self, model: RobotModel) -> pd.DataFrame:
        """The trace so far, with the measured whole-body COM filled in."""
        rows = self.rows[: self.k]
        fill_measured_com(model, rows)
        trace = pd.DataFrame(rows, columns=list(TRACE_COLUMNS))
        for col in ("phase", "support", "step"):
            trace[col] = trace[col].astype("int8" if col != "step" else "int16")
        return trace


def _balance_row(b: np.void) -> tuple[float, ...]:
    """The :data:`BALANCE_TRACE` values of a stabilizer's record."""
    return (*b["xi"], *b["xi_ref"], *b["p_d"], *b["c"], *b["offset"], b["dz"])


def fill_measured_com(model: RobotModel, rows: Vec) -> None:
    """Whole-body COM from the measured joint angles and torso pose [m], into the trace rows."""
    base = rows[:, [_COL["base_x"], _COL["base_y"], _COL["base_z"]]]
    quat = rows[:, [_COL["base_qx"], _COL["base_qy"], _COL["base_qz"], _COL["base_qw"]]]
    q = rows[:, _I_ARRAYS + 20 : _I_ARRAYS + 32]
    for k in range(len(rows)):
        R = np.array(bullet_quat_matrix(quat[k])).reshape(3, 3)
        rows[k, _I_COM:_I_REST] = base[k] + R @ model.com_local(q[k])
