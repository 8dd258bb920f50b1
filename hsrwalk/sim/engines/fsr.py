"""The FSR electronics: lag, noise and quantisation of the eight corner readings (see
:class:`~hsrwalk.spec.sim.FsrSpec`), and the force, CoP and ZMP recomputed from what they read."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from hsrwalk.robot.kinematics.rotations import quat_matrix
from hsrwalk.sim.engines.sensors import NO_CONTACT, Floats, FootReading, cop_from_fsr, zmp
from hsrwalk.spec.robot import FootSpec
from hsrwalk.spec.sim import FsrSpec

Vec = NDArray[np.float64]


class FsrModel:
    """Turns the true corner forces into what the FSRs read, one control sample at a time.

    Args:
        spec: Lag, noise and quantisation.
        dt: Control sample time [s].
        foot: The sole's geometry.
        ankle_height: Ankle axis to the sole [m].
    """

    def __init__(self, spec: FsrSpec, dt: float, foot: FootSpec, ankle_height: float) -> None:
        self.spec, self.foot = spec, foot
        self._offset = np.array([foot.ankle_x_offset, 0.0, -ankle_height])
        bw = spec.bandwidth
        #: Low-pass gain per sample: y += alpha (x - y), alpha = 1 - exp(-2 pi f_c dt).
        self.alpha = 1.0 if bw is None else 1.0 - math.exp(-2.0 * math.pi * bw * dt)
        self.reset((0, 0))

    def reset(self, seed: tuple[int, int]) -> None:
        """Start a walk: the filters at zero force, the noise generator seeded by ``seed``."""
        self._state = np.zeros(8)
        self._rng = np.random.default_rng(list(seed))

    def read(
        self, left: FootReading, right: FootReading, frames: Floats
    ) -> tuple[FootReading, FootReading, Vec]:
        """The readings as sensed, from the true ones and the feet's link poses.

        Args:
            left: True left reading.
            right: True right reading.
            frames: Left then right foot link pose: position [m], quaternion (x, y, z, w).

        Returns:
            (left, right, total ZMP [m]) computed from the sensed corner forces.
        """
        s = self.spec
        true = np.concatenate([left.fsr, right.fsr])
        self._state += self.alpha * (true - self._state)
        sensed = self._state.copy()
        if s.noise > 0.0:
            sensed += self._rng.normal(0.0, s.noise, 8)
        np.maximum(sensed, 0.0, out=sensed)
        if s.resolution > 0.0:
            sensed = np.round(sensed / s.resolution) * s.resolution
        f = list(frames)
        sides = [self._foot(sensed[4 * i : 4 * i + 4], f[7 * i : 7 * i + 7]) for i in range(2)]
        return sides[0], sides[1], zmp(sides[0], sides[1])

    def _foot(self, fsr: Vec, frame: list[float]) -> FootReading:
        total = float(np.sum(fsr))
        if total <= 0.0:
            return NO_CONTACT
        R = quat_matrix(frame[3:7])
        centre = np.asarray(frame[:3]) + R @ self._offset
        cop = cop_from_fsr(fsr, centre, R, self.foot.length, self.foot.width)
        return FootReading(total, fsr, cop, True)
