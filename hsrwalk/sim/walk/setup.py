"""A walk's set-up, shared by the Python and the compiled walk loops: the MWPG's command and
pattern for a walk spec, and the settled start."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from hsrwalk.gait.mwpg import Command, Mwpg
from hsrwalk.gait.swing import Cycloid
from hsrwalk.robot.inputs import robot_spec
from hsrwalk.sim.engines.engine import Engine
from hsrwalk.spec.walk import WalkSpec


def command_of(spec: WalkSpec) -> Command:
    """The initial MWPG command from the gait spec (L defaults to the robot's foot spacing)."""
    c = spec.gait.command
    return Command(
        c.step_length, robot_spec(spec.controller).foot_spacing, c.turn, 0.0, 0.0
    ).updated(c)


def make_pattern(spec: WalkSpec, vertical: Callable[[float], float] | None = None) -> Mwpg:
    """The MWPG for a walk spec (``vertical``: the swing lift, default the cycloid)."""
    g, robot = spec.gait, robot_spec(spec.controller)
    foot = robot.legs.foot
    return Mwpg(
        command_of(spec),
        robot.nominal.com_height,
        foot.length,
        foot.width,
        n_steps=g.n_steps,
        dt=spec.sim.control_period,
        gravity=spec.sim.gravity,
        start_time=g.start_time,
        stop_time=g.stop_time,
        rest_time=g.rest_time,
        first_swing=g.first_swing,
        zmp_margin=g.zmp_margin,
        zmp_family=g.zmp_family,
        min_replan_time=g.min_replan_time,
        vertical=vertical or Cycloid(g.foot_height),
    )


def settle(spec: WalkSpec, world: Engine) -> None:
    """Reset to the nominal posture (plus the spec's offsets) and stand for ``sim.settle_time``."""
    q0 = world.nominal.q + np.asarray(spec.posture_offsets) if spec.posture_offsets else None
    world.reset(q0, fsr_seed=(spec.seed, spec.replicate))
    for _ in range(round(spec.sim.settle_time / spec.sim.control_period)):
        world.step(world.nominal.q)


def max_samples(spec: WalkSpec, pattern: Mwpg) -> int:
    """The most control samples the walk of ``pattern`` can take (its duration and 10 more)."""
    return round(pattern.duration / spec.sim.control_period) + 10


def weight_tare(spec: WalkSpec, world: Engine) -> float:
    """The weight m g the walk's GRF error F_l + F_r - m g is taken against [N] (eq. 7 and f).

    It is what the robot's FSRs read for its weight standing evenly on both soles: the simulated
    robot's weight times the soles' mean FSR gain, ``m g (1 + (e_l + e_r) / 2)`` with ``e`` the
    gain errors (``sim.fsr.gain_error``) [reconstructed: a robot's FSRs are tared standing still,
    so that a gain error scales the sensed error instead of biasing it; with no gain error, the
    weight itself].
    """
    mean_gain = 1.0 + 0.5 * (spec.sim.fsr.gain_error[0] + spec.sim.fsr.gain_error[1])
    mg = world.mass * spec.sim.gravity
    return mg if mean_gain == 1.0 else mg * mean_gain
