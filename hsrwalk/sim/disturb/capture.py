"""A push scored against the physics: the capture-point bound of the linear inverted pendulum.

For a linear inverted pendulum (LIPM) of mass m whose COM is z above its support, with
ω = √(g / z), the instantaneous capture point is ξ = c + ċ / ω (Pratt et al. 2006; Koolen et al.
2012): the pendulum can come to rest over its support without a step while ξ lies in the
support polygon, the ZMP anywhere in it (the ankle strategy). A push of impulse J along the
horizontal unit u changes the COM's velocity by J u / m wherever it acts (linear momentum), so it
moves ξ by J u / (m ω). The largest impulse the pendulum absorbs without a step is therefore

    J₀ = m ω d,

d the distance from ξ to the polygon's edge along u (:func:`~hsrwalk.geometry.ray_exit`;
negative when ξ already lies beyond it). :func:`capture_bound` takes c, ċ and the polygon from the
simulated robot at the push's first control sample (the engine's whole-body COM and its velocity,
the soles in contact where the engine has them), so η = J / J₀ says how close a walk comes to what
the ankles alone could absorb; J / (m √(g Zc)), with Zc the robot's nominal COM height, compares
robots of different sizes.

Readings: z is the COM's height above the mean height of the soles in contact (the LIPM's, not
the nominal Zc); a push direction with a vertical part counts by its horizontal part (J₀ is the
impulse along the push's full direction whose horizontal part reaches the edge).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from hsrwalk.geometry import ray_exit, support_hull
from hsrwalk.sim.engines.sensors import quat_matrix
from hsrwalk.spec.robot import FootSpec

Vec = NDArray[np.float64]


class CaptureBound(NamedTuple):
    """The capture-point bound at one instant.

    Attributes:
        com: Whole-body COM (3,) [m].
        com_vel: Its velocity (3,) [m/s].
        omega: The LIPM's ω = √(g / z) [1/s], z the COM's height above the support.
        capture: The capture point ξ = c + ċ / ω, (x, y) [m].
        margin: Distance from ξ to the support polygon's edge along the push [m] (negative:
            beyond it; NaN: the push's line misses the polygon, or no sole is on the ground).
        bound: J₀ = m ω margin / |u_xy| [N s] (NaN as ``margin``).
    """

    com: Vec
    com_vel: Vec
    omega: float
    capture: Vec
    margin: float
    bound: float


def sole_poses(frames: Vec, foot: FootSpec, ankle_height: float) -> Vec:
    """Each sole's centre on the ground and yaw, (x, y [m], yaw [rad]) per row, from the foot
    links' poses ``frames`` (2, 7): position [m] and quaternion (x, y, z, w); the sole's centre is
    ``ankle_x_offset`` ahead of the ankle and ``ankle_height`` below it in the foot's frame."""
    out = np.empty((len(frames), 4))
    R = np.empty(9)
    for k, f in enumerate(np.asarray(frames, dtype=np.float64).reshape(-1, 7)):
        quat_matrix(f[3:7], R)
        ox, oz = foot.ankle_x_offset, -ankle_height
        out[k, 0] = f[0] + R[0] * ox + R[2] * oz
        out[k, 1] = f[1] + R[3] * ox + R[5] * oz
        out[k, 2] = math.atan2(R[3], R[0])
        out[k, 3] = f[2] + R[6] * ox + R[8] * oz
    return out


def capture_bound(
    mass: float,
    gravity: float,
    com: Vec,
    com_vel: Vec,
    soles: Vec,
    contact: NDArray[np.bool_] | tuple[bool, bool],
    direction: Vec,
    foot: FootSpec,
) -> CaptureBound:
    """The LIPM's capture point and its bound J₀ along ``direction`` (see the module).

    Args:
        mass: The robot's mass [kg].
        gravity: g [m/s²].
        com: Whole-body COM (3,) [m].
        com_vel: Its velocity (3,) [m/s].
        soles: Each sole's (x, y [m], yaw [rad], height [m]) (:func:`sole_poses`), (n, 4).
        contact: Which soles touch the ground (n,).
        direction: The push's direction (3,) (any length; its horizontal part counts).
        foot: The soles' size.
    """
    on = np.asarray(contact, dtype=np.float64)
    soles = np.asarray(soles, dtype=np.float64).reshape(-1, 4)
    com, com_vel = np.asarray(com, dtype=np.float64), np.asarray(com_vel, dtype=np.float64)
    ground = float(np.mean(soles[on > 0, 3])) if on.any() else 0.0
    height = float(com[2]) - ground
    omega = math.sqrt(gravity / height) if height > 0 else math.nan
    capture = com[:2] + com_vel[:2] / omega
    d = np.asarray(direction, dtype=np.float64)
    horizontal = math.hypot(d[0], d[1])
    hull = np.empty((4 * len(soles) + 1, 2))
    n = support_hull(np.ascontiguousarray(soles[:, :3]), on, foot.length, foot.width, hull)
    margin = math.nan
    if horizontal > 0 and n >= 3 and math.isfinite(omega):
        margin = float(ray_exit(capture[0], capture[1], d[0] / horizontal, d[1] / horizontal,
                                hull, n))  # fmt: skip
    bound = mass * omega * margin * math.sqrt(d @ d) / horizontal if horizontal > 0 else math.nan
    return CaptureBound(com.copy(), com_vel.copy(), omega, capture, margin, bound)


def n_step_bound(
    ankle_bound: float, mass: float, omega: float, step: float, step_time: float, steps: float
) -> float:
    """The largest impulse the LIPM absorbs in ``steps`` steps (Koolen et al. 2012's N-step
    capturability) [N s], from the ankle-only bound J₀ (:func:`capture_bound`).

    Each step may land at most ``step`` [m] further along the push, at least ``step_time`` [s]
    after the last (the first ``step_time`` after the push's start), on a sole like the last.
    With the CoP held at the sole's edge, the capture point's distance beyond it grows by
    e^(ω Δt) per step, so the N-step capturable region reaches

        d_N = d_0 + l Σ_{k=1..N} e^(-k ω Δt),  and  J_N = J₀ + m ω l Σ_{k=1..N} e^(-k ω Δt),

    (J₀ = m ω d_0); ``steps`` may be ``math.inf``: J_∞ = J₀ + m ω l e / (1 - e), e = e^(-ω Δt).
    Readings: the step may go along the push at full length (the leg's reach, crossing-free for
    an inward push), and the swing foot is free to step at once.

    Args:
        ankle_bound: J₀ [N s].
        mass: m [kg].
        omega: ω [1/s].
        step: l, the largest step along the push [m].
        step_time: Δt, the shortest step [s].
        steps: N (>= 0, or ``math.inf``).
    """
    e = math.exp(-omega * step_time)
    gain = e / (1.0 - e) if math.isinf(steps) else e * (1.0 - e**steps) / (1.0 - e)
    return ankle_bound + mass * omega * step * gain


def normalised_impulse(impulse: float, mass: float, gravity: float, com_height: float) -> float:
    """J / (m √(g Zc)) [1]: an impulse [N s] in units of a robot's own momentum scale (mass m
    [kg], nominal COM height Zc [m]), comparable between robots."""
    return impulse / (mass * math.sqrt(gravity * com_height))
