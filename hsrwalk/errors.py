"""The domain exception hierarchy. Every error hsrwalk raises on purpose derives from HsrwalkError.

Messages are one line and exact; the CLI prints them as they are and exits with code 2.
"""

from __future__ import annotations


class HsrwalkError(Exception):
    """Root of all hsrwalk errors."""


class SpecError(HsrwalkError):
    """A spec file or value is malformed: the message names the YAML path and the bad value."""


class WorkspaceBoundaryError(HsrwalkError):
    """A leg target lies at or beyond the knee-stretch workspace boundary (minus the spec's margin).

    Attributes:
        leg: ``"left"`` or ``"right"``.
        distance: Hip-to-ankle distance asked for [m].
        limit: The largest admissible hip-to-ankle distance [m].
    """

    def __init__(self, leg: str, distance: float, limit: float) -> None:
        self.leg = leg
        self.distance = distance
        self.limit = limit
        super().__init__(
            f"{leg} leg: target at the workspace boundary (knee-stretch singularity): "
            f"hip-ankle distance {distance:.6f} m >= limit {limit:.6f} m"
        )


class FoldLimitError(HsrwalkError):
    """A leg target lies closer to the hip than the leg can fold (|thigh - shank|)."""


class LegChainError(HsrwalkError):
    """A leg's joints do not form a 6-DoF revolute chain to its sole frame (the message names the
    joint or frame)."""


class RobotImportError(HsrwalkError):
    """An imported robot's file, legs, sole frames or posture are unusable (the message names the
    spec field and the joint, link or frame)."""


class JointLimitError(HsrwalkError):
    """The numeric leg IK reached no solution within the joint limits (the message names the leg)."""


class IkConvergenceError(HsrwalkError):
    """The numeric leg IK did not converge within its step budget (the message names the leg)."""


class StepAdjustmentError(HsrwalkError):
    """A step adjustment's programme has no solution (:mod:`hsrwalk.balance.stepping`)."""


class InfeasibleCommandError(HsrwalkError):
    """A command state cannot be realised even after replacing it by the nearest feasible one."""


class RunDirError(HsrwalkError):
    """A path is not a run directory, or a file in it is missing or corrupt."""


class RunDirBusyError(RunDirError):
    """Another process holds the run directory's lock: two runs must not write one directory."""


class RunDirSpecError(RunDirError):
    """The run directory belongs to another spec: it can be resumed only with its own."""


class ArgumentError(HsrwalkError):
    """An argument is out of range: the message names the option (or parameter) and the value."""


class OptionsError(HsrwalkError):
    """An optimiser's options, bounds or evaluation budget are invalid: the message names which."""


class CheckpointError(HsrwalkError):
    """A TPEP checkpoint is unreadable, of another version, or of another run."""


class CalibrationError(HsrwalkError):
    """A calibration target cannot be met within the search range (the message names both)."""


class BackendError(HsrwalkError):
    """An evaluation backend is unknown, or its optional dependency is not installed."""


class MissingToolError(HsrwalkError):
    """An external program hsrwalk runs (e.g. the rerun viewer) is not on PATH."""


class ClusterError(BackendError):
    """A Ray cluster cannot be reached, or refused this client (e.g. its authentication token)."""
