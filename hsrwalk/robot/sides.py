"""The two legs' names: ``"left"`` and ``"right"`` in code, ``l_``/``r_`` as a prefix in names.

Dictionaries keyed by leg, error attributes and the gait's support and swing labels use the full
words; joint, link and frame names (``l_ankle_roll``) and trace columns (``F_l``) use the initial.
"""

from __future__ import annotations

from typing import Literal

Side = Literal["left", "right"]
#: Both legs, left first (the order of the joint vector).
SIDES: tuple[Side, Side] = ("left", "right")


def prefix(side: Side) -> str:
    """The initial that names a leg's joints, links and frames: ``"l"`` or ``"r"``."""
    return side[0]


def lateral_sign(side: Side) -> float:
    """+1 for the left leg (on +y), -1 for the right."""
    return 1.0 if side == "left" else -1.0
