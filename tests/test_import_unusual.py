"""Issue 37: bipeds the shipped robots are not, built by the tests from HSR-IX's generated URDF
(a base raised above the hips, legs below a waist, a fixed-link foot beside an unreadable mesh,
an MJCF without a free joint) and a catalogue of impossible files, none ending in a traceback."""

from __future__ import annotations

import logging
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hsrwalk.cli import app
from hsrwalk.robot.importing.discover import discover
from hsrwalk.robot.importing.equivalent import engine_inputs
from hsrwalk.robot.importing.import_file import import_file
from hsrwalk.robot.importing.imported import import_robot
from hsrwalk.robot.kinematics.ik import PROBE_REACH, ComTrackingIK
from hsrwalk.robot.urdf import generate_urdf
from hsrwalk.spec import load_robot
from tests import imported_robots

runner = CliRunner()
#: How far the raised base sits above the hips [m] (Romeo's body: 0.2 m).
RAISE = 0.12


def _urdf(tmp: Path, name: str, text: str) -> Path:
    path = tmp / f"{name}.urdf"
    path.write_text(text)
    return path


def _hsrix() -> str:
    return generate_urdf(load_robot(imported_robots.HSRIX))


def _raised() -> str:
    """HSR-IX with its hips RAISE below the torso link's origin."""
    text = _hsrix()
    for side, y in (("l", "0.035"), ("r", "-0.035")):
        text = text.replace(
            f'<joint name="{side}_hip_yaw" type="revolute"><parent link="torso"/><child '
            f'link="{side}_hip_yaw_link"/><origin xyz="0 {y} 0"',
            f'<joint name="{side}_hip_yaw" type="revolute"><parent link="torso"/><child '
            f'link="{side}_hip_yaw_link"/><origin xyz="0 {y} {-RAISE}"',
        )
    return text


def test_a_base_above_the_hips_imports_and_its_probe_puts_the_hips_at_reach(tmp_path):
    """The IK's probe stance raises the torso by the hips' depth below it: the hips, not the base
    link, stand at PROBE_REACH of the leg length (the old probe folded such legs to a limit)."""
    path = _urdf(tmp_path, "raised", _raised())
    assert f"{-RAISE}" in path.read_text()
    spec = import_file(str(path), tmp_path / "raised.yaml").spec
    robot, model = engine_inputs(import_robot(spec))
    ik = ComTrackingIK(robot, model)
    hip_z = float(model.leg_chains()["left"].hip_base[2])
    assert hip_z == pytest.approx(-RAISE, abs=1e-9)
    assert ik.probe_height() == pytest.approx(robot.leg_length * PROBE_REACH + RAISE, abs=1e-9)
    result = runner.invoke(app, ["robot", "check", str(tmp_path / "raised.yaml"), "--seconds", "1"])
    assert result.exit_code == 0 and "stood" in result.output, result.output


def _waist() -> str:
    """HSR-IX with a revolute waist: the hips hang on a pelvis below it."""
    text = _hsrix().replace('<parent link="torso"/><child link="l_hip_yaw_link"/>',
                            '<parent link="pelvis"/><child link="l_hip_yaw_link"/>')  # fmt: skip
    text = text.replace('<parent link="torso"/><child link="r_hip_yaw_link"/>',
                        '<parent link="pelvis"/><child link="r_hip_yaw_link"/>')  # fmt: skip
    waist = (
        '<joint name="waist" type="revolute"><parent link="torso"/><child link="pelvis"/>'
        '<origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="3" '
        'velocity="6"/></joint><link name="pelvis"><inertial><mass value="0.2"/><inertia '
        'ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>'
    )
    return text.replace("</robot>", waist + "</robot>")


def test_legs_below_a_waist_are_found_and_the_waist_locked(tmp_path):
    """Seven joints from the root to each foot: import finds legs.root (the pelvis), says so in
    its comment, locks the waist, and the robot stands."""
    path = _urdf(tmp_path, "waist", _waist())
    found = discover(str(path))
    assert found.data["legs"]["root"] == "pelvis"  # type: ignore[index]
    assert "longer than six" in found.notes["legs.root"]
    spec = import_file(str(path), tmp_path / "waist.yaml").spec
    assert spec.legs.root == "pelvis"
    assert "root: pelvis   # the link both legs' last six" in (tmp_path / "waist.yaml").read_text()
    robot = import_robot(spec)
    assert "waist" not in robot.reduced.names and robot.joints["left"][0] == "l_hip_yaw"
    assert robot.mass == pytest.approx(load_robot(imported_robots.HSRIX).mass + 0.2, rel=1e-9)


def _fixed_foot() -> str:
    """HSR-IX whose feet carry their box on a plate link fixed below an F/T sensor link, a named
    sole frame below, and an arm link whose mesh cannot be read."""
    text = _hsrix()
    text = re.sub(r"<collision>.*?</collision>", "", text)
    links = []
    for s in "lr":
        links.append(
            f'<joint name="{s}_ft" type="fixed"><parent link="{s}_foot"/><child link="{s}_ft_link"/>'
            f'<origin xyz="0 0 -0.01"/></joint><link name="{s}_ft_link"/>'
            f'<joint name="{s}_plate" type="fixed"><parent link="{s}_ft_link"/><child '
            f'link="{s}_foot_plate"/><origin xyz="0 0 -0.01"/></joint><link name="{s}_foot_plate">'
            '<collision><origin xyz="0.005 0 -0.005"/><geometry><box size="0.1 0.06 0.01"/>'
            "</geometry></collision></link>"
            f'<joint name="{s}_sole_joint" type="fixed"><parent link="{s}_foot_plate"/><child '
            f'link="{s}_sole"/><origin xyz="0.005 0 -0.01"/></joint><link name="{s}_sole"/>'
        )
    arm = (
        '<joint name="arm" type="fixed"><parent link="torso"/><child link="arm_link"/></joint>'
        '<link name="arm_link"><collision><geometry><mesh filename="missing/arm.stl"/>'
        "</geometry></collision></link>"
    )
    return text.replace("</robot>", "".join(links) + arm + "</robot>")


def test_a_fixed_link_foot_is_sized_from_its_box_beside_an_unreadable_mesh(tmp_path, caplog):
    """The sole frame l_sole hangs two fixed links below the ankle; the plate's 100 x 60 mm box
    sizes it although the arm's mesh cannot be read, which is warned about by its link."""
    path = _urdf(tmp_path, "fixedfoot", _fixed_foot())
    with caplog.at_level(logging.WARNING, logger="hsrwalk"):
        found = discover(str(path))
    sole = found.data["legs"]["left"]["sole"]  # type: ignore[index]
    assert sole["frame"] == "l_sole"
    assert (sole["length"], sole["width"]) == pytest.approx((0.1, 0.06), abs=1e-4)
    assert any("link arm_link" in r.getMessage() and "arm.stl" in r.getMessage()
               for r in caplog.records)  # fmt: skip


@pytest.mark.parametrize("root", ["", "<freejoint/>", '<joint type="free"/>'])
def test_an_mjcf_with_or_without_a_free_joint_imports(tmp_path, root):
    """HSR-IX's MJCF with no free joint (the Boost.Python signature crash of pin 4.1.0), a
    ``<freejoint/>`` or a ``<joint type="free">``: the same legs and mass as its URDF."""
    spec = imported_robots.hsrix_mjcf(tmp_path)
    text = Path(spec.description).read_text()
    edited = re.sub(r'<joint name="root" type="free"[^>]*/>', root, text)
    edited = re.sub(r"<keyframe>.*?</keyframe>", "", edited, flags=re.S)
    edited = edited.replace('<size nkey="1"/>', "")
    assert edited != text and ("free" in edited) == bool(root)
    path = tmp_path / "edited.xml"
    path.write_text(edited)
    urdf = imported_robots.hsrix(tmp_path)
    posture = urdf.posture.model_dump()
    robot = import_robot(
        spec.model_copy(update={"description": str(path), "posture": urdf.posture})
    )
    assert posture["joints"] and robot.full.joints[1].shortname() == "JointModelFreeFlyer"
    assert robot.mass == pytest.approx(import_robot(urdf).mass, rel=1e-9)
    assert robot.joints == import_robot(urdf).joints


def _edit(old: str, new: str) -> str:
    text = _hsrix()
    assert old in text
    return text.replace(old, new, 1)


LEG_MASS = '<mass value="0.1"/><inertia ixx="1.5e-05" ixy="0" ixz="0" iyy="1.5e-05"'
LIMIT = '<limit lower="-0.8" upper="0.8"'
#: name -> (file text, the error line's start after ``error: ``).
CATALOGUE = {
    "negative-mass": (
        _edit('<mass value="0.1"/>', '<mass value="-0.1"/>'),
        "robot.description: link l_hip_yaw_link has mass -0.1 kg, it must be positive",
    ),
    "zero-mass-leg": (
        _edit(LEG_MASS, '<mass value="0"/><inertia ixx="1.5e-05" ixy="0" ixz="0" iyy="1.5e-05"'),
        "robot.description: link l_hip_yaw_link has mass 0 kg (with every link fixed to it)",
    ),
    "not-positive-definite": (
        _edit(LEG_MASS, '<mass value="0.1"/><inertia ixx="-1.5e-05" ixy="0" ixz="0" iyy="1.5e-05"'),
        "robot.description: link l_hip_yaw_link's inertia is not positive definite",
    ),
    "triangle": (
        _edit(LEG_MASS, '<mass value="0.1"/><inertia ixx="9e-05" ixy="0" ixz="0" iyy="1.5e-05"'),
        "robot.description: link l_hip_yaw_link's inertia (with every link fixed to it) breaks "
        "the triangle inequality",
    ),
    "lower-above-upper": (
        _edit(LIMIT, '<limit lower="0.8" upper="-0.8"'),
        "robot.description: joint l_hip_yaw's lower limit 0.8 is above its upper limit -0.8",
    ),
    "nan": (
        _edit('<mass value="0.1"/>', '<mass value="nan"/>'),
        "robot.description: <mass name='(unnamed)'> value='nan' is not a finite number",
    ),
    "inf": (
        _edit(LIMIT, '<limit lower="-inf" upper="0.8"'),
        "robot.description: <limit name='(unnamed)'> lower='-inf' is not a finite number",
    ),
    "empty": ("", "robot.description:"),
    "not-xml": ("<robot", "robot.description:"),
    "no-legs": ('<robot name="r"><link name="a"/></robot>', "robot.legs: 0 chains"),
}


@pytest.mark.parametrize("name", sorted(CATALOGUE))
def test_the_catalogue_fails_in_one_line(tmp_path, name):
    """Each bad or impossible file: exit 2, one line naming the link or joint and the value, no
    traceback, nothing written."""
    text, start = CATALOGUE[name]
    path = _urdf(tmp_path, name, text)
    out = tmp_path / "r.yaml"
    result = runner.invoke(app, ["robot", "import", str(path), "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert result.output.startswith(f"error: {start}"), result.output
    assert result.output.count("\n") == 1 and "Traceback" not in result.output
    assert not out.exists()


@pytest.mark.parametrize("name", ["humanoid.xml", "humanoid_symmetric.xml", "walker2d.xml"])
def test_pybullet_data_mjcfs_fail_in_one_line(tmp_path, name):
    """pybullet_data's MJCFs (no free joint; composite hip joints) end in one line, exit 2."""
    pybullet_data = pytest.importorskip("pybullet_data")
    path = Path(pybullet_data.getDataPath()) / "mjcf" / name
    result = runner.invoke(app, ["robot", "import", str(path), "--out", str(tmp_path / "r.yaml")])
    assert result.exit_code == 2, result.output
    assert result.output.startswith("error: robot.legs: 0 chains of six revolute joints")
    assert result.output.count("\n") == 1


def test_an_mjcf_with_includes_and_default_classes_imports_as_the_flat_one(tmp_path):
    """HSR-IX's MJCF rewritten as users write theirs: its bodies in an ``<include>``d file, the
    pitch joints' axis and the soles' box type given by ``<default>`` classes. It imports to the
    flat file's spec: the same joints, soles, mass and nominal COM (a class ignored would turn the
    pitch joints about z and the soles into spheres)."""
    from hsrwalk.robot.importing.equivalent import engine_inputs
    from hsrwalk.robot.importing.import_file import import_file

    flat = imported_robots.hsrix_mjcf(tmp_path)
    text = Path(flat.description).read_text()
    text = re.sub(r"<keyframe>.*?</keyframe>", "", text, flags=re.S).replace('<size nkey="1"/>', "")
    body = re.search(r"<worldbody>.*</worldbody>", text, re.S).group(0)  # type: ignore[union-attr]
    classed = body.replace('axis="0 1 0"', 'class="pitch"').replace(
        'pos="0 0 -0.025" type="box"', 'pos="0 0 -0.025" class="sole"'
    )
    assert classed.count('class="pitch"') == 6 and classed.count('class="sole"') == 2
    (tmp_path / "parts").mkdir()
    (tmp_path / "parts" / "body.xml").write_text(f"<mujoco>{classed}</mujoco>")
    defaults = (
        '<default><default class="pitch"><joint axis="0 1 0"/></default>'
        '<default class="sole"><geom type="box"/></default></default>'
    )
    main = text.replace(body, f'{defaults}<include file="parts/body.xml"/>')
    (tmp_path / "main.xml").write_text(main)
    (tmp_path / "flat.xml").write_text(text)
    ours = import_file(str(tmp_path / "main.xml"), tmp_path / "main.yaml").spec
    theirs = import_file(str(tmp_path / "flat.xml"), tmp_path / "flat.yaml").spec
    assert ours.legs == theirs.legs and ours.posture == theirs.posture
    a, b = (engine_inputs(import_robot(s))[0] for s in (ours, theirs))
    assert a.mass == pytest.approx(b.mass, rel=1e-12)
    assert a.nominal.com_height == pytest.approx(b.nominal.com_height, abs=1e-9)
    assert a.legs.foot == b.legs.foot
