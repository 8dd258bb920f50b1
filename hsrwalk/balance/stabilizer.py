"""The DCM stabilizer of one walk: the estimator, the DCM law and the foot damping per sample.

:func:`balance_sample` is the per-sample kernel (numba), in this order: the kinematic COM
(:func:`~hsrwalk.balance.estimator.kinematic_com`), the estimate
(:func:`~hsrwalk.balance.estimator.estimate`) and its error against the engine's truth, the DCM
law's desired ZMP (:func:`~hsrwalk.balance.dcm.dcm_law`), the COM reference's shift
(:func:`~hsrwalk.balance.dcm.com_shift`), the soles' damping angles
(:func:`~hsrwalk.balance.damping.damp_soles`) and their height difference
(:func:`~hsrwalk.balance.force_difference.force_difference`); the IK then puts the soles at their
heights moved apart (:func:`~hsrwalk.balance.force_difference.raise_soles`), and
:func:`~hsrwalk.balance.damping.ankle_turn` adds the damping angles to the ankles. :class:`Stabilizer` is its face for the Python walk loop.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.balance.damping import ankle_turn, damp_soles
from hsrwalk.balance.dcm import com_shift, dcm_law
from hsrwalk.balance.estimator import add_errors, estimate, kinematic_com, rms
from hsrwalk.balance.force_difference import force_difference, raise_soles, restore_soles
from hsrwalk.balance.state import BalanceConstants, balance_constants, new_balance
from hsrwalk.robot.inputs import robot_spec
from hsrwalk.robot.kinematics.ik import IkArgs
from hsrwalk.sim.engines.engine import Engine, Sensing
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]

#: The walk metrics of the stabilizer, NaN for an open-loop walk (:meth:`Stabilizer.metrics`).
NO_BALANCE_METRICS: dict[str, float] = {
    "dcm_error_rms_mm": float("nan"),
    "com_shift_max_mm": float("nan"),
    "est_com_rms_mm": float("nan"),
    "est_vel_rms_mps": float("nan"),
    "est_dcm_rms_mm": float("nan"),
}


@njit(cache=True)
def balance_sample(row, q, quat, forces, cops, zmp, truth, mg, c, ik, b, Rw) -> None:
    """One control sample of the stabilizer before the IK of pattern sample ``row``.

    Args:
        row: The pattern sample (:data:`~hsrwalk.gait.kernels.SAMPLE`).
        q: Measured joint angles [rad] (12,).
        quat: The IMU's torso orientation (x, y, z, w).
        forces: Each sole's FSR force [N] (2,).
        cops: Each sole's CoP [m] (2, 3).
        zmp: The FSRs' ZMP [m] (3,) (NaN in flight).
        truth: The engine's COM (x, y) [m] and velocity (x, y) [m/s], (4,).
        mg: The weight the FSRs read [N].
        c: :class:`~hsrwalk.balance.state.BalanceConstants`.
        ik: :class:`~hsrwalk.robot.kinematics.ik.IkArgs` of the controller's model.
        b: The :data:`~hsrwalk.balance.state.BALANCE` record, moved on.
        Rw: Work space (2, 6, 3, 3): the legs' joint frames, for :func:`ankle_turn`.
    """
    planned = np.empty((2, 3))
    for s in range(2):
        for i in range(3):
            planned[s, i] = row.feet[s].pos[i]
    measured = np.empty(2)
    have = kinematic_com(q, quat, forces, planned, ik, b, Rw, measured)
    zmp_ok = np.isfinite(zmp[0]) and np.isfinite(zmp[1])
    estimate(c, have, measured, zmp, zmp_ok, truth, b)
    if not b.started:
        return
    add_errors(c, truth, b)
    dcm_law(row, c, b)
    com_shift(row, zmp, zmp_ok, c, b)
    b.shift_max = max(b.shift_max, abs(b.offset[0]), abs(b.offset[1]))
    damp_soles(row, forces, cops, mg, c, b)
    force_difference(row, forces, c, b)


def balance_metrics(b: np.void) -> dict[str, float]:
    """The walk metrics of a stabilizer's record ``b``: the DCM error's rms
    ``dcm_error_rms_mm`` [mm], the COM reference's largest shift ``com_shift_max_mm`` [mm], and
    the estimate's rms errors against the engine's state: COM ``est_com_rms_mm`` [mm], velocity
    ``est_vel_rms_mps`` [m/s], DCM ``est_dcm_rms_mm`` [mm]."""
    n = int(b["n"])
    return {
        "dcm_error_rms_mm": 1e3 * rms(float(b["dcm_err"]), n),
        "com_shift_max_mm": 1e3 * float(b["shift_max"]),
        "est_com_rms_mm": 1e3 * rms(float(b["err_c"]), n),
        "est_vel_rms_mps": rms(float(b["err_v"]), n),
        "est_dcm_rms_mm": 1e3 * rms(float(b["err_xi"]), n),
    }


class Stabilizer:
    """The DCM stabilizer along one walk of the Python loop (:func:`balance_sample`).

    Args:
        spec: The walk (its ``balance``; the controller's robot gives ω and the soles).
        world: The engine (the controller's IK model; the truth the estimator is scored on).
        mg: The weight the FSRs read [N] (:func:`~hsrwalk.sim.walk.setup.weight_tare`).
    """

    def __init__(self, spec: WalkSpec, world: Engine, mg: float) -> None:
        robot = robot_spec(spec.controller)
        foot = robot.legs.foot
        self.c: BalanceConstants = balance_constants(
            spec.balance, robot.nominal.com_height, spec.sim.gravity, spec.sim.control_period,
            foot.length, foot.width,
        )  # fmt: skip
        self.ik: IkArgs = world.ik.args
        self.world, self.mg = world, mg
        self.b = new_balance()
        self.Rw = np.zeros((2, 6, 3, 3))
        self.truth = np.zeros(4)
        self.saved = np.zeros(2)

    def shift(self, row: np.void, sensed: Sensing) -> Vec:
        """The COM reference's shift (x, y) [m] for pattern sample ``row``, from the last
        sensing (and the engine's state, for the estimator's error and ``ground-truth``)."""
        com, vel = self.world.com_state()
        self.truth[:2], self.truth[2:] = com[:2], vel[:2]
        forces = np.array([sensed.left.force, sensed.right.force])
        cops = np.stack([sensed.left.cop, sensed.right.cop])
        balance_sample(
            row, sensed.q, sensed.base_quat, forces, cops, sensed.zmp, self.truth, self.mg,
            self.c, self.ik, self.b, self.Rw,
        )  # fmt: skip
        return np.array(self.b["offset"])

    def raise_soles(self, row: np.void) -> None:
        """Move the planned soles' heights of ``row`` apart by the height difference, until
        :meth:`restore_soles` (:func:`~hsrwalk.balance.force_difference.raise_soles`)."""
        raise_soles(row, self.b, self.saved)

    def restore_soles(self, row: np.void) -> None:
        """Put back the planned soles' heights of ``row``."""
        restore_soles(row, self.saved)

    def turn_ankles(self, q: Vec) -> None:
        """Add the soles' damping angles to the IK's joint angles ``q`` [rad], in place."""
        ankle_turn(self.ik.legs, self.Rw, self.b, q)

    def metrics(self) -> dict[str, Any]:
        """The walk's stabilizer metrics (:func:`balance_metrics`)."""
        return balance_metrics(self.b)
