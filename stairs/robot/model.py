"""The paper's planar biped as a Pinocchio model, with forward kinematics of the named points."""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from stairs.robot.parameters import BipedParameters

__all__ = ["POINTS", "BipedModel"]

# Named points of the paper's Fig. 1, in the order the result lists them.
POINTS = ("H", "U", "K1", "A1", "S1", "T1", "K2", "A2", "S2", "T2")

# Configuration layout: hip x, hip z, torso pitch, then per leg hip, knee, ankle, sole.
NQ = 11


def _rod_inertia(mass: float, length: float, axis: int) -> pin.Inertia:
    """A thin rod of ``mass`` [kg] and ``length`` [m] along local ``axis`` (0 = x, 2 = z)."""
    com = np.zeros(3)
    com[axis] = 0.5 * length
    i_perp = mass * length**2 / 12.0
    inertia = np.diag([i_perp, i_perp, i_perp])
    inertia[axis, axis] = 1e-9 * mass  # a rod has no inertia about its own axis
    return pin.Inertia(mass, com, inertia)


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

    @classmethod
    def build(cls, parameters: BipedParameters | None = None) -> BipedModel:
        """Build the model from a parameter set (Table I when ``parameters`` is None)."""
        p = parameters or BipedParameters()
        model = pin.Model()
        model.name = "paper_toe_foot"
        eye = pin.SE3.Identity()

        def joint(parent: int, kind: pin.JointModel, offset: tuple[float, float, float], name: str) -> int:
            placement = pin.SE3(np.eye(3), np.array(offset))
            jid = model.addJoint(parent, kind, placement, name)
            if name in POINTS:  # fewer frames make the per-sample read-out cheaper
                model.addJointFrame(jid)
            return jid

        base_x = joint(0, pin.JointModelPX(), (0, 0, 0), "base_x")
        hip = joint(base_x, pin.JointModelPZ(), (0, 0, 0), "H")
        torso = joint(hip, pin.JointModelRY(), (0, 0, 0), "torso")
        model.appendBodyToJoint(torso, _rod_inertia(p.m5, p.l5, 2), eye)
        model.addFrame(pin.Frame("U", torso, pin.SE3(np.eye(3), np.array([0.0, 0.0, p.l5])), pin.FrameType.OP_FRAME))
        for leg, (lt, ls, la, lo, mt, ms, ma, mo) in {
            1: (p.l1, p.l2, p.l6, p.l7, p.m1, p.m2, p.m6, p.m7),
            2: (p.l3, p.l4, p.l8, p.l9, p.m3, p.m4, p.m8, p.m9),
        }.items():
            j_hip = joint(hip, pin.JointModelRY(), (0, 0, 0), f"hip{leg}")
            model.appendBodyToJoint(j_hip, _rod_inertia(mt, lt, 0), eye)
            j_knee = joint(j_hip, pin.JointModelRY(), (lt, 0, 0), f"K{leg}")
            model.appendBodyToJoint(j_knee, _rod_inertia(ms, ls, 0), eye)
            j_ankle = joint(j_knee, pin.JointModelRY(), (ls, 0, 0), f"A{leg}")
            model.appendBodyToJoint(j_ankle, _rod_inertia(ma, la, 0), eye)
            j_sole = joint(j_ankle, pin.JointModelRY(), (la, 0, 0), f"S{leg}")
            model.appendBodyToJoint(j_sole, _rod_inertia(mo, lo, 0), eye)
            model.addFrame(
                pin.Frame(f"T{leg}", j_sole, pin.SE3(np.eye(3), np.array([lo, 0.0, 0.0])), pin.FrameType.OP_FRAME)
            )
        frame_ids = tuple(model.getFrameId(name) for name in POINTS)
        return cls(parameters=p, model=model, frame_ids=frame_ids)

    @staticmethod
    def configuration(hip: np.ndarray, joints: np.ndarray) -> np.ndarray:
        """Pinocchio configurations from hip positions and the paper's joint angles.

        Args:
            hip: (n, 2) hip positions [x, z] in [m].
            joints: (n, 9) angles theta1..theta9 in [rad]: theta1..theta4 as in eq. 26-27,
                theta5 the torso (pi/2 upright), theta6..theta9 absolute foot link angles as
                in eq. 1-2.

        Returns:
            (n, 11) configurations [x, z, torso, hip1, knee1, ankle1, sole1, hip2, ...].
        """
        th = np.asarray(joints, dtype=float)
        q = np.empty((th.shape[0], NQ))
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
        return q

    def points(self, q: np.ndarray) -> np.ndarray:
        """Forward kinematics of the named points (:data:`POINTS`) for every configuration.

        Args:
            q: (n, 11) configurations from :meth:`configuration`.

        Returns:
            (n, 10, 2) positions [x, z] in [m], one row per point of :data:`POINTS`.
        """
        data = self.model.createData()
        ids = self.frame_ids
        out = np.empty((q.shape[0], len(ids), 3))
        fk = pin.framesForwardKinematics
        frames = data.oMf
        model = self.model
        # The per-sample read-out dominates: one tolist() and C-level getters are several
        # times cheaper than indexing oMf frame by frame from Python.
        pick = operator.itemgetter(*ids)
        translation = operator.attrgetter("translation")
        for i, qi in enumerate(np.ascontiguousarray(q, dtype=float)):
            fk(model, data, qi)
            out[i] = list(map(translation, pick(frames.tolist())))
        return out[:, :, (0, 2)]
