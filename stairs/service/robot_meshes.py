"""A real robot in a Rerun recording: its visual meshes from example-robot-data, moved by the plan.

Pinocchio resolves each mesh of the robot's visual model to a file of the package
(``package://`` URIs included), so the recording does not depend on how a viewer resolves
URDF packages. Each visual object is one entity ``<root>/<object>`` whose transform follows
the object's world placement on the ``t`` timeline (one ``send_columns`` per object); its
mesh is logged once, static, on ``<root>/<object>/mesh`` with the mesh scale.
"""

from __future__ import annotations

import os

import numpy as np
import pinocchio as pin
import rerun as rr

from stairs.robot.robot import Robot

__all__ = ["MESH_TYPES", "log_robot_meshes"]

MESH_TYPES = {".stl": rr.MediaType.STL, ".obj": rr.MediaType.OBJ, ".glb": rr.MediaType.GLB, ".gltf": rr.MediaType.GLTF}
"""Mesh files Rerun's Asset3D opens, by extension; other objects (Romeo's Collada files,
primitive shapes) are left out of the recording and counted in the returned list."""

_COLOR = (170, 175, 185, 255)


def log_robot_meshes(rec: rr.RecordingStream, root: str, robot: Robot, q: np.ndarray, times: np.ndarray) -> list[str]:
    """Log ``robot``'s meshes under ``root`` at configurations ``q`` (n, nq) and ``times`` [s].

    Returns:
        The names of the visual objects that could not be logged (no mesh file Rerun opens).
    """
    model, visual = robot.full_model, robot.visual
    data, vdata = model.createData(), visual.createData()
    n = q.shape[0]
    count = len(visual.geometryObjects)
    translation = np.empty((count, n, 3))
    rotation = np.empty((count, n, 3, 3))
    for i in range(n):
        pin.updateGeometryPlacements(model, data, visual, vdata, q[i])
        for k in range(count):
            placement = vdata.oMg[k]
            translation[k, i] = placement.translation
            rotation[k, i] = placement.rotation
    skipped = []
    index = [rr.TimeColumn("t", duration=times)]
    for k, obj in enumerate(visual.geometryObjects):
        kind = MESH_TYPES.get(os.path.splitext(obj.meshPath)[1].lower()) if obj.meshPath else None
        if kind is None or not os.path.isfile(obj.meshPath):
            skipped.append(obj.name)
            continue
        entity = f"{root}/{obj.name}"
        rr.send_columns(
            entity,
            indexes=index,
            columns=rr.Transform3D.columns(translation=translation[k], mat3x3=rotation[k]),
            recording=rec,
        )
        rec.log(f"{entity}/mesh", rr.Transform3D(scale=np.asarray(obj.meshScale, dtype=float)), static=True)
        rec.log(f"{entity}/mesh", rr.Asset3D(path=obj.meshPath, media_type=kind, albedo_factor=_COLOR), static=True)
    return skipped
