"""The capture-point bound J₀ = m ω d against MuJoCo's physics: a point mass on a massless
telescopic leg over a free foot, braked by its ankle at the best it can (the ZMP held just inside
the toe), survives a push of 0.95 J₀ and falls from one of 1.05 J₀."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from hsrwalk.sim.disturb.capture import capture_bound
from hsrwalk.spec.robot import FootSpec

M, Z0, G = 5.5, 0.24, 9.81
HALF = 0.05  # the foot's half length [m]
FOOT = 0.1  # the foot's mass [kg]
XML = f"""
<mujoco>
  <option timestep="0.0005" gravity="0 0 -{G}"/>
  <worldbody>
    <geom type="plane" size="2 2 0.1" friction="1.5"/>
    <body name="foot" pos="0 0 0.01">
      <freejoint/>
      <geom type="box" size="{HALF} 0.03 0.01" mass="{FOOT}" friction="1.5" solref="0.001 1"
            solimp="0.99 0.999 0.0001"/>
      <body name="leg" pos="0 0 0.01">
        <joint name="ankle" type="hinge" axis="0 1 0"/>
        <inertial pos="0 0 0" mass="1e-6" diaginertia="1e-9 1e-9 1e-9"/>
        <body name="mass" pos="0 0 {Z0 - 0.02}">
          <joint name="slide" type="slide" axis="0 0 1"/>
          <inertial pos="0 0 0" mass="{M}" diaginertia="1e-6 1e-6 1e-6"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="ankle" gear="1" ctrllimited="false"/>
    <motor joint="slide" gear="1" ctrllimited="false"/>
  </actuator>
</mujoco>
"""


def _walk_off(impulse: float) -> bool:
    """Push the mass forward by ``impulse`` [N s] at rest over the foot's centre, then steer its
    capture point back over the centre for 3 s (the ZMP at 3 ξ, clamped 2 mm inside the sole: a
    push near the bound brakes at the toe); whether it stands (the leg within 0.5 rad of upright,
    the foot flat)."""
    m = mujoco.MjModel.from_xml_string(XML)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    d.qvel[6] = impulse / (M * (Z0 - 0.02))  # the ankle's rate: the mass moves at J / M
    omega = math.sqrt(G / Z0)
    for _ in range(int(3.0 / m.opt.timestep)):
        th, dth = d.qpos[7], d.qvel[6]
        ell, dell = d.qpos[8] + Z0 - 0.02, d.qvel[7]
        x, vx = ell * math.sin(th), ell * dth * math.cos(th) + dell * math.sin(th)
        # the leg's length keeps the mass at its height; gravity compensated along the leg
        want = (Z0 - 0.02) / math.cos(th)  # the ankle is 2 cm up
        d.ctrl[1] = M * G * math.cos(th) + 4000.0 * (want - ell) - 200.0 * dell
        xi = x + vx / omega  # the capture point: brought back over the centre, the ZMP
        p = min(max(3.0 * xi, -HALF + 0.002), HALF - 0.002)  # clamped 2 mm inside the sole
        d.ctrl[0] = -M * G * p  # an ankle torque that puts the ground's CoP at p (ZMP)
        mujoco.mj_step(m, d)
        if abs(d.qpos[7]) > 0.5:
            return False
    tilt = 2 * math.acos(min(1.0, abs(d.qpos[3])))  # the foot's tilt
    return abs(d.qpos[7]) < 0.5 and tilt < 0.05


def test_a_lipm_survives_095_j0_and_falls_from_105_j0():
    """J₀ = m ω d from :func:`capture_bound` (at rest over the sole's centre, d = its half
    length) separates the pushes the braked pendulum survives from those it falls from."""
    foot = FootSpec(length=2 * HALF, width=0.06, thickness=0.02)
    soles = np.array([[0.0, 0.0, 0.0, 0.0]])
    b = capture_bound(M, G, [0, 0, Z0], [0, 0, 0], soles, (True,), np.array([1.0, 0, 0]), foot)
    assert b.bound == pytest.approx(M * math.sqrt(G / Z0) * HALF)
    assert _walk_off(0.5 * b.bound) and _walk_off(0.95 * b.bound)
    assert not _walk_off(1.05 * b.bound)
