"""What the MuJoCo model is made of: the stairs as blocks, the feet from their collision geometry,
bodies placed and weighed as the planning model has them."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from stairs.exceptions import RequestError
from stairs.planning.contact_forces import FRICTION
from stairs.planning.stairs import LANDING_MARGIN, Stairs
from stairs.robot.robot import Robot
from stairs.simulation.foot_contacts import CONTACT_TOLERANCE

__all__ = ["CONTACT_TIME", "add_feet", "add_stairs", "joint_kind", "set_inertia", "set_placement", "world_axes"]

CONTACT_TIME = 0.003
"""[s] the contacts' stiffness as MuJoCo's time constant (6 steps; its default, 0.02 s, lets a
5 cm toe sink and tilt until the robot tips over it)."""

_STAIR_WIDTH = 2.0  # [m] in y
_FLOOR_LENGTH = 2.0  # [m] past the last nosing
_DEPTH = 0.5  # [m] the stair blocks reach below the floor
_SOLE_BAND = 0.03  # [m] a hull's vertices this close above its lowest are its contacts
_SLAB = 0.01  # [m] thickness of a box foot
_THIN = 1e-4  # [m] a capsule thinner than this is a line; the half-thickness of its slab
_LINE_WIDTH = 0.1  # [m] a line foot's slab across the sagittal plane
_VERTEX = 0.0005  # [m] radius of the sphere on each of them (its bottom on the vertex)
_FEET, _GROUND = 2, 1  # contact bits: feet touch the stairs only


def world_axes(model: pin.Model, q: np.ndarray) -> dict[int, np.ndarray]:
    """Each joint's rotation's transpose at ``q``: the world's axes as columns in its frame."""
    data = model.createData()
    pin.forwardKinematics(model, data, q)
    return {j: np.asarray(data.oMi[j].rotation.T) for j in range(model.njoints)}


def set_placement(body: Any, placement: pin.SE3) -> None:
    body.pos = placement.translation
    quaternion = pin.Quaternion(placement.rotation)
    body.quat = [quaternion.w, quaternion.x, quaternion.y, quaternion.z]


def set_inertia(body: Any, inertia: pin.Inertia, placement: pin.SE3) -> None:
    """The body's inertia, given in a frame ``placement`` relative to the body's."""
    mass = max(float(inertia.mass), 1e-6)
    body.mass = mass
    body.explicitinertial = True
    body.ipos = placement.act(inertia.lever)
    tensor = placement.rotation @ inertia.inertia @ placement.rotation.T
    tensor = tensor + np.eye(3) * 1e-8  # MuJoCo refuses a point mass on a moving body
    body.fullinertia = [tensor[0, 0], tensor[1, 1], tensor[2, 2], tensor[0, 1], tensor[0, 2], tensor[1, 2]]


def joint_kind(joint: Any) -> dict[str, Any]:
    import mujoco

    kind = joint.shortname()
    axes = {"X": (1, 0, 0), "Y": (0, 1, 0), "Z": (0, 0, 1)}
    if kind.startswith("JointModelR") and kind[-1] in axes:
        return {"type": mujoco.mjtJoint.mjJNT_HINGE, "axis": axes[kind[-1]]}
    if kind == "JointModelRevoluteUnaligned":
        return {"type": mujoco.mjtJoint.mjJNT_HINGE, "axis": np.asarray(joint.extract().axis)}
    if kind.startswith("JointModelP") and kind[-1] in axes:
        return {"type": mujoco.mjtJoint.mjJNT_SLIDE, "axis": axes[kind[-1]]}
    raise RequestError("robot", f"joint type {kind} cannot be simulated")


def add_stairs(spec: Any, stairs: Stairs) -> None:
    """One solid block per tread, the landing and the floor, as wide as ``_STAIR_WIDTH``."""
    import mujoco

    edges = [-LANDING_MARGIN - 1.0] + [stairs.nosing(k) for k in range(stairs.steps)]
    edges.append(edges[-1] + _FLOOR_LENGTH)
    bottom = -stairs.steps * stairs.rise - _DEPTH
    for k in range(stairs.steps + 1):
        top = -k * stairs.rise
        spec.worldbody.add_geom(
            name=f"tread{k}", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[(edges[k + 1] - edges[k]) / 2, _STAIR_WIDTH / 2, (top - bottom) / 2],
            pos=[(edges[k + 1] + edges[k]) / 2, 0.0, (top + bottom) / 2],
            contype=_GROUND, conaffinity=_FEET, friction=[FRICTION, 0.005, 0.0001],
            solref=[CONTACT_TIME, 1.0], rgba=[0.6, 0.6, 0.65, 1.0],
        )  # fmt: skip


def add_feet(
    spec: Any, robot: Robot, bodies: dict[int, Any], axes: dict[int, np.ndarray], box_feet: bool
) -> tuple[list[str], list[str]]:
    """The feet's collision geometry on their bodies (``axes``: each joint's frame's view of the
    world's x, y, z, as columns, with the feet flat); the bodies' names."""
    import coal
    import mujoco

    objects, _ = robot.foot_objects()
    feet: tuple[list[str], list[str]] = ([], [])
    common = {"contype": _FEET, "conaffinity": _GROUND, "friction": [FRICTION, 0.005, 0.0001],
              "solref": [CONTACT_TIME, 1.0], "rgba": [0.8, 0.4, 0.2, 1.0], "mass": 0.0}  # fmt: skip
    for k, (leg, obj) in enumerate(objects):
        body = bodies[obj.parentJoint]
        shape = obj.geometry
        placement = {"pos": obj.placement.translation}
        quaternion = pin.Quaternion(obj.placement.rotation)
        placement["quat"] = [quaternion.w, quaternion.x, quaternion.y, quaternion.z]
        if isinstance(shape, coal.ConvexBase):
            world = axes[obj.parentJoint]  # (3, 3): world x, y, z in the joint's frame
            points = np.asarray(shape.points(), dtype=float) * np.asarray(obj.meshScale)
            points = points @ obj.placement.rotation.T + obj.placement.translation
            along = points @ world  # (forward, lateral, up) of each vertex with the foot flat
            if box_feet:
                # The sole as the planner draws it: the hull's extent, a slab under it.
                lo, hi = along.min(axis=0), along.max(axis=0)
                centre = world @ np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2] + _SLAB / 2])
                box = pin.Quaternion(world)
                body.add_geom(name=f"foot{k}", type=mujoco.mjtGeom.mjGEOM_BOX, pos=centre,
                              quat=[box.w, box.x, box.y, box.z],
                              size=[(hi[0] - lo[0]) / 2, (hi[1] - lo[1]) / 2, _SLAB / 2], **common)  # fmt: skip
            else:
                # A hull meets a box at one or two points in MuJoCo (a flat sole would rock on
                # them): its lower vertices become small spheres, each its own contact. The
                # mesh's sole is flat to a millimetre, not exactly: on stiff contacts it would
                # rest on its lowest one or two, so those within CONTACT_TOLERANCE of the bottom
                # (what the 3-D check counts as touching) are put on its plane.
                bottom = along[:, 2].min()
                low = np.flatnonzero(along[:, 2] <= bottom + _SOLE_BAND)
                for i in low:
                    height = along[i, 2] if along[i, 2] > bottom + CONTACT_TOLERANCE else bottom
                    centre = points[i] + world[:, 2] * (height - along[i, 2] + _VERTEX)
                    body.add_geom(name=f"foot{k}_{i}", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[_VERTEX, 0, 0],
                                  pos=centre, **common)  # fmt: skip
            if body.name not in feet[leg - 1]:
                feet[leg - 1].append(body.name)
            continue
        if isinstance(shape, coal.Sphere):
            geom = {"type": mujoco.mjtGeom.mjGEOM_SPHERE, "size": [shape.radius, 0, 0]}
        elif isinstance(shape, coal.Capsule) and shape.radius < _THIN:
            # A line (the paper robot's foot and toe): a slab _LINE_WIDTH wide across the
            # sagittal plane meets a tread along a face rather than at two chattering points.
            # Its bottom is on the line (centre _THIN above it): centred, it would start inside
            # the tread and kick the robot up.
            across = int(np.argmax(np.abs(obj.placement.rotation.T @ axes[obj.parentJoint][:, 1])))  # along world y
            size = [_THIN, _THIN, shape.halfLength]
            size[across] = _LINE_WIDTH / 2
            geom = {"type": mujoco.mjtGeom.mjGEOM_BOX, "size": size}
            placement["pos"] = obj.placement.translation + axes[obj.parentJoint][:, 2] * _THIN
        elif isinstance(shape, coal.Capsule):
            geom = {"type": mujoco.mjtGeom.mjGEOM_CAPSULE, "size": [shape.radius, shape.halfLength, 0]}
        elif isinstance(shape, coal.Cylinder):
            geom = {"type": mujoco.mjtGeom.mjGEOM_CYLINDER, "size": [shape.radius, shape.halfLength, 0]}
        elif isinstance(shape, coal.Box):
            geom = {"type": mujoco.mjtGeom.mjGEOM_BOX, "size": list(shape.halfSide)}
        else:
            raise RequestError("robot", f"foot geometry of type {type(shape).__name__} cannot be simulated")
        body.add_geom(name=f"foot{k}", **geom, **placement, **common)
        if body.name not in feet[leg - 1]:
            feet[leg - 1].append(body.name)
    return feet
