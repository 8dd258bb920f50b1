"""The stabilizer's state between control samples and the constants it reads (numba records).

:data:`BALANCE` holds what the estimator (:mod:`hsrwalk.balance.estimator`), the DCM law
(:mod:`hsrwalk.balance.dcm`) and the foot damping (:mod:`hsrwalk.balance.damping`) carry from one
control sample to the next, and the sums of their errors that the walk's metrics report.
:func:`balance_constants` turns a :class:`~hsrwalk.spec.balance.BalanceSpec` into the numbers the
kernels read, in SI units (the spec's gains are in the robot's units of ω and Zc).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from hsrwalk.spec.balance import BalanceSpec

F8, I8, B1 = np.float64, np.int64, np.bool_

#: The stabilizer's state: the estimated COM (x, y) [m] and velocity [m/s]; each sole's anchor
#: (its sole frame's world position when it touched down, leg odometry) [m] and whether it is
#: anchored; whether the estimate has started; the DCM error's integral [m s]; the COM
#: reference's shift [m] and its rate [m/s]; each sole's damping angles about the world's x and
#: y [rad]; the last measured and reference DCM and desired ZMP [m]; and the sums of squared
#: errors against the ground truth (COM [m²], velocity [m²/s²], DCM [m²]) and of the DCM error
#: [m²] over ``n`` samples; the largest |shift| of the COM reference [m]; the soles' commanded
#: height difference, left minus right [m] (:mod:`hsrwalk.balance.force_difference`).
BALANCE = np.dtype(
    [
        ("c", F8, 2), ("v", F8, 2), ("anchor", F8, (2, 3)), ("anchored", I8, 2),
        ("started", B1), ("integral", F8, 2), ("offset", F8, 2), ("offset_vel", F8, 2),
        ("ankle", F8, (2, 2)), ("xi", F8, 2), ("xi_ref", F8, 2), ("p_d", F8, 2),
        ("n", I8), ("err_c", F8), ("err_v", F8), ("err_xi", F8), ("dcm_err", F8),
        ("shift_max", F8), ("dz", F8),
    ]
)  # fmt: skip


class BalanceConstants(NamedTuple):
    """What the kernels read of the balance spec and the robot, in SI units.

    Attributes:
        dcm: Whether the DCM law acts (else the walk is open loop).
        ground_truth: Whether the estimate is the engine's state (else the kinematic one).
        omega: ω = √(g / Zc) [1/s], Zc the controller's nominal COM height.
        dt: The control period [s].
        k_p: DCM gain [1].
        k_i: DCM integral gain [1/s].
        integral_limit: Largest |integral| per axis [m s].
        admittance: COM admittance gain on the measured ZMP's error [1/s²].
        lipm: Share of the LIPM's acceleration in the COM reference's shift [1].
        com_damping: Damping of the shift [1/s].
        com_limit: Largest COM reference shift per axis [m].
        alpha: The filter's position gain [1].
        beta: Its velocity gain [1].
        damping: Foot damping gain [rad/s per m of CoP error at full weight].
        leak: The damping angles' return rate [1/s].
        ankle_limit: Largest damping angle [rad].
        force_gain: Foot force difference gain [m/s per share of the total force].
        force_leak: The height difference's return rate [1/s].
        height_limit: Largest |height difference| of the soles [m].
        length: Sole length [m].
        width: Sole width [m].
        saturate: Whether a shift the legs cannot reach shrinks (else the walk ends there).
    """

    dcm: bool
    ground_truth: bool
    omega: float
    dt: float
    k_p: float
    k_i: float
    integral_limit: float
    admittance: float
    lipm: float
    com_damping: float
    com_limit: float
    alpha: float
    beta: float
    damping: float
    leak: float
    ankle_limit: float
    force_gain: float
    force_leak: float
    height_limit: float
    length: float
    width: float
    saturate: bool


def balance_constants(
    spec: BalanceSpec, com_height: float, gravity: float, dt: float, length: float, width: float
) -> BalanceConstants:
    """The kernels' constants of ``spec`` for a robot of nominal COM height ``com_height`` [m]
    and soles ``length`` x ``width`` [m], at gravity ``gravity`` [m/s²] and control period ``dt``
    [s]."""
    omega = math.sqrt(gravity / com_height)
    e = spec.estimator
    return BalanceConstants(
        spec.kind == "dcm", e.kind == "ground-truth", omega, dt, spec.k_p, spec.k_i * omega,
        spec.integral_limit * com_height, spec.com_admittance * omega**2, spec.com_lipm,
        spec.com_damping * omega, spec.com_limit * com_height, e.position_gain,
        e.velocity_gain, spec.foot_damping * omega / com_height, spec.foot_leak * omega, spec.ankle_limit,
        spec.force_difference * math.sqrt(gravity * com_height), spec.force_leak * omega,
        spec.height_limit * com_height, length, width, spec.reach == "saturate",
    )  # fmt: skip


def new_balance() -> np.void:
    """A fresh :data:`BALANCE` record (nothing estimated yet)."""
    return np.zeros(1, BALANCE)[0]
