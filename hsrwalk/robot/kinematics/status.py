"""Status codes of the compiled leg IKs and the COM tracking (plain ints, numba constants).

:data:`OK`; :data:`STRETCHED`: the hip-ankle distance reached the knee-stretch limit (the
singularity that ends the maximum-step search); :data:`FOLDED`: it is at or below the fold limit;
and, of the numeric IK of any leg (:mod:`hsrwalk.robot.kinematics.numeric_ik`) only, :data:`LIMITED`: no
solution within the joint limits was reached, :data:`UNCONVERGED`: none within its step budget.
"""

from __future__ import annotations

OK = 0
STRETCHED = 1
FOLDED = 2
LIMITED = 3
UNCONVERGED = 4
