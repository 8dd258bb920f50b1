"""Scaling the paper's parameters from HSR-IX (0.528 m, 5.5 kg) to another robot: Froude similarity.

Two robots walk alike when their Froude numbers v^2 / (g h) agree. The length scale is

    lambda = Zc / Zc_ref,    mu = m / m_ref,

with Zc the nominal COM height (the LIPM's only length: the MWPG's ZMP dynamics depend on Zc alone,
omega = sqrt(g / Zc), and the paper states HSR-IX's, 23.95 cm) and m the total mass. Under
gravity, lengths scale by lambda, times by sqrt(lambda) (velocities by sqrt(lambda), so the Froude
number is kept), forces by mu. :data:`RULES` applies that to every dimensional parameter of a walk,
experiment or optimisation spec:

=========================================================  ================  ==================
parameter                                                  unit              factor
=========================================================  ================  ==================
step lengths S, L, foot height, ZMP margin, A_com, A_foot  m                 lambda
max-step search low/high/resolution, common step           m                 lambda
friction lengths (spinning, rolling), fall height          m                 lambda
Tss, Tds, start/stop/rest/touchdown/replan times           s                 sqrt(lambda)
CPG tau, tau' (and their bounds), CPG warm-up, settling    s                 sqrt(lambda)
feedback gains k_com, k_foot (and their bounds)            1/N               1 / mu
pad Young's modulus (k = E a / t, pads' size kept)         Pa                mu / lambda
pad viscosity (damping ratio c / sqrt(k m) kept)           Pa s              mu / sqrt(lambda)
FSR noise and resolution; fall penalty P, TPEP penalties   N                 mu
FSR bandwidth                                              Hz                1 / sqrt(lambda)
=========================================================  ================  ==================

The pad stiffness k ∝ mu / lambda keeps the static sinkage m g / k in proportion to the robot
(∝ lambda); the damping c ∝ sqrt(k m) keeps the damping ratio. Dimensionless values (c, a, beta,
the weights, the Matsuoka states, the servo gains of Bullet's per-step motor law, friction
coefficients) are kept, and so are the numerics (time step, control period: the controller's 5 ms
is hardware, not dynamics). Every value can be overridden afterwards (:func:`apply_overrides`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

#: The reference robot of the paper's numbers (its nominal COM height [m] and mass [kg] are read
#: from each shipped spec's own robot).
REFERENCE_NAME = "HSR-IX"

#: (dotted path, length exponent a, mass exponent b): the value is multiplied by lambda^a mu^b.
#: ``*`` matches every item of a list (or every key of a mapping).
RULES: tuple[tuple[str, float, float], ...] = (
    ("gait.command.step_length", 1.0, 0.0),
    ("gait.command.lateral_step", 1.0, 0.0),
    ("gait.command.single_support", 0.5, 0.0),
    ("gait.command.double_support", 0.5, 0.0),
    ("gait.changes.*.time", 0.5, 0.0),
    ("gait.changes.*.step_length", 1.0, 0.0),
    ("gait.changes.*.lateral_step", 1.0, 0.0),
    ("gait.changes.*.single_support", 0.5, 0.0),
    ("gait.changes.*.double_support", 0.5, 0.0),
    ("gait.foot_height", 1.0, 0.0),
    ("gait.touchdown_time", 0.5, 0.0),
    ("gait.start_time", 0.5, 0.0),
    ("gait.stop_time", 0.5, 0.0),
    ("gait.rest_time", 0.5, 0.0),
    ("gait.zmp_margin", 1.0, 0.0),
    ("gait.min_replan_time", 0.5, 0.0),
    ("cpg.tau", 0.5, 0.0),
    ("cpg.tau_prime", 0.5, 0.0),
    ("cpg.k_com", 0.0, -1.0),
    ("cpg.k_foot", 0.0, -1.0),
    ("cpg.a_com", 1.0, 0.0),
    ("cpg.a_foot", 1.0, 0.0),
    ("cpg_warmup", 0.5, 0.0),
    ("metrics.transition_window", 0.5, 0.0),
    ("sim.contact.pad.youngs_modulus", -1.0, 1.0),
    ("sim.contact.pad.viscosity", -0.5, 1.0),
    ("sim.contact.spinning_friction", 1.0, 0.0),
    ("sim.contact.rolling_friction", 1.0, 0.0),
    ("sim.fsr.noise", 0.0, 1.0),
    ("sim.fsr.resolution", 0.0, 1.0),
    ("sim.fsr.bandwidth", -0.5, 0.0),
    ("sim.fall.min_torso_height", 1.0, 0.0),
    ("sim.settle_time", 0.5, 0.0),
    ("max_step.low", 1.0, 0.0),
    ("max_step.high", 1.0, 0.0),
    ("max_step.resolution", 1.0, 0.0),
    ("common_step", 1.0, 0.0),
    ("perturbations.*.torso_com_x", 1.0, 0.0),
    ("perturbations.*.torso_com_y", 1.0, 0.0),
    ("bounds.tau.*", 0.5, 0.0),
    ("bounds.tau_prime.*", 0.5, 0.0),
    ("bounds.k_com.*", 0.0, -1.0),
    ("bounds.k_foot.*", 0.0, -1.0),
    ("fall_penalty", 0.0, 1.0),
    ("tpep.penalty", 0.0, 1.0),
    ("tpep.penalty2_init", 0.0, 1.0),
)

#: Significant digits of a scaled value.
DIGITS = 9


@dataclass(frozen=True)
class Similarity:
    """The Froude similarity from the reference robot to a target robot.

    Attributes:
        length: lambda = Zc / Zc_ref [1].
        mass: mu = m / m_ref [1].
    """

    length: float
    mass: float

    @property
    def time(self) -> float:
        """The time factor sqrt(lambda) [1]."""
        return math.sqrt(self.length)

    def factor(self, a: float, b: float) -> float:
        """lambda^a mu^b [1]."""
        return float(self.length**a * self.mass**b)

    def inverse(self) -> Similarity:
        """The similarity back from the target to the reference."""
        return Similarity(1.0 / self.length, 1.0 / self.mass)

    def describe(self) -> str:
        """One line: lambda, mu and the rule."""
        return (
            f"lambda = {self.length:.4f} (nominal COM height ratio), mu = {self.mass:.4f} (mass "
            f"ratio) to {REFERENCE_NAME}: lengths x lambda, times x sqrt(lambda) = "
            f"{self.time:.4f}, forces x mu, gains [1/N] x 1/mu, pad E x mu/lambda, pad "
            "viscosity x mu/sqrt(lambda)"
        )


def similarity(
    com_height: float, mass: float, ref_com_height: float, ref_mass: float
) -> Similarity:
    """The similarity of a robot of nominal COM height ``com_height`` [m] and mass ``mass`` [kg]
    to the reference robot of ``ref_com_height`` [m] and ``ref_mass`` [kg]."""
    return Similarity(com_height / ref_com_height, mass / ref_mass)


def scale_mapping(data: dict[str, Any], s: Similarity) -> dict[str, Any]:
    """A copy of the spec mapping ``data`` with every :data:`RULES` value scaled by ``s`` and
    rounded to :data:`DIGITS` significant digits (a factor of 1 keeps the value to the bit; None,
    absent values and non-numbers kept)."""
    out = _copy(data)
    for path, a, b in RULES:
        k = s.factor(a, b)
        for parent, key in _matches(out, path.split(".")):
            value = parent[key]
            if isinstance(value, (int, float)) and not isinstance(value, bool) and k != 1.0:
                parent[key] = float(f"{float(value) * k:.{DIGITS}g}")
    return out


def _copy(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _copy(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_copy(v) for v in value]
    return value


def _matches(node: Any, path: list[str]) -> Iterator[tuple[Any, Any]]:
    """(container, key) of every value at ``path`` (``*``: every item)."""
    head, rest = path[0], path[1:]
    if isinstance(node, dict):
        keys: list[Any] = list(node) if head == "*" else [head] if head in node else []
    elif isinstance(node, list) and head == "*":
        keys = list(range(len(node)))
    else:
        return
    for key in keys:
        if rest:
            yield from _matches(node[key], rest)
        else:
            yield node, key


def froude(step_length: float, single_support: float, double_support: float, com_height: float,
           gravity: float = 9.81) -> float:  # fmt: skip
    """The gait's Froude number v^2 / (g Zc), v = S / (Tss + Tds) the mean walking speed [1]."""
    v = step_length / (single_support + double_support)
    return v * v / (gravity * com_height)


def apply_overrides(
    specs: dict[str, dict[str, Any]], overrides: tuple[str, ...]
) -> dict[str, dict[str, Any]]:
    """``specs`` (name -> mapping) with each ``KEY=VALUE`` set (VALUE read as YAML); a key prefixed
    with a spec's name (``walk.gait.n_steps=5``) sets that spec only, else every spec.

    Raises:
        ArgumentError: An override is not ``KEY=VALUE``.
    """
    import yaml

    from hsrwalk.errors import ArgumentError
    from hsrwalk.spec.base import set_path

    out = {name: _copy(data) for name, data in specs.items()}
    for item in overrides:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise ArgumentError(f"--set: expected KEY=VALUE, got {item}")
        value = yaml.safe_load(text)
        first, _, rest = key.partition(".")
        targets = [first] if first in out and rest else list(out)
        for name in targets:
            set_path(out[name], (rest if name == first and rest else key).split("."), value)
    return out
