"""The gait package's private signal that no ZMP variation within the rules reaches a state."""

from __future__ import annotations


class InfeasiblePlanError(Exception):
    """No ZMP variation reaches the desired state, or it leaves the allowable foot area.

    Control flow inside :mod:`hsrwalk.gait` only (the MWPG bisects towards the nearest feasible
    command on it): it is not a ValueError, so that a numerical error is never read as
    infeasibility, and the MWPG turns it into
    :class:`~hsrwalk.errors.InfeasibleCommandError` before it leaves the package.
    """
