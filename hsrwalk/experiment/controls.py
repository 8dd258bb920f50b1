"""Height-matched controls: the constant-height walk at the CPG walk's own COM heights.

The CPG's vertical motion lowers the COM on average (its z_com dips below Zc, eq. 5), and a lower
LIPM is more stable on its own. So *cpg / constant* mixes two effects: moving the COM, and walking
lower. The controls separate them [hsrwalk's addition, not the paper's]:

- ``constant-mean``: the constant-height condition at the ``cpg`` walk's mean commanded COM height;
- ``constant-low``: the same at its lowest commanded COM height.

The height is the controller's: the robot's nominal COM height Zc (the MWPG's LIPM, the IK and the
stance all use it) is set to it, in the plant's spec and in the controller's. It is derived from
the ``cpg`` walk of the same replicate and step, as the COM heights that walk commands over its
single and double supports: open loop (no feedback), they depend on the CPG and the gait's timing
only, so :func:`commanded_heights` computes them without physics, equal to a completed ``cpg``
walk's (tested). A ``cpg`` walk that falls commands fewer of them; the control keeps the whole
walk's.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hsrwalk.gait.mwpg import PHASES
from hsrwalk.robot.inputs import robot_spec
from hsrwalk.sim.walk.setup import make_pattern
from hsrwalk.sim.walk.vertical import vertical_schedule
from hsrwalk.spec.disturbance import DisturbanceSpec
from hsrwalk.spec.imported import AnyRobotSpec, ImportedRobotSpec
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]

#: The walking phases whose commanded COM heights count (single and double support).
WALKING = (PHASES.index("single"), PHASES.index("double"))


def commanded_heights(walk: WalkSpec) -> Vec:
    """The COM heights a ``cpg`` walk commands over its single and double supports [m].

    Args:
        walk: A walk of the ``cpg`` condition (no feedback: the heights do not depend on the GRF).

    Raises:
        ValueError: ``walk`` is not of the ``cpg`` condition.
    """
    if walk.condition != "cpg":
        raise ValueError(f"condition: the heights are a cpg walk's, got {walk.condition!r}")
    height = vertical_schedule(walk)
    pattern = make_pattern(walk, height.lift)
    mg = robot_spec(walk.controller).mass * walk.sim.gravity
    out = []
    while not pattern.done:
        height.step(pattern, mg, mg)  # feedback gains are zero: the force does not matter
        smp = pattern.next()
        if PHASES.index(smp.phase) in WALKING:
            out.append(height.com_height(smp))
    return np.array(out)


#: (mean, lowest) commanded COM height [m] by undisturbed cpg walk (its JSON): a grid asks for
#: the same walk at every magnitude.
_HEIGHTS: dict[str, tuple[float, float]] = {}


def matched_height(walk: WalkSpec, which: str) -> float:
    """The COM height [m] of the height-matched control ``which`` (``constant-mean`` or
    ``constant-low``) of a ``cpg`` walk."""
    # the heights do not see the disturbances (open loop, a pattern planned for flat ground)
    key = walk.model_copy(update={"disturbances": DisturbanceSpec()}).model_dump_json()
    if key not in _HEIGHTS:
        z = commanded_heights(walk)
        _HEIGHTS[key] = (float(z.mean()), float(z.min()))
    mean, low = _HEIGHTS[key]
    return mean if which == "constant-mean" else low


def at_com_height(robot: AnyRobotSpec, z: float) -> AnyRobotSpec:
    """``robot`` with its nominal walking COM height Zc set to ``z`` [m]."""
    if isinstance(robot, ImportedRobotSpec):
        posture = robot.posture.model_copy(update={"com_height": z})
        return robot.model_copy(update={"posture": posture})
    nominal = robot.nominal.model_copy(update={"com_height": z})
    return robot.model_copy(update={"nominal": nominal})


def height_matched(cpg_walk: WalkSpec, which: str) -> WalkSpec:
    """The constant-height walk of control ``which`` (``constant-mean`` or ``constant-low``):
    ``cpg_walk`` walked at constant height, at that walk's matched COM height (plant and
    controller)."""
    z = matched_height(cpg_walk, which)
    update: dict[str, object] = {
        "condition": "constant",
        "cpg": None,
        "robot": at_com_height(cpg_walk.robot, z),
    }
    if cpg_walk.controller_robot is not None:
        update["controller_robot"] = at_com_height(cpg_walk.controller_robot, z)
    return cpg_walk.model_copy(update=update)
