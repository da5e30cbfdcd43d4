"""The paper's planar biped as a Pinocchio model built from its URDF, with forward kinematics of the named points."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from stairs.robot.parameters import BipedParameters
from stairs.robot.urdf import to_urdf

__all__ = ["JOINT_NAMES", "POINTS", "BipedModel"]

# Named points of the paper's Fig. 1, in the order the result lists them.
POINTS = ("H", "U", "K1", "A1", "S1", "T1", "K2", "A2", "S2", "T2")

JOINT_NAMES = ("base_x", "H", "torso", "hip1", "K1", "A1", "S1", "hip2", "K2", "A2", "S2")
"""The planar model's joints, in the order of :meth:`BipedModel.configuration`'s columns:
hip x, hip z (prismatic), torso pitch, then per leg hip, knee, ankle, sole (revolute)."""


@dataclass(frozen=True)
class BipedModel:
    """Pinocchio model of the 9-link planar toe-foot biped.

    The sagittal plane is x (forward, down the stairs) and z (up); every revolute joint turns
    about +y, so a link along its local +x axis at absolute angle ``phi`` points along
    ``(cos phi, -sin phi)``: exactly the paper's convention of eq. 1-2 and 26-27.

    Attributes:
        parameters: the link lengths and masses used.
        model: the Pinocchio model (11 configuration variables, see :meth:`configuration`).
    """

    parameters: BipedParameters
    model: pin.Model = field(repr=False)
    frame_ids: tuple[int, ...] = field(repr=False)
    columns: tuple[int, ...] = field(repr=False)
    """Per name of :data:`JOINT_NAMES`, its index in the model's configuration vector."""

    @classmethod
    def build(cls, parameters: BipedParameters | None = None) -> BipedModel:
        """Build the model from the robot's URDF (:func:`~stairs.robot.urdf.to_urdf`) for a
        parameter set (Table I when ``parameters`` is None): one description of the robot."""
        p = parameters or BipedParameters()
        model = pin.buildModelFromXML(to_urdf(p))
        frame_ids = tuple(model.getFrameId(name) for name in POINTS)
        columns = tuple(model.joints[model.getJointId(name)].idx_q for name in JOINT_NAMES)
        _check_planar(model)
        return cls(parameters=p, model=model, frame_ids=frame_ids, columns=columns)

    def configuration(self, hip: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """Pinocchio configurations from hip positions and the paper's joint angles.

        Args:
            hip: (n, 2) hip positions [x, z] in [m].
            joints: (n, 9) angles theta1..theta9 in [rad]: theta1..theta4 as in eq. 26-27,
                theta5 the torso (pi/2 upright), theta6..theta9 absolute foot link angles as
                in eq. 1-2.

        Returns:
            (n, 11) configurations of :attr:`model`; column ``columns[k]`` holds joint
            ``JOINT_NAMES[k]`` ([x, z, torso, hip1, knee1, ankle1, sole1, hip2, ...]).
        """
        th = np.asarray(joints, dtype=float)
        q = np.empty((th.shape[0], len(JOINT_NAMES)))
        q[:, 0:2] = hip
        q[:, 2] = 0.5 * math.pi - th[:, 4]
        q[:, 3] = th[:, 0]
        q[:, 4] = th[:, 1]
        q[:, 5] = th[:, 5] - th[:, 0] - th[:, 1]
        q[:, 6] = th[:, 6] - th[:, 5]
        q[:, 7] = th[:, 2]
        q[:, 8] = th[:, 3]
        q[:, 9] = th[:, 7] - th[:, 2] - th[:, 3]
        q[:, 10] = th[:, 8] - th[:, 7]
        out = np.empty_like(q)
        out[:, list(self.columns)] = q
        return out

    def points(self, q: np.ndarray) -> np.ndarray:
        """Forward kinematics of the named points (:data:`POINTS`) for every configuration.

        All samples at once, in numpy, from the model's own joint and frame placements: the
        planar model's joints are prismatic along x or z or revolute about y with unrotated
        placements, so each body's pose is an angle and an (x, z) position composed down the
        tree (``R_y(a)`` maps (x, z) to (x cos a + z sin a, -x sin a + z cos a)). Tested against
        ``pin.framesForwardKinematics`` to 1e-12 m.

        Args:
            q: (n, 11) configurations from :meth:`configuration`.

        Returns:
            (n, 10, 2) positions [x, z] in [m], one row per point of :data:`POINTS`.
        """
        q = np.asarray(q, dtype=float)
        model = self.model
        n = q.shape[0]
        angle = np.zeros((model.njoints, n))
        pos = np.zeros((model.njoints, n, 2))
        for j in range(1, model.njoints):
            parent, kind = model.parents[j], model.joints[j].shortname()
            offset = np.array(model.jointPlacements[j].translation)[[0, 2]]
            local = np.broadcast_to(offset, (n, 2)).copy()
            qj = q[:, model.joints[j].idx_q]
            if kind == "JointModelPX":
                local[:, 0] += qj
            elif kind == "JointModelPZ":
                local[:, 1] += qj
            pos[j] = pos[parent] + _turn(local, angle[parent])
            angle[j] = angle[parent] + (qj if kind == "JointModelRY" else 0.0)
        out = np.empty((n, len(self.frame_ids), 2))
        for k, fid in enumerate(self.frame_ids):
            frame = model.frames[fid]
            j = frame.parentJoint
            local = np.broadcast_to(np.array(frame.placement.translation)[[0, 2]], (n, 2))
            out[:, k] = pos[j] + _turn(local, angle[j])
        return out


def _turn(xz: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """(n, 2) vectors in the x-z plane turned by ``R_y(angle)`` (n,)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([xz[:, 0] * c + xz[:, 1] * s, -xz[:, 0] * s + xz[:, 1] * c], axis=1)


def _check_planar(model: pin.Model) -> None:
    """The model :meth:`BipedModel.points` can compose: PX, PZ and RY joints, unrotated
    joint and frame placements, translations in the x-z plane."""
    for j in range(1, model.njoints):
        kind = model.joints[j].shortname()
        placement = model.jointPlacements[j]
        if kind not in ("JointModelPX", "JointModelPZ", "JointModelRY") or not np.allclose(
            placement.rotation, np.eye(3)
        ):
            raise ValueError(f"joint {model.names[j]!r} ({kind}) is not a planar x-z joint with an unrotated placement")
        if abs(placement.translation[1]) > 0.0:
            raise ValueError(f"joint {model.names[j]!r} is placed off the sagittal plane")
    for f in model.frames:
        if not np.allclose(f.placement.rotation, np.eye(3)) or abs(f.placement.translation[1]) > 0.0:
            raise ValueError(f"frame {f.name!r} is rotated or placed off the sagittal plane")
