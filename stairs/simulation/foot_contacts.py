"""Where a foot can touch the stairs: the vertices of its collision geometry, in its joint's frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from stairs.robot.robot import Robot
from stairs.simulation.support_polygon import hull_corners

__all__ = ["CONTACT_TOLERANCE", "MAX_POINTS", "FootContacts"]

CONTACT_TOLERANCE = 0.001
"""[m] a vertex this close above the foot's lowest one touches the tread with it: a flat sole's
whole bottom face, a foot on its toe the toe's edge."""

MAX_POINTS = 8
"""Most contact points of one foot: the forces' QP grows with them."""

_CIRCLE = 8  # points on each rim of a round shape (sphere, capsule, cylinder)


@dataclass(frozen=True)
class FootContacts:
    """Each foot's candidate contact points.

    Attributes:
        parts: per leg, (joint, (k, 3) points [m] in that joint's frame) of each body of the
            foot's collision geometry (one for a rigid foot; the paper robot's foot and toe):
            a mesh's convex hull vertices, a box's corners, rims of round shapes.
    """

    parts: tuple[tuple[tuple[int, np.ndarray], ...], tuple[tuple[int, np.ndarray], ...]]

    @classmethod
    def of(cls, robot: Robot) -> FootContacts:
        """From the robot's foot geometry (:meth:`Robot.foot_objects`, meshes as their hulls)."""
        objects, _ = robot.foot_objects()
        legs: list[tuple[tuple[int, np.ndarray], ...]] = []
        for leg in (1, 2):
            by_joint: dict[int, list[np.ndarray]] = {}
            for k, obj in objects:
                if k == leg:
                    local = _shape_points(obj.geometry) * np.asarray(obj.meshScale)
                    by_joint.setdefault(obj.parentJoint, []).append(
                        local @ obj.placement.rotation.T + obj.placement.translation
                    )
            if not by_joint:
                raise ValueError(f"leg {leg} has no foot geometry")
            legs.append(tuple((j, np.concatenate(p)) for j, p in by_joint.items()))
        return cls((legs[0], legs[1]))

    def world(self, data: pin.Data, leg: int) -> tuple[np.ndarray, np.ndarray]:
        """(k, 3) world positions [m] of leg ``leg``'s (0 or 1) points after forward kinematics,
        and (k,) the joint each hangs on."""
        out, owners = [], []
        for joint, points in self.parts[leg]:
            placement = data.oMi[joint]
            out.append(points @ placement.rotation.T + placement.translation)
            owners.append(np.full(points.shape[0], joint))
        return np.concatenate(out), np.concatenate(owners)

    def touching(self, data: pin.Data, leg: int) -> tuple[np.ndarray, np.ndarray]:
        """The points within :data:`CONTACT_TOLERANCE` of the foot's lowest one, as at most
        :data:`MAX_POINTS` corners of their convex hull (a polygon inside the true one): (m, 3)
        positions [m] and (m,) their joints."""
        points, owners = self.world(data, leg)
        low = np.flatnonzero(points[:, 2] <= points[:, 2].min() + CONTACT_TOLERANCE)
        keep = low[hull_corners(points[low, :2], MAX_POINTS)]
        return points[keep], owners[keep]


def _shape_points(shape: object) -> np.ndarray:
    """(k, 3) points of a coal shape in its own frame."""
    import coal

    if isinstance(shape, coal.ConvexBase):
        return np.asarray(shape.points(), dtype=float)
    if isinstance(shape, coal.BVHModelBase):
        return np.array([shape.vertices(i) for i in range(shape.num_vertices)])
    if isinstance(shape, coal.Box):
        h = np.asarray(shape.halfSide)
        return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    if isinstance(shape, coal.Sphere):
        r = shape.radius
        return np.array([[0.0, 0.0, -r], [0.0, 0.0, r], [r, 0, 0], [-r, 0, 0], [0, r, 0], [0, -r, 0]])
    if isinstance(shape, coal.Capsule | coal.Cylinder):
        angles = np.linspace(0.0, 2.0 * np.pi, _CIRCLE, endpoint=False)
        rim = np.stack([np.cos(angles), np.sin(angles), np.zeros_like(angles)], axis=1) * shape.radius
        # A capsule's lowest points, on a tread it lies along, are on its side: the rims' lines.
        return np.concatenate([rim + [0.0, 0.0, z] for z in (-shape.halfLength, shape.halfLength)])
    raise ValueError(f"foot geometry of type {type(shape).__name__} is not supported")
