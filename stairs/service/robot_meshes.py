"""A real robot in a Rerun recording: its visual meshes from example-robot-data, each stored
once and drawn once per strategy.

Pinocchio resolves each mesh of the robot's visual model to a file of the package
(``package://`` URIs included), so the recording does not depend on how a viewer resolves
URDF packages. Each visual object is one entity ``<root>/<object>``: its mesh, static, and
one instance pose per strategy on the ``t`` timeline (its world placement from Pinocchio,
moved into the strategy's lane, with the mesh's scale), so three strategies cost one copy of
each mesh file rather than three.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
import pinocchio as pin
import rerun as rr

from stairs.robot.robot import Robot

__all__ = ["MESH_TYPES", "log_robot_meshes"]

MESH_TYPES = {".stl": rr.MediaType.STL, ".obj": rr.MediaType.OBJ, ".glb": rr.MediaType.GLB, ".gltf": rr.MediaType.GLTF}
"""Mesh files Rerun's Asset3D opens, by extension; other objects (Romeo's Collada files,
primitive shapes) are left out of the recording and counted in the returned list."""

_COLOR = (170, 175, 185, 255)


def _placements(robot: Robot, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every visual object's world translation (objects, n, 3) [m] and rotation (objects, n, 3, 3)
    at the configurations ``q`` (n, nq)."""
    model, visual = robot.full_model, robot.visual
    data, vdata = model.createData(), visual.createData()
    count = len(visual.geometryObjects)
    translation = np.empty((count, q.shape[0], 3))
    rotation = np.empty((count, q.shape[0], 3, 3))
    for i, qi in enumerate(q):
        pin.updateGeometryPlacements(model, data, visual, vdata, qi)
        for k in range(count):
            translation[k, i] = vdata.oMg[k].translation
            rotation[k, i] = vdata.oMg[k].rotation
    return translation, rotation


def _quaternions(rotation: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotations as (..., 4) quaternions (x, y, z, w)."""
    flat = rotation.reshape(-1, 3, 3)
    out = np.array([pin.Quaternion(r).coeffs() for r in flat])
    return out.reshape(*rotation.shape[:-2], 4)


def log_robot_meshes(
    rec: rr.RecordingStream,
    root: str,
    robot: Robot,
    configurations: Sequence[np.ndarray],
    offsets: Sequence[np.ndarray],
    times: np.ndarray,
) -> list[str]:
    """Log ``robot``'s meshes under ``root``, one instance per configuration series.

    Args:
        configurations: per strategy, the configurations (n, nq) at ``times`` (n,) [s].
        offsets: per strategy, the translation (3,) [m] of its lane in the scene.

    Returns:
        The names of the visual objects that could not be logged (no mesh file Rerun opens).
    """
    placed = [_placements(robot, q) for q in configurations]
    lanes = len(placed)
    index = [rr.TimeColumn("t", duration=times)]
    skipped = []
    for k, obj in enumerate(robot.visual.geometryObjects):
        kind = MESH_TYPES.get(os.path.splitext(obj.meshPath)[1].lower()) if obj.meshPath else None
        if kind is None or not os.path.isfile(obj.meshPath):
            skipped.append(obj.name)
            continue
        entity = f"{root}/{obj.name}"
        rec.log(entity, rr.Asset3D(path=obj.meshPath, media_type=kind, albedo_factor=_COLOR), static=True)
        # (frames, lanes, ...): each frame's row holds one pose per strategy.
        translations = np.stack([t[k] + offset for (t, _), offset in zip(placed, offsets, strict=True)], axis=1)
        quaternions = np.stack([_quaternions(r[k]) for _, r in placed], axis=1)
        scales = np.broadcast_to(np.asarray(obj.meshScale, dtype=float), translations.shape)
        rr.send_columns(
            entity,
            indexes=index,
            columns=rr.InstancePoses3D.columns(
                translations=translations.reshape(-1, 3),
                quaternions=quaternions.reshape(-1, 4),
                scales=scales.reshape(-1, 3),
            ).partition([lanes] * times.size),
            recording=rec,
        )
    return skipped
