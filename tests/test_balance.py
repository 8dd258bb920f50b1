"""The DCM stabilizer: its law, COM shift, estimator and foot damping against closed forms, and
walks: open loop unchanged, the estimator within a millimetre of the truth, a push the open-loop
walk falls from survived."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hsrwalk.balance.damping import ankle_turn, damp_soles
from hsrwalk.balance.dcm import com_shift, dcm_law
from hsrwalk.balance.estimator import estimate, kinematic_com, sole_offsets
from hsrwalk.balance.state import balance_constants, new_balance
from hsrwalk.errors import SpecError
from hsrwalk.gait.kernels import SAMPLE
from hsrwalk.robot.kinematics.numeric_ik import leg_fk
from hsrwalk.robot.kinematics.tree_com import chain_com
from hsrwalk.sim.engines.world import make_world
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.spec import SimSpec, validate
from hsrwalk.spec.balance import BalanceSpec
from hsrwalk.spec.experiment import load_experiment
from hsrwalk.spec.imported import load_any_robot
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

WALK = ROOT / "experiments" / "walk.yaml"
CALIBRATED = ROOT / "data" / "robots" / "hsrix-calibrated.yaml"
ZC, G, DT, L, W = 0.2395, 9.81, 0.005, 0.10, 0.06
OMEGA = math.sqrt(G / ZC)


def _row(com=(0.0, 0.0), vel=(0.0, 0.0), zmp=(0.0, 0.0), feet=((0.0, 0.05), (0.0, -0.05))):
    """A pattern sample with both soles on the ground at ``feet`` (x, y) [m]."""
    row = np.zeros(1, SAMPLE)[0]
    row["com"], row["com_vel"], row["zmp"] = com, vel, zmp
    for k, (x, y) in enumerate(feet):
        row["feet"][k]["pos"] = (x, y, 0.0)
    return row


def _constants(**spec: object):
    return balance_constants(validate(BalanceSpec, {"kind": "dcm", **spec}), ZC, G, DT, L, W)


def test_desired_zmp_is_the_dcm_law_clamped_to_the_support():
    """p_d = p_ref + k_p (ξ - ξ_ref), ξ = c + v / ω, inside the soles; a p_d beyond them is the
    support polygon's nearest point."""
    c, b = _constants(k_p=2.5), new_balance()
    b["c"], b["v"] = (0.01, 0.002), (0.03, -0.01)
    row = _row(com=(0.0, 0.0), vel=(0.02, 0.0), zmp=(0.005, 0.0))
    dcm_law(row, c, b)
    xi = np.array([0.01 + 0.03 / OMEGA, 0.002 - 0.01 / OMEGA])
    assert b["xi"] == pytest.approx(xi)
    assert b["p_d"] == pytest.approx([0.005 + 2.5 * (xi[0] - 0.02 / OMEGA), 2.5 * xi[1]])
    b["v"] = (1.0, 0.0)  # a DCM far ahead: p_d at the toes' edge, x = L / 2
    dcm_law(row, c, b)
    assert b["p_d"][0] == pytest.approx(L / 2)


def test_com_shift_accelerates_by_the_admittance():
    """Admittance alone (no LIPM share, no damping): one sample moves the shift's rate by
    dt A (p_measured - p_d) and the shift by dt times that; the shift stops at its limit."""
    c, b = _constants(com_lipm=0.0, com_damping=0.0, com_admittance=1.5), new_balance()
    b["p_d"] = (0.01, -0.02)
    com_shift(_row(), np.array([0.03, 0.0, 0.0]), True, c, b)
    rate = DT * 1.5 * OMEGA**2 * np.array([0.02, 0.02])
    assert b["offset_vel"] == pytest.approx(rate)
    assert b["offset"] == pytest.approx(DT * rate)
    for _ in range(2000):
        com_shift(_row(), np.array([0.03, 0.0, 0.0]), True, c, b)
    assert b["offset"] == pytest.approx([0.15 * ZC] * 2)
    assert (b["offset_vel"] == 0).all()


def test_estimator_follows_a_lipm_that_falls_away():
    """A LIPM over a ZMP at the origin, c = c0 cosh(ω t): fed the exact positions and the ZMP,
    the filter's velocity is within 1 % of c0 ω sinh(ω t) after 0.5 s (its prediction is the
    same LIPM, so it has no lag to make up)."""
    c, b = _constants(), new_balance()
    truth = np.zeros(4)
    for k in range(101):
        t = k * DT
        x = 0.01 * math.cosh(OMEGA * t)
        estimate(c, True, np.array([x, 0.0]), np.zeros(2), True, truth, b)
    assert b["v"][0] == pytest.approx(0.01 * OMEGA * math.sinh(OMEGA * 0.5), rel=0.01)


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_kinematic_com_of_the_standing_robot_is_the_engine_s(robot_spec, engine):
    """Standing at rest: the COM from the encoders, the IMU and the soles' planned places is the
    engine's within 1 mm, and the two soles share it by their forces."""
    with make_world(robot_spec, validate(SimSpec, {"engine": engine})) as w:
        for _ in range(100):
            w.step(w.nominal.q)
        s, (com, _) = w.sense(), w.com_state()
        half = robot_spec.foot_spacing / 2
        planned = np.array([[0.0, half, 0.0], [0.0, -half, 0.0]])
        out, b = np.empty(2), new_balance()
        forces = np.array([s.left.force, s.right.force])
        ok = kinematic_com(s.q, s.base_quat, forces, planned, w.ik.args, b,
                           np.zeros((2, 6, 3, 3)), out)  # fmt: skip
    assert ok and (b["anchored"] == 1).all()
    assert np.abs(out - com[:2]).max() < 1e-3


def _tree_frames(q, ik):
    """The kinematic tree's body frames in the torso frame at ``q`` (chain_com's)."""
    n = q.shape[0]
    Rt, pt = np.empty((n + 1, 3, 3)), np.empty((n + 1, 3))
    chain_com(q, ik.parent, ik.axis, ik.axis_vec, ik.place_R, ik.place_p, ik.mass, ik.lever, Rt,
              pt, np.empty(3))  # fmt: skip
    return Rt, pt


@pytest.mark.parametrize("name", ["hsrix", "jvrc1", "talos"])
def test_soles_from_the_tree_are_the_legs_own(name):
    """On every shipped robot, the soles and the ankles' frames the estimator takes from the
    kinematic tree's body frames are the legs' own forward kinematics (to 1e-12 m and 1e-12),
    at a posture off the nominal and a tilted torso."""
    robot = load_any_robot(ROOT / "data" / "robots" / f"{name}.yaml")
    with make_world(robot, validate(SimSpec, {"engine": "mujoco"})) as w:
        q, ik = w.nominal.q + np.linspace(-0.05, 0.05, 12), w.ik.args
    c, s = math.cos(0.2), math.sin(0.2)
    R = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]) @ np.array(
        [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]]
    )
    Rw, rel = np.zeros((2, 6, 3, 3)), np.zeros((2, 3))
    sole_offsets(R, *_tree_frames(q, ik), ik.legs, rel, Rw)
    for side in range(2):
        Rj, pj, p, Rs = np.empty((6, 3, 3)), np.empty((6, 3)), np.empty(3), np.empty((3, 3))
        leg_fk(ik.legs[side], q[6 * side : 6 * side + 6], np.zeros(3), R, Rj, pj, p, Rs)
        assert np.abs(rel[side] - p).max() < 1e-12
        assert np.abs(Rw[side, 4:] - Rj[4:]).max() < 1e-12


def test_ankle_turn_turns_each_foot_by_its_damping_angles(robot_spec):
    """Adding the damping angles (θx, θy) to the ankles turns each sole, relative to the torso,
    by the rotation about the world's x and y they name (to first order: within 5 % of them)."""
    with make_world(robot_spec, SimSpec()) as w:
        q, ik = w.nominal.q.copy(), w.ik.args
    Rw, rel = np.zeros((2, 6, 3, 3)), np.zeros((2, 3))
    sole_offsets(np.eye(3), *_tree_frames(q, ik), ik.legs, rel, Rw)
    b = new_balance()
    b["ankle"] = ((0.02, -0.03), (-0.01, 0.015))
    turned = q.copy()
    ankle_turn(ik.legs, Rw, b, turned)
    for s in range(2):
        Rs = []
        for angles in (q, turned):
            R, p = np.empty((3, 3)), np.empty(3)
            leg_fk(ik.legs[s], angles[6 * s : 6 * s + 6], np.zeros(3), np.eye(3),
                   np.zeros((6, 3, 3)), np.zeros((6, 3)), p, R)  # fmt: skip
            Rs.append(R)
        d = Rs[1] @ Rs[0].T
        turn = np.array([d[2, 1] - d[1, 2], d[0, 2] - d[2, 0]]) / 2
        assert turn == pytest.approx(b["ankle"][s], rel=0.05)


def test_foot_damping_turns_toward_the_desired_cop():
    """A sole whose CoP lies behind and to the left of the desired one turns toe-down (+θy)
    and about +x (lifting its left edge onto its right), each at K (F / m g) times the CoP
    error; one off the ground only leaks toward zero."""
    c, b = _constants(foot_damping=2.0), new_balance()
    b["p_d"] = (0.01, -0.05)
    b["ankle"][1] = (0.05, 0.05)
    row = _row()
    cops = np.array([[0.0, 0.0, 0.0], [-0.01, -0.04, 0.0]])
    damp_soles(row, np.array([0.0, 50.0]), cops, 50.0, c, b)
    assert b["ankle"][0] == pytest.approx([0.0, 0.0])
    step = 2.0 * OMEGA / ZC * DT  # the gain is in omega per Zc of CoP error
    leak = 1 - 0.2 * OMEGA * DT
    assert b["ankle"][1][1] == pytest.approx(0.05 * leak + step * 0.02)
    assert b["ankle"][1][0] == pytest.approx(0.05 * leak + step * 0.01)


def test_balance_spec_errors_name_the_field():
    """A DCM gain below 1 (a diverging DCM) and an unknown condition are one-line errors that
    name the field and the value."""
    with pytest.raises(SpecError) as err:
        load_walk(WALK, {"balance": {"kind": "dcm", "k_p": 0.5}})
    assert str(err.value) == "balance.k_p: must be >= 1, got 0.5"
    with pytest.raises(SpecError) as err:
        load_experiment(ROOT / "experiments" / "paper.yaml", {"conditions": ["cpg+pid"]})
    assert str(err.value).startswith("conditions.0: unknown condition 'cpg+pid' (vertical motions:")
    assert "as e.g. 'cpg+dcm'), got 'cpg+pid'" in str(err.value)
    spec = load_experiment(ROOT / "experiments" / "paper.yaml",
                           {"conditions": ["constant+open-loop", "cpg+dcm"]})  # fmt: skip
    assert spec.conditions == ("constant", "cpg+dcm")


def _walk(balance: dict, push: float | None = None):
    pushes = [] if push is None else [
        {"step": 1, "phase": 0.5, "direction": "inward", "impulse": push, "duration": 0.1}
    ]  # fmt: skip
    over = {"sim.engine": "mujoco", "gait.n_steps": 3, "condition": "cpg-feedback",
            "balance": balance, "disturbances": {"pushes": pushes}}  # fmt: skip
    return rollout(load_walk(WALK, over), keep_trace=False).metrics


def test_open_loop_is_the_walk_it_was():
    """``balance: open-loop`` dumps as a spec without it (the same cache key) and walks bit for
    bit as it; its stabilizer metrics are NaN."""
    plain, explicit = load_walk(WALK), load_walk(WALK, {"balance": {"kind": "open-loop"}})
    assert "balance" not in plain.model_dump(mode="json")
    assert plain.model_dump_json() == explicit.model_dump_json()
    m = _walk({"kind": "open-loop"})
    assert m == _walk({"kind": "open-loop"}) and math.isnan(m.dcm_error_rms_mm)


def test_dcm_walk_estimates_within_a_millimetre_and_tracks_the_zmp():
    """On flat ground the kinematic estimate's COM is within 1 mm rms of the engine's and its
    DCM within 2 mm; the stabilized walk's ZMP deviates less than the open-loop walk's."""
    dcm, open_loop = _walk({"kind": "dcm"}), _walk({"kind": "open-loop"})
    assert dcm.outcome == "completed"
    assert dcm.est_com_rms_mm < 1.0 and dcm.est_dcm_rms_mm < 2.0
    assert dcm.zmp_var_x_cm2 < open_loop.zmp_var_x_cm2
    assert dcm.zmp_var_y_cm2 < open_loop.zmp_var_y_cm2


@pytest.mark.parametrize("estimator", ["kinematic", "ground-truth"])
def test_dcm_survives_a_push_the_open_loop_walk_falls_from(estimator):
    """A 1.2 N s push toward the swing foot at mid single support fells the open-loop walk; the
    DCM stabilizer walks on, with either estimator."""
    assert _walk({"kind": "open-loop"}, push=1.2).outcome == "fall"
    m = _walk({"kind": "dcm", "estimator": {"kind": estimator}}, push=1.2)
    assert m.outcome == "completed"


def test_a_shift_the_legs_cannot_reach_saturates():
    """A 1.6 N s backward push on the stabilized constant-height walk (calibrated HSR-IX, 4 cm
    steps) asks the stance leg for more than it reaches: with ``reach: fail`` the walk ends at
    the knee-stretch singularity, with ``reach: saturate`` the shift shrinks and the walk
    completes. Unpushed, the two walk bit for bit alike (nothing to saturate). The default is
    ``saturate`` and it dumps, so no cached ``fail`` walk of an older spec answers for it."""
    from hsrwalk.spec import load_robot

    def walk(reach: str, impulse: float | None):
        pushes = [] if impulse is None else [
            {"step": 3, "direction": "backward", "impulse": impulse, "duration": 0.1}
        ]  # fmt: skip
        over = {"sim.engine": "mujoco", "gait.n_steps": 5, "condition": "constant",
                "gait.command.step_length": 0.04, "balance": {"kind": "dcm", "reach": reach},
                "disturbances": {"pushes": pushes}}  # fmt: skip
        spec = load_walk(WALK, over)
        spec = spec.model_copy(update={"robot": load_robot(CALIBRATED)})
        return rollout(spec, keep_trace=False).metrics

    assert BalanceSpec(kind="dcm").reach == "saturate"
    assert BalanceSpec(kind="dcm").model_dump()["reach"] == "saturate"
    assert walk("fail", 1.6).outcome == "singularity"
    assert walk("saturate", 1.6).outcome == "completed"
    assert walk("fail", None).to_dict() == walk("saturate", None).to_dict()
