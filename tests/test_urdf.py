"""The generated URDF: up to date with its spec, and the same mass and height in PyBullet and pinocchio."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.urdf import generate_urdf, joint_names
from hsrwalk.sim.engines.quiet import quiet_stdout

from .conftest import ROOT

with quiet_stdout():
    import pybullet


def test_shipped_urdf_is_up_to_date(robot_spec):
    """data/robots/hsrix.urdf is exactly what the spec generates (regenerate with `hsrwalk urdf`)."""
    shipped = (ROOT / "data" / "robots" / "hsrix.urdf").read_text()
    assert shipped == generate_urdf(robot_spec), "run: hsrwalk urdf data/robots/hsrix.yaml"


def test_every_link_has_inertial_and_soles_are_boxes(robot_spec):
    """Each link has an <inertial>; the only collision shapes are boxes."""
    root = ET.fromstring(generate_urdf(robot_spec))
    links = root.findall("link")
    assert len(links) == 13
    for link in links:
        assert link.find("inertial") is not None, link.get("name")
    for col in root.iter("collision"):
        assert col.find("geometry/box") is not None
    joints = [j.get("name") for j in root.findall("joint")]
    assert joints == joint_names()


def test_mass_and_height_agree_in_pinocchio(robot_spec):
    """Pinocchio's total mass is 5.5 kg and its straight-leg height is 52.8 cm (to 1e-9)."""
    model = RobotModel(robot_spec)
    assert model.mass == pytest.approx(5.5, abs=1e-9)
    assert model.height() == pytest.approx(0.528, abs=1e-9)


def test_mass_and_height_agree_in_pybullet(robot_spec, tmp_path):
    """PyBullet loads the same 5.5 kg (no link defaulted to 1 kg) and the same 52.8 cm."""
    path = tmp_path / "r.urdf"
    path.write_text(generate_urdf(robot_spec))
    with quiet_stdout():
        c = pybullet.connect(pybullet.DIRECT)
    try:
        body = pybullet.loadURDF(
            str(path), [0, 0, 1], flags=pybullet.URDF_USE_INERTIA_FROM_FILE, physicsClientId=c
        )
        n = pybullet.getNumJoints(body, physicsClientId=c)
        masses = [pybullet.getDynamicsInfo(body, j, physicsClientId=c)[0] for j in range(-1, n)]
        assert sum(masses) == pytest.approx(5.5, abs=1e-9)
        # base: its position is the inertial frame; torso origin = base - com offset
        base = np.array(pybullet.getBasePositionAndOrientation(body, physicsClientId=c)[0])
        origin_z = base[2] - robot_spec.torso.com_height
        top = origin_z + robot_spec.torso_height
        foot = next(
            j
            for j in range(n)
            if pybullet.getJointInfo(body, j, physicsClientId=c)[12] == b"l_foot"
        )
        shape = pybullet.getCollisionShapeData(body, foot, physicsClientId=c)[0]
        state = pybullet.getLinkState(body, foot, physicsClientId=c)
        # link frame = inertial frame minus the inertial offset; the box is centred at the inertial origin
        centre_z = state[0][2]
        bottom = centre_z - shape[3][2] / 2
        assert top - bottom == pytest.approx(0.528, abs=1e-9)
    finally:
        pybullet.disconnect(c)


def test_right_masses_make_the_legs_differ(robot_spec):
    """legs.right_masses sets the right leg's links alone; the torso keeps the rest of ``mass``."""
    heavy = robot_spec.legs.masses.model_copy(update={"thigh": robot_spec.legs.masses.thigh * 2})
    legs = robot_spec.legs.model_copy(update={"right_masses": heavy})
    spec = robot_spec.model_copy(update={"legs": legs})
    root = ET.fromstring(generate_urdf(spec))
    mass = {
        ln.get("name"): float(ln.find("inertial/mass").get("value")) for ln in root.iter("link")
    }
    assert mass["r_thigh"] == pytest.approx(2 * mass["l_thigh"], rel=1e-8)
    assert sum(mass.values()) == pytest.approx(robot_spec.mass, abs=1e-8)
    assert spec.torso_mass == pytest.approx(robot_spec.torso_mass - robot_spec.legs.masses.thigh)
