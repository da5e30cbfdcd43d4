"""One leg of a real biped as a kinematic chain, for forward kinematics of many samples at once."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from stairs.exceptions import InvalidRobotModel

__all__ = ["LegChain"]


@dataclass(frozen=True)
class LegChain:
    """The placements and axes from a model's root joint to one sole frame.

    Every joint between the root and the sole that is not one of the leg's is held at the
    model's neutral configuration (folded into the fixed placements).

    Attributes:
        placements: (k + 1, 4, 4) fixed transforms: before each leg joint (from the root
            joint's frame or the previous leg joint's), and from the last to the sole frame.
        axes: (k, 3) each leg joint's unit rotation axis in its own frame.
        q_index: (k,) each leg joint's index in the model's configuration.
        v_index: (k,) each leg joint's index in the model's velocity.
    """

    placements: np.ndarray
    axes: np.ndarray
    q_index: np.ndarray
    v_index: np.ndarray

    @classmethod
    def build(cls, model: pin.Model, sole_frame: int, q_index: np.ndarray) -> LegChain:
        """The chain of ``model`` from joint 1 (the free flyer) to frame ``sole_frame``;
        ``q_index`` are the leg's revolute joints' configuration indices."""
        leg = {int(i) for i in q_index}
        path = []
        joint = model.frames[sole_frame].parentJoint
        while joint > 1:
            path.append(joint)
            joint = model.parents[joint]
        if joint != 1:
            raise InvalidRobotModel("legs", f"the sole frame {model.frames[sole_frame].name} is not below the root")
        neutral = pin.neutral(model)
        placements, axes, qs, vs = [], [], [], []
        pending = np.eye(4)
        for j in reversed(path):
            jmodel = model.joints[j]
            before = pending @ model.jointPlacements[j].homogeneous
            jdata = jmodel.createData()
            jmodel.calc(jdata, neutral)
            if jmodel.idx_q in leg:
                motion = np.asarray(jdata.S).ravel()
                if jmodel.nq != 1 or np.linalg.norm(motion[:3]) > 1e-12 or abs(np.linalg.norm(motion[3:]) - 1) > 1e-12:
                    raise InvalidRobotModel("legs", f"joint {model.names[j]} is not a revolute joint")
                placements.append(before)
                axes.append(motion[3:])
                qs.append(jmodel.idx_q)
                vs.append(jmodel.idx_v)
                pending = np.eye(4)
            else:  # a joint the legs do not drive: held where the neutral pose puts it
                pending = before @ jdata.M.homogeneous
        if sorted(qs) != sorted(leg):
            raise InvalidRobotModel("legs", "the leg's joints are not all on the path from the root to its sole")
        placements.append(pending @ model.frames[sole_frame].placement.homogeneous)
        return cls(np.array(placements), np.array(axes), np.array(qs), np.array(vs))

    def forward(self, root: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Sole poses and the world axes and origins of the joints for root poses ``root``
        (n, 4, 4) and leg joints ``q`` (n, k) [rad].

        Rotations are kept as stacks of columns (3, n, 3), so that every product with a fixed
        placement is one small matrix product over all samples (numpy's stacked 3x3 products
        are ten times slower), and a joint's rotation is Rodrigues' formula in that form.

        Returns:
            (sole rotation (n, 3, 3), sole position (n, 3) [m], axes (n, k, 3), origins (n, k, 3) [m]).
        """
        n, k = q.shape
        cols = np.ascontiguousarray(np.moveaxis(root[:, :3, :3], 2, 0))  # cols[i]: column i, (n, 3)
        pos = root[:, :3, 3].copy()
        axes = np.empty((n, k, 3))
        origins = np.empty((n, k, 3))
        for j in range(k):
            pos += np.tensordot(self.placements[j, :3, 3], cols, axes=1)
            cols = _turn(cols, self.placements[j, :3, :3])
            origins[:, j] = pos
            axes[:, j] = np.tensordot(self.axes[j], cols, axes=1)
            cols = _rotate(cols, self.axes[j], q[:, j])
        last = self.placements[-1]
        pos = pos + np.tensordot(last[:3, 3], cols, axes=1)
        return np.moveaxis(_turn(cols, last[:3, :3]), 0, 2), pos, axes, origins


def _turn(cols: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """Columns of R M for a fixed rotation M (most placements are not turned: nothing to do)."""
    if np.array_equal(rotation, np.eye(3)):
        return cols
    return np.tensordot(rotation.T, cols, axes=1)


def _rotate(cols: np.ndarray, axis: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Columns of R Rot(axis, angle) for angles (n,) [rad]. About a coordinate axis e_i (the
    usual RX, RY, RZ joints) only the two other columns turn; any other axis by Rodrigues."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    aligned = np.flatnonzero(np.abs(axis) == 1.0)
    if aligned.size == 1:
        i = int(aligned[0])
        j, k = (i + 1) % 3, (i + 2) % 3
        s = s * axis[i]  # about -e_i: the opposite turn
        out = np.empty_like(cols)
        out[i] = cols[i]
        out[j] = c * cols[j] + s * cols[k]
        out[k] = c * cols[k] - s * cols[j]
        return out
    skew = pin.skew(axis)
    once = np.tensordot(skew.T, cols, axes=1)  # columns of R K
    twice = np.tensordot((skew @ skew).T, cols, axes=1)
    return cols + s[None] * once + (1.0 - c)[None] * twice
