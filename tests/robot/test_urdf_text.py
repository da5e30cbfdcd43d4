"""A request's URDF text: bounded, no DOCTYPE, meshes left out, nothing that names a file."""

from __future__ import annotations

from pathlib import Path
from xml.etree import ElementTree as ET

import pytest

from stairs.exceptions import InvalidRobotModel
from stairs.robot.urdf_text import MAX_URDF_BYTES, MAX_URDF_ELEMENTS, UrdfText

BOX = (Path(__file__).resolve().parents[2] / "docs" / "examples" / "box_biped.urdf").read_text()


def _refused(text: str) -> str:
    with pytest.raises(InvalidRobotModel) as err:
        UrdfText.parse(text)
    assert err.value.part == "urdf"
    assert err.value.code == "schema"
    return err.value.reason


def test_primitive_urdf_is_kept_whole() -> None:
    urdf = UrdfText.parse(BOX)
    assert urdf.name == "box_biped"
    assert urdf.left_out == ()
    before, after = ET.fromstring(BOX), ET.fromstring(urdf.text)
    assert [e.tag for e in before.iter()] == [e.tag for e in after.iter()]


def test_meshes_are_left_out_and_named() -> None:
    text = BOX.replace('<box size="0.22 0.1 0.03"/>', '<mesh filename="package://box/foot.stl"/>', 2)
    urdf = UrdfText.parse(text)
    assert urdf.left_out == ("left_foot",)  # its visual and its collision, both meshes
    assert "filename" not in urdf.text
    left = next(link for link in ET.fromstring(urdf.text).iter("link") if link.get("name") == "left_foot")
    assert left.find("visual") is None
    assert left.find("collision") is None


def test_a_texture_is_dropped_and_any_other_file_is_refused() -> None:
    texture = BOX.replace("<robot name=\"box_biped\">", '<robot name="box_biped"><material name="m"><texture '
                          'filename="/etc/passwd"/></material>', 1)  # fmt: skip
    assert "/etc/passwd" not in UrdfText.parse(texture).text
    other = BOX.replace('<robot name="box_biped">', '<robot name="box_biped"><gazebo filename="/etc/shadow"/>', 1)
    assert _refused(other) == "<gazebo> names a file ('/etc/shadow')"


def test_doctype_and_entities_are_refused() -> None:
    bomb = '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa">]><robot name="r"><link name="a"/></robot>'
    assert _refused(bomb) == "may not declare a DOCTYPE or entities"
    external = '<!DOCTYPE r SYSTEM "file:///etc/passwd"><robot name="r"><link name="a"/></robot>'
    assert _refused(external) == "may not declare a DOCTYPE or entities"


def test_size_and_counts_are_bounded() -> None:
    big = BOX.replace("</robot>", "<!--" + "x" * MAX_URDF_BYTES + "--></robot>")
    assert _refused(big) == f"is {len(big.encode())} bytes, over the limit of {MAX_URDF_BYTES}"
    links = "".join(f'<link name="l{i}"/>' for i in range(MAX_URDF_ELEMENTS + 1))
    assert _refused(f'<robot name="r">{links}</robot>') == f"has {MAX_URDF_ELEMENTS + 1} links, over the limit of 200"


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ("<robot name='r'><link name='a'>", "is not well-formed XML: no element found: line 1, column 31"),
        ("<sdf version='1.6'/>", "the root element must be <robot>, got <sdf>"),
        ("<robot name='r'/>", "has no <link>"),
    ],
)
def test_what_is_not_a_urdf_says_why(text: str, reason: str) -> None:
    assert _refused(text) == reason


def test_geometry_count_depth_and_mimic_are_bounded() -> None:
    spheres = "".join('<visual><geometry><sphere radius="0.01"/></geometry></visual>' for _ in range(401))
    many = BOX.replace('<link name="pelvis">', f'<link name="pelvis">{spheres}', 1)
    own = BOX.count("<visual>") + BOX.count("<collision>")
    assert _refused(many) == f"has {401 + own} visual and collision elements, over the limit of 400"
    deep = BOX.replace("</robot>", "<x>" * 2000 + "</x>" * 2000 + "</robot>")
    assert _refused(deep) == "nests elements 2001 deep, over the limit of 32"
    mimic = BOX.replace(
        '<joint name="right_knee" type="revolute">',
        '<joint name="right_knee" type="revolute"><mimic joint="left_knee"/>',
    )
    assert _refused(mimic) == "joint 'right_knee' mimics another: mimic joints are not supported"
