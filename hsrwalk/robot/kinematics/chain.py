"""One leg's kinematic chain as plain float64 arrays: what the numeric leg IK reads.

A 6-DoF leg is six revolute joints in a chain from the base (the torso): three hip joints, the knee,
two ankle joints, in this order, then the sole frame on the last one. :func:`leg_chain` reads it
from any pinocchio model (so from any URDF): per joint its placement in the previous joint's frame
(the first one's in the base's), its axis as a unit vector in its own frame (pinocchio's RX/RY/RZ and
RevoluteUnaligned, any direction and sign), its limits; and the sole's placement in the last joint.

The chain's reach is found the same way on any leg. The hip centre H is the point of the hip's last
axis nearest to the three hip axes, the ankle centre K the point of the ankle's first axis nearest to
the two ankle axes (where the axes meet: their common point). H is fixed in the thigh and K in the
shank, so their distance depends on the knee angle alone; its largest value, at full knee extension
(or, where the knee's range stops it before, at that end of the range), less the spec's knee
margin, is the reach (the knee-stretch limit), its smallest plus :data:`FOLD_MARGIN` the fold
limit. On HSR-IX these are thigh + shank - margin and
|thigh - shank| + 1 um, the closed form's :attr:`~hsrwalk.robot.kinematics.ik.LegIK.limit` and
:attr:`~hsrwalk.robot.kinematics.ik.LegIK.min_distance`, to the bit.

:func:`is_kajita` tells whether the closed form (Kajita et al. 2014, sec. 2.5) applies to a chain.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hsrwalk.errors import LegChainError

Vec = NDArray[np.float64]

#: The fold limit's margin over the chain's shortest hip-ankle distance [m] (the closed form's).
FOLD_MARGIN = 1e-6
#: Distance [m] (or, for unit vectors, difference [1]) under which points and axes coincide.
GEOMETRY_TOL = 1e-9
#: The joint axes of pinocchio's principal-axis revolute joints.
_PRINCIPAL = {
    "JointModelRX": (1.0, 0.0, 0.0),
    "JointModelRY": (0.0, 1.0, 0.0),
    "JointModelRZ": (0.0, 0.0, 1.0),
}
#: Index of the knee in the chain (three hip joints before it, two ankle joints after).
KNEE = 3

# Rows of a packed chain (:func:`pack`), a (CHAIN_ROWS, 3) array: joint j's placement rotation in
# rows PLACE_R + 3j .. + 2, its translation in row PLACE_P + j, its axis in AXIS + j; the sole's
# placement; the centres; joint j's limits at [LOWER + j // 3, j % 3] and [UPPER + j // 3, j % 3];
# (extension, reach, fold) in SIZES; (centred, 0, 0) in FLAGS.
PLACE_R, PLACE_P, AXIS, SOLE_R, SOLE_P = 0, 18, 24, 30, 33
HIP_BASE, HIP, ANKLE, ANKLE_SOLE, LOWER, UPPER, SIZES, FLAGS = 34, 35, 36, 37, 38, 40, 42, 43
CHAIN_ROWS = 44


class LegChain(NamedTuple):
    """One leg as arrays (:func:`pack` them for :func:`hsrwalk.robot.kinematics.numeric_ik.leg_ik_numeric`).

    Attributes:
        place_R: Joint placement rotations, each in the previous joint's frame (joint 0's in the
            base's), (6, 3, 3).
        place_p: Joint placement translations [m], (6, 3).
        axis: Joint axes, unit vectors in their own joint frames, (6, 3).
        lower: Lower joint limits [rad], (6,).
        upper: Upper joint limits [rad], (6,).
        sole_R: Sole frame rotation in the last joint's frame, (3, 3).
        sole_p: Sole frame origin in the last joint's frame [m], (3,).
        hip_base: Hip centre H in the base frame, all joints at zero [m], (3,).
        hip: H in joint 2's frame [m], (3,).
        ankle: Ankle centre K in joint 4's frame [m], (3,).
        ankle_sole: K in the sole frame, all joints at zero [m], (3,).
        extension: The largest hip-ankle distance in the knee's range [m] (at full extension where
            the range admits it: thigh + shank on HSR-IX).
        reach: The knee-stretch limit of the hip-ankle distance [m].
        fold: The fold limit of the hip-ankle distance [m].
        centred: The hip axes meet in H and the ankle axes in K: H is then fixed in the base and K
            in the sole, and the hip-ankle distance follows from the target alone.
    """

    place_R: Vec  # noqa: N815 (the kernels' name)
    place_p: Vec
    axis: Vec
    lower: Vec
    upper: Vec
    sole_R: Vec  # noqa: N815
    sole_p: Vec
    hip_base: Vec
    hip: Vec
    ankle: Vec
    ankle_sole: Vec
    extension: float
    reach: float
    fold: float
    centred: bool


def pack(chain: LegChain) -> Vec:
    """The chain as one (CHAIN_ROWS, 3) float64 array, rows as the ``PLACE_R`` ... ``FLAGS``
    constants say: what the compiled kernels read (one array to pass, not fourteen)."""
    out = np.zeros((CHAIN_ROWS, 3))
    out[PLACE_R : PLACE_R + 18] = chain.place_R.reshape(18, 3)
    out[PLACE_P : PLACE_P + 6] = chain.place_p
    out[AXIS : AXIS + 6] = chain.axis
    out[SOLE_R : SOLE_R + 3], out[SOLE_P] = chain.sole_R, chain.sole_p
    out[HIP_BASE], out[HIP], out[ANKLE] = chain.hip_base, chain.hip, chain.ankle
    out[ANKLE_SOLE] = chain.ankle_sole
    out[LOWER : LOWER + 2], out[UPPER : UPPER + 2] = (
        chain.lower.reshape(2, 3),
        chain.upper.reshape(2, 3),
    )
    out[SIZES] = chain.extension, chain.reach, chain.fold
    out[FLAGS, 0] = 1.0 if chain.centred else 0.0
    return out


def leg_chain(
    model: pin.Model, joints: Sequence[str], sole_frame: str, knee_margin: float
) -> LegChain:
    """The chain of the six ``joints`` (hip to ankle) of a pinocchio ``model``, to ``sole_frame``.

    Args:
        model: A pinocchio model (fixed or floating base).
        joints: The leg's six revolute joints in chain order from the base.
        sole_frame: The name of the sole frame, a frame on the last joint.
        knee_margin: The knee-stretch margin [m] (:attr:`~hsrwalk.spec.robot.RobotSpec.knee_margin`).

    Raises:
        LegChainError: Not six joints, a joint named twice or missing, not revolute, not a chain,
            the sole frame missing or not on the last joint, or axes that fix no hip or ankle centre.
    """
    ids = _joint_ids(model, joints)
    place = [model.jointPlacements[j] for j in ids]
    sole = _sole_placement(model, ids[-1], sole_frame)
    R0, p0 = _zero_frames(place)
    axis = np.array([_axis(model, j) for j in ids])
    world_axis = np.einsum("nij,nj->ni", R0, axis)
    names = list(joints)
    H = _centre(world_axis[0:3], p0[0:3], names[0:3], "hip")
    K = _centre(world_axis[4:6], p0[4:6], names[4:6], "ankle")
    centred = _meet(world_axis[0:3], p0[0:3], H) and _meet(world_axis[4:6], p0[4:6], K)
    Rs, ps = R0[5] @ sole.rotation, p0[5] + R0[5] @ sole.translation
    lower = np.array([model.lowerPositionLimit[model.joints[j].idx_q] for j in ids])
    upper = np.array([model.upperPositionLimit[model.joints[j].idx_q] for j in ids])
    knee = (p0[KNEE], world_axis[KNEE], H, K, float(lower[KNEE]), float(upper[KNEE]))
    longest, shortest = _distance_range(*knee)
    return LegChain(
        place_R=np.ascontiguousarray([m.rotation for m in place], dtype=np.float64),
        place_p=np.ascontiguousarray([m.translation for m in place], dtype=np.float64),
        axis=axis,
        lower=lower,
        upper=upper,
        sole_R=np.ascontiguousarray(sole.rotation, dtype=np.float64),
        sole_p=np.ascontiguousarray(sole.translation, dtype=np.float64),
        hip_base=H,
        hip=R0[2].T @ (H - p0[2]),
        ankle=R0[4].T @ (K - p0[4]),
        ankle_sole=Rs.T @ (K - ps),
        extension=longest,
        reach=longest - knee_margin,
        fold=shortest + FOLD_MARGIN,
        centred=centred,
    )


def _joint_ids(model: pin.Model, joints: Sequence[str]) -> list[int]:
    """Pinocchio ids of six distinct revolute joints, each the parent of the next."""
    if len(joints) != 6:
        raise LegChainError(
            f"leg chain: {len(joints)} joints ({', '.join(joints)}), a 6-DoF leg needs 6"
        )
    seen: set[str] = set()
    ids: list[int] = []
    for k, name in enumerate(joints):
        if name in seen:
            raise LegChainError(f"leg chain: joint {name} named twice")
        seen.add(name)
        if not model.existJointName(name):
            raise LegChainError(f"leg chain: no joint {name} in the model")
        j = model.getJointId(name)
        kind = model.joints[j].shortname()
        if kind not in _PRINCIPAL and kind != "JointModelRevoluteUnaligned":
            raise LegChainError(f"leg chain: joint {name} is a {kind}, not a revolute joint")
        if k > 0 and model.parents[j] != ids[-1]:
            parent = model.names[model.parents[j]]
            raise LegChainError(
                f"leg chain: joint {name} hangs on {parent}, not on {joints[k - 1]}"
            )
        ids.append(j)
    return ids


def _sole_placement(model: pin.Model, last: int, name: str) -> pin.SE3:
    """The placement of frame ``name`` in joint ``last``'s frame."""
    if not model.existFrame(name):
        raise LegChainError(f"leg chain: no frame {name} in the model")
    frame = model.frames[model.getFrameId(name)]
    if frame.parentJoint != last:
        raise LegChainError(
            f"leg chain: frame {name} hangs on joint {model.names[frame.parentJoint]}, "
            f"not on the last joint {model.names[last]}"
        )
    return frame.placement


def _axis(model: pin.Model, j: int) -> tuple[float, float, float]:
    """Joint ``j``'s axis, a unit vector in its own frame."""
    joint = model.joints[j]
    kind = joint.shortname()
    if kind in _PRINCIPAL:
        return _PRINCIPAL[kind]
    a = np.asarray(joint.extract().axis, dtype=np.float64)
    x, y, z = (float(v) for v in a / math.sqrt(float(a @ a)))
    return x, y, z


def _zero_frames(place: list[pin.SE3]) -> tuple[Vec, Vec]:
    """The joint frames in the base frame with all joints at zero: rotations (6, 3, 3), origins."""
    R, p = np.eye(3), np.zeros(3)
    Rs, ps = [], []
    for m in place:
        p = p + R @ m.translation
        R = R @ m.rotation
        Rs.append(R)
        ps.append(p)
    return np.array(Rs), np.array(ps)


def _centre(axes: Vec, points: Vec, names: list[str], what: str) -> Vec:
    """The point of the last of the lines (``points[i]``, ``axes[i]``) nearest to all of them.

    Where the lines meet in the last line's origin, that origin itself, unrounded.
    """
    if _meet(axes, points, points[-1]):
        return np.array(points[-1], dtype=np.float64)
    projectors = [np.eye(3) - np.outer(a, a) for a in axes]
    M = sum(projectors, np.zeros((3, 3)))
    if abs(np.linalg.det(M)) < GEOMETRY_TOL:
        raise LegChainError(
            f"leg chain: the {what} axes of {', '.join(names)} fix no {what} centre (parallel)"
        )
    x = np.linalg.solve(
        M, sum((P @ o for P, o in zip(projectors, points, strict=True)), np.zeros(3))
    )
    a, o = axes[-1], points[-1]
    return np.asarray(o + a * float(a @ (x - o)), dtype=np.float64)


def _meet(axes: Vec, points: Vec, x: Vec) -> bool:
    """Every line (``points[i]``, ``axes[i]``) passes within :data:`GEOMETRY_TOL` of ``x``."""
    for a, o in zip(axes, points, strict=True):
        d = x - o
        if np.linalg.norm(d - a * float(a @ d)) > GEOMETRY_TOL:
            return False
    return True


def _distance_range(
    o: Vec, a: Vec, H: Vec, K: Vec, lower: float, upper: float
) -> tuple[float, float]:
    """The largest hip-ankle distance |H - K| over the knee's range [lower, upper] [rad], and the
    smallest over any knee angle [m] (the closed form's fold limit ignores the knee's range).

    H is fixed in the thigh and K in the shank, so K turns about the knee axis (``a`` through
    ``o``) relative to H: the distance is largest at full extension, where the components normal
    to the axis are opposed (smallest where they are aligned). Where the knee's range excludes full
    extension (a knee whose links are not straight at zero, stopped before), the largest is at the
    end of the range nearer to it.
    """
    w, v = H - o, K - o
    w_par, v_par = float(a @ w), float(a @ v)
    w_perp = math.sqrt(float(np.sum((w - a * w_par) ** 2)))
    v_perp = math.sqrt(float(np.sum((v - a * v_par) ** 2)))
    along = (w_par - v_par) ** 2
    longest = math.sqrt(along + (w_perp + v_perp) ** 2)
    shortest = math.sqrt(along + (w_perp - v_perp) ** 2)
    # w . Rot(a, q) v = w_par v_par + rho cos(q - phi): full extension at q = phi + pi
    phi = math.atan2(float(w @ np.cross(a, v)), float((w - a * w_par) @ (v - a * v_par)))
    extended = lower + (phi + math.pi - lower) % (2 * math.pi)
    if extended <= upper or not upper - lower < 2 * math.pi:
        return longest, shortest
    ends = (float(np.linalg.norm(pin.exp3(a * q) @ v - w)) for q in (lower, upper))
    return max(ends), shortest


def rest_posture(chain: LegChain, bend: float = 0.5) -> Vec:
    """A start for the numeric IK: all joints at zero but the knee, bent by ``bend`` [rad] the way
    its limits let it bend most (negative where its lower limit is the larger in magnitude), within
    its limits. A straight knee is singular: the first step would not know which way to bend."""
    lower, upper = chain.lower[KNEE], chain.upper[KNEE]
    q = np.zeros(6)
    q[KNEE] = min(max(bend if upper >= -lower else -bend, lower), upper)
    return q


#: The closed form's axes, in the base frame with all joints at zero (hip yaw, roll, pitch, knee,
#: ankle pitch, ankle roll).
KAJITA_AXES = np.array(
    [
        [0.0, 0.0, 1.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 1.0, 0.0],
        [1.0, 0.0, 0.0],
    ]
)


def is_kajita(chain: LegChain) -> bool:
    """Whether the closed form of :func:`hsrwalk.robot.kinematics.kernels.leg_ik` solves this chain.

    Its layout, all joints at zero, in the base frame: the hip axes +z, +x, +y meeting in the hip
    centre at (0, +-hip_spacing/2, 0); the knee axis +y directly below it and the ankle pitch +y and
    roll +x axes meeting directly below the knee (straight links); the sole frame aligned with the
    base; a knee whose upper limit is positive (the closed form's knee angle is >= 0). The signs are
    part of the layout: a leg that differs from it only by an axis's sign, or whose base x points
    backwards, is the numeric IK's.
    """
    R0, p0 = _zero_frames(
        [pin.SE3(R, p) for R, p in zip(chain.place_R, chain.place_p, strict=True)]
    )
    world_axis = np.einsum("nij,nj->ni", R0, chain.axis)
    if not chain.centred or np.max(np.abs(world_axis - KAJITA_AXES)) > GEOMETRY_TOL:
        return False
    H, knee, ankle = chain.hip_base, p0[KNEE], p0[4]
    Rs = R0[5] @ chain.sole_R
    straight = max(abs(H[0]), abs(H[2]), *np.abs(knee[:2] - H[:2]), *np.abs(ankle[:2] - H[:2]))
    below = knee[2] < H[2] and ankle[2] < knee[2]
    aligned = np.max(np.abs(Rs - np.eye(3))) < GEOMETRY_TOL
    sole_y = abs(float((p0[5] + R0[5] @ chain.sole_p)[1] - H[1]))
    return bool(
        straight < GEOMETRY_TOL and below and aligned and sole_y < GEOMETRY_TOL
        and abs(H[1]) > GEOMETRY_TOL and chain.upper[KNEE] > 0.0
    )  # fmt: skip


def kajita_params(chain: LegChain) -> Vec | None:
    """The closed form's parameters of a chain of its layout (:func:`is_kajita`), else None.

    Returns:
        (thigh A, shank B, hip centre y (+-hip_spacing/2), ankle x offset of the sole centre,
        ankle height over the sole) [m], as :class:`hsrwalk.robot.kinematics.ik.LegIK` derives them from
        the spec.
    """
    if not is_kajita(chain):
        return None
    R0, p0 = _zero_frames(
        [pin.SE3(R, p) for R, p in zip(chain.place_R, chain.place_p, strict=True)]
    )
    H, knee, ankle = chain.hip_base, p0[KNEE], p0[4]
    sole = p0[5] + R0[5] @ chain.sole_p
    return np.array(
        [H[2] - knee[2], knee[2] - ankle[2], H[1], sole[0] - ankle[0], ankle[2] - sole[2]]
    )
