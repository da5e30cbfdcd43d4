"""URDF export of the planar biped, so other tools (rerun, Pinocchio, viewers) load the same robot."""

from __future__ import annotations

import math
from xml.etree import ElementTree as ET

from stairs.robot.parameters import BipedParameters

__all__ = ["to_urdf"]

_RADIUS = 0.02  # [m] visual radius of the link cylinders


def _fmt(*values: float) -> str:
    return " ".join(f"{v:.12g}" for v in values)


def _link(robot: ET.Element, name: str, mass: float = 0.0, length: float = 0.0, axis: str = "x") -> None:
    link = ET.SubElement(robot, "link", name=name)
    if mass <= 0.0:
        return
    offset = (0.5 * length, 0.0, 0.0) if axis == "x" else (0.0, 0.0, 0.5 * length)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_fmt(*offset), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=_fmt(mass))
    i_perp = mass * length**2 / 12.0
    i_axis = 1e-9 * mass
    ixx, iyy, izz = (i_axis, i_perp, i_perp) if axis == "x" else (i_perp, i_perp, i_axis)
    ET.SubElement(inertial, "inertia", ixx=_fmt(ixx), iyy=_fmt(iyy), izz=_fmt(izz), ixy="0", ixz="0", iyz="0")
    # Cylinders are along z in URDF: turn them onto the link's axis.
    rpy = "0 1.5707963267949 0" if axis == "x" else "0 0 0"
    for tag in ("visual", "collision"):
        element = ET.SubElement(link, tag)
        ET.SubElement(element, "origin", xyz=_fmt(*offset), rpy=rpy)
        geometry = ET.SubElement(element, "geometry")
        ET.SubElement(geometry, "cylinder", radius=_fmt(_RADIUS), length=_fmt(length))


def _joint(
    robot: ET.Element,
    name: str,
    kind: str,
    parent: str,
    child: str,
    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0),
    axis: str = "0 1 0",
) -> None:
    joint = ET.SubElement(robot, "joint", name=name, type=kind)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_fmt(*xyz), rpy="0 0 0")
    if kind == "fixed":
        return
    ET.SubElement(joint, "axis", xyz=axis)
    bound = 100.0 if kind == "prismatic" else 2.0 * math.pi
    ET.SubElement(joint, "limit", lower=_fmt(-bound), upper=_fmt(bound), effort="1000", velocity="100")


def to_urdf(parameters: BipedParameters | None = None, name: str = "paper_toe_foot") -> str:
    """The biped as a URDF document with the same joints and frames as :class:`BipedModel`.

    Joint names are the point names of the paper (H, K1, A1, S1, ...), fixed joints U, T1, T2
    mark the torso top and the toe tips. Every revolute joint turns about +y.
    """
    p = parameters or BipedParameters()
    robot = ET.Element("robot", name=name)
    _link(robot, "world")
    _link(robot, "slider_x")
    _link(robot, "pelvis")
    _link(robot, "torso", p.m5, p.l5, axis="z")
    _link(robot, "torso_top")
    _joint(robot, "base_x", "prismatic", "world", "slider_x", axis="1 0 0")
    _joint(robot, "H", "prismatic", "slider_x", "pelvis", axis="0 0 1")
    _joint(robot, "torso", "revolute", "pelvis", "torso")
    _joint(robot, "U", "fixed", "torso", "torso_top", xyz=(0.0, 0.0, p.l5))
    legs = {
        1: (p.l1, p.l2, p.l6, p.l7, p.m1, p.m2, p.m6, p.m7),
        2: (p.l3, p.l4, p.l8, p.l9, p.m3, p.m4, p.m8, p.m9),
    }
    for leg, (lt, ls, la, lo, mt, ms, ma, mo) in legs.items():
        _link(robot, f"thigh{leg}", mt, lt)
        _link(robot, f"shank{leg}", ms, ls)
        _link(robot, f"foot{leg}", ma, la)
        _link(robot, f"toe{leg}", mo, lo)
        _link(robot, f"toe_tip{leg}")
        _joint(robot, f"hip{leg}", "revolute", "pelvis", f"thigh{leg}")
        _joint(robot, f"K{leg}", "revolute", f"thigh{leg}", f"shank{leg}", xyz=(lt, 0.0, 0.0))
        _joint(robot, f"A{leg}", "revolute", f"shank{leg}", f"foot{leg}", xyz=(ls, 0.0, 0.0))
        _joint(robot, f"S{leg}", "revolute", f"foot{leg}", f"toe{leg}", xyz=(la, 0.0, 0.0))
        _joint(robot, f"T{leg}", "fixed", f"toe{leg}", f"toe_tip{leg}", xyz=(lo, 0.0, 0.0))
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"
