"""A URDF given as text in a request, made safe to load: bounded, and reading no file."""

from __future__ import annotations

import re
from dataclasses import dataclass
from xml.etree import ElementTree as ET

from stairs.exceptions import InvalidRobotModel

__all__ = ["MAX_URDF_BYTES", "MAX_URDF_DEPTH", "MAX_URDF_ELEMENTS", "MAX_URDF_GEOMETRIES", "UrdfText"]

MAX_URDF_BYTES = 256 * 1024
"""Longest URDF text accepted, in bytes (TALOS's full URDF is 110 kB)."""

MAX_URDF_ELEMENTS = 200
"""Most links and most joints accepted (each; TALOS has 60 links)."""

MAX_URDF_GEOMETRIES = 400
"""Most ``<visual>`` and ``<collision>`` elements accepted, together: Pinocchio's geometry
build grows faster than linearly with them (4 370 spheres on one link took 44 s to load)."""

MAX_URDF_DEPTH = 32
"""Deepest element nesting accepted (a URDF needs 6: robot, link, visual, geometry, box...);
writing the cleaned text back is recursive in the XML library."""

# A DOCTYPE can declare entities that expand without bound or name external files.
_DOCTYPE = re.compile(r"<!\s*(DOCTYPE|ENTITY)", re.IGNORECASE)


@dataclass(frozen=True)
class UrdfText:
    """URDF text that Pinocchio may read: no DOCTYPE or entity, no element naming a file.

    Meshes are optional: a ``<visual>`` or ``<collision>`` whose geometry is a ``<mesh>`` is left
    out (a request never makes the planner read a file), and so is a material's ``<texture>``.

    Attributes:
        text: the URDF as loaded. name: the ``<robot name>``.
        left_out: the links whose mesh geometry was left out, in document order.
    """

    text: str
    name: str
    left_out: tuple[str, ...]

    @classmethod
    def parse(cls, text: str) -> UrdfText:
        """Check and clean ``text``; raises InvalidRobotModel naming ``urdf`` and the reason."""
        size = len(text.encode("utf-8"))
        if size > MAX_URDF_BYTES:
            raise InvalidRobotModel("urdf", f"is {size} bytes, over the limit of {MAX_URDF_BYTES}")
        if _DOCTYPE.search(text):
            raise InvalidRobotModel("urdf", "may not declare a DOCTYPE or entities")
        try:
            root = ET.fromstring(text)
        except ET.ParseError as err:
            raise InvalidRobotModel("urdf", f"is not well-formed XML: {err}") from None
        if root.tag != "robot":
            raise InvalidRobotModel("urdf", f"the root element must be <robot>, got <{root.tag}>")
        depth = _depth(root)
        if depth > MAX_URDF_DEPTH:
            raise InvalidRobotModel("urdf", f"nests elements {depth} deep, over the limit of {MAX_URDF_DEPTH}")
        links = root.findall("link")
        joints = root.findall("joint")
        for kind, found in (("links", links), ("joints", joints)):
            if len(found) > MAX_URDF_ELEMENTS:
                raise InvalidRobotModel("urdf", f"has {len(found)} {kind}, over the limit of {MAX_URDF_ELEMENTS}")
        if not links:
            raise InvalidRobotModel("urdf", "has no <link>")
        shapes = sum(len(link.findall(tag)) for link in links for tag in ("visual", "collision"))
        if shapes > MAX_URDF_GEOMETRIES:
            raise InvalidRobotModel(
                "urdf", f"has {shapes} visual and collision elements, over the limit of {MAX_URDF_GEOMETRIES}"
            )
        for joint in joints:
            if joint.find("mimic") is not None:  # Pinocchio would read the joint as independent
                raise InvalidRobotModel(
                    "urdf", f"joint {joint.get('name')!r} mimics another: mimic joints are not supported"
                )
        left_out: list[str] = []
        for link in links:
            for tag in ("visual", "collision"):
                for element in link.findall(tag):
                    if element.find("geometry/mesh") is not None:
                        link.remove(element)
                        if link.get("name", "") not in left_out:
                            left_out.append(link.get("name", ""))
        for material in root.iter("material"):
            for texture in material.findall("texture"):
                material.remove(texture)
        for element in root.iter():
            if "filename" in element.attrib:  # anything else that would name a file
                raise InvalidRobotModel("urdf", f"<{element.tag}> names a file ({element.get('filename')!r})")
        return cls(ET.tostring(root, encoding="unicode"), root.get("name", "urdf"), tuple(left_out))


def _depth(root: ET.Element) -> int:
    """How deep the elements nest, without recursion."""
    deepest, stack = 0, [(root, 1)]
    while stack:
        element, depth = stack.pop()
        deepest = max(deepest, depth)
        stack.extend((child, depth + 1) for child in element)
    return deepest
