"""Foot-to-stairs distances with coal, through a Pinocchio GeometryModel of feet and stairs."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import coal
import numpy as np
import pinocchio as pin

from stairs.planning.stairs import Stairs
from stairs.robot.paper_robot import FOOT_RADIUS
from stairs.robot.robot import Robot

__all__ = ["FOOT_RADIUS", "SLAB", "FootDistance", "StairsCollision"]

SLAB = 1e-6
"""Thickness of each tread and riser slab, in [m]: the slab's outer face is the stair surface.
Thin, so that a riser's slab does not reach back under its tread (the toe leaves a tread 1 cm
behind its nosing)."""


_WIDTH = 2.0  # [m] across the stairs: wider than any foot, so the y extent never matters


@dataclass(frozen=True)
class FootDistance:
    """Least distance of one foot from the stairs over a plan.

    Attributes:
        distance: (n,) per-sample distance in [m] from the stair surfaces that count, >= 0
            (inf where not checked).
        minimum: the least of them, in [m]. index: its sample.
        depth: (n,) penetration into the solid steps, in [m] (0: outside): coal's depth,
            the least translation that separates the foot from one step box, which can be
            less than the depth of the foot's lowest point (the planar check reports that).
    """

    distance: np.ndarray
    minimum: float
    index: int
    depth: np.ndarray

    @classmethod
    def from_clearance(cls, clearance: np.ndarray, check: np.ndarray) -> FootDistance:
        """The same figures from one leg's signed planar clearance (n,) [m] at the samples
        ``check`` (n,): for feet that are segments, what coal would measure (tested to 2 SLAB)."""
        distance = np.where(check, np.maximum(clearance, 0.0), np.inf)
        index = int(np.argmin(distance))
        return cls(distance, float(distance[index]), index, np.where(check, np.maximum(-clearance, 0.0), 0.0))


class StairsCollision:
    """The stairs as one coal box per outline segment (tread or riser), and the feet.

    The stair outline of :meth:`Stairs.profile` becomes slabs of thickness SLAB behind each
    segment, fixed to the universe of a ``pinocchio.GeometryModel``; the feet are geometry
    objects on the model's joints (:meth:`for_robot`: for the paper's robot a capsule of radius
    FOOT_RADIUS per link A-S and S-T, for a real robot its own foot collision geometry, or its
    foot meshes where it has none). Distances come from
    ``pinocchio.computeDistances`` (coal's GJK/EPA), one pair per foot object and segment.
    A segment can be left out per sample (the treads a swinging foot leaves and lands on),
    as the planar check does. Thin slabs measure distance, not depth, so the solid stairs are
    also there, one box under each tread, never left out: a foot overlapping one of them by
    more than rounding is inside the stairs.

    Args:
        model: the kinematic model the configurations are for.
        feet: (leg 1 or 2, geometry object on one of ``model``'s joints) for each foot part.
        padding: added to every coal distance, in [m] (the capsules' radius).
    """

    def __init__(
        self, model: pin.Model, feet: list[tuple[int, pin.GeometryObject]], stairs: Stairs, padding: float = 0.0
    ) -> None:
        self.model = model
        self.padding = padding
        self.geometry = pin.GeometryModel()
        profile = stairs.profile()
        self.segments = profile.shape[0] - 1
        for k in range(self.segments):
            (xa, za), (xb, zb) = profile[k], profile[k + 1]
            horizontal = abs(za - zb) < 1e-12
            size = (abs(xb - xa), _WIDTH, SLAB) if horizontal else (SLAB, _WIDTH, abs(za - zb))
            # The slab lies below a tread and behind a riser (-x: the stairs descend along +x),
            # its outer face on the outline.
            centre = (
                np.array([0.5 * (xa + xb), 0.0, za - 0.5 * SLAB])
                if horizontal
                else np.array([xa - 0.5 * SLAB, 0.0, 0.5 * (za + zb)])
            )
            obj = pin.GeometryObject(f"segment{k}", 0, pin.SE3(np.eye(3), centre), coal.Box(*size))
            self.geometry.addGeometryObject(obj)
        bottom = float(profile[-1, 1]) - 1.0
        self.solids = []
        for k in range(0, profile.shape[0] - 1, 2):  # segment 2k is a tread, from x0 to x1
            (x0, z), (x1, _) = profile[k], profile[k + 1]
            centre = np.array([0.5 * (x0 + x1), 0.0, 0.5 * (z + bottom)])
            box = coal.Box(x1 - x0, _WIDTH, z - bottom)
            self.solids.append(
                self.geometry.addGeometryObject(
                    pin.GeometryObject(f"solid{k // 2}", 0, pin.SE3(np.eye(3), centre), box)
                )
            )
        self.links: list[tuple[int, int]] = []  # (leg, geometry id)
        for leg, obj in feet:
            self.links.append((leg, self.geometry.addGeometryObject(obj)))
        self.pairs: dict[tuple[int, int], int] = {}
        for _, gid in self.links:
            for k in [*range(self.segments), *self.solids]:
                self.geometry.addCollisionPair(pin.CollisionPair(gid, k))
                self.pairs[(gid, k)] = len(self.pairs)
        # For the pruning in distances(): each stair box's x extent (segments, then solids), and
        # how far each foot object reaches from its placement (its local AABB's farthest corner).
        objects = self.geometry.geometryObjects
        boxes = [objects[k] for k in [*range(self.segments), *self.solids]]
        self.box_x = np.array([[o.placement.translation[0] + sign * o.geometry.halfSide[0] for sign in (-1.0, 1.0)]
                               for o in boxes])  # fmt: skip
        self.reach: list[float] = []
        for _, gid in self.links:
            geometry = objects[gid].geometry
            geometry.computeLocalAABB()
            box = geometry.aabb_local
            corners = np.array(np.meshgrid(*zip(box.min_, box.max_, strict=True))).T.reshape(-1, 3)
            self.reach.append(float(np.linalg.norm(corners, axis=1).max()))

    @classmethod
    def for_robot(cls, robot: Robot, stairs: Stairs) -> StairsCollision:
        """The robot's feet (:meth:`~stairs.robot.robot.Robot.foot_objects`) against ``stairs``:
        the paper's, a thin capsule along each foot link; a real robot's, its foot geometry."""
        feet, padding = robot.foot_objects()
        return cls(robot.full_model, feet, stairs, padding)

    def distances(self, q: np.ndarray, check: np.ndarray, ignore: np.ndarray) -> tuple[FootDistance, FootDistance]:
        """Per-foot distances for configurations ``q`` (n, nq) of the model.

        Args:
            check: (2, n) True where a foot's distance is wanted (where it swings).
            ignore: (2, n, segments) True where a segment does not count for that foot.
        """
        data = self.model.createData()
        gdata = self.geometry.createData()
        n = q.shape[0]
        out = np.full((2, n), np.inf)
        depth = np.zeros((2, n))
        rows = np.flatnonzero(check.any(axis=0))
        raw = self._measure(q, check, ignore, rows, data, gdata)
        raw += self.padding
        for leg, gid in self.links:
            wanted = check[leg - 1, rows]
            segments = [self.pairs[(gid, k)] for k in range(self.segments)]
            solids = [self.pairs[(gid, k)] for k in self.solids]
            seg = raw[:, segments]
            surface = np.where(ignore[leg - 1][rows] | np.isnan(seg), np.inf, np.maximum(seg, 0.0)).min(axis=1)
            inside = np.nan_to_num(-raw[:, solids], nan=0.0).max(axis=1, initial=0.0)
            at = rows[wanted]
            out[leg - 1, at] = np.minimum(out[leg - 1, at], surface[wanted])
            depth[leg - 1, at] = np.maximum(depth[leg - 1, at], inside[wanted])
        feet = []
        for leg in (0, 1):
            index = int(np.argmin(out[leg]))
            feet.append(FootDistance(out[leg], float(out[leg, index]), index, depth[leg]))
        return feet[0], feet[1]

    def _measure(
        self, q: np.ndarray, check: np.ndarray, ignore: np.ndarray, rows: np.ndarray, data: pin.Data,
        gdata: pin.GeometryData,
    ) -> np.ndarray:  # fmt: skip
        """coal's distance (padded) of every pair that can matter at the checked samples
        ``rows``, (rows, pairs) [m]; NaN for the others.

        A stair box can be no nearer a foot object than the gap between their x extents (the
        object's: its local AABB about its placement), and a flight's boxes are mostly far from
        the foot. So, per run of samples with the same legs checked (a swing), only the pairs
        that can matter are active in ``computeDistances`` (which stays one C++ call per
        sample): first the boxes the foot's x range over the run meets, then those whose gap
        is under the largest least distance that found; solid steps only where the x ranges
        meet (elsewhere they are apart). Every pair at every sample costs three times as much
        per sample for 10 steps as for 3; this keeps it flat, and equal to it within coal's GJK
        tolerance (tested)."""
        results = list(gdata.distanceResults)  # coal fills them in place: bound once
        raw = np.full((rows.size, len(results)), np.nan)
        along = np.empty((len(self.links), rows.size))  # each foot object's x at each sample
        for j, i in enumerate(rows):
            pin.updateGeometryPlacements(self.model, data, self.geometry, gdata, q[i])
            for m, (_, gid) in enumerate(self.links):
                along[m, j] = gdata.oMg[gid].translation[0]
        legs = check[:, rows]
        solid = np.arange(self.segments + len(self.solids)) >= self.segments
        cut = np.flatnonzero((np.diff(rows) != 1) | np.any(legs[:, 1:] != legs[:, :-1], axis=0)) + 1
        for run in np.split(np.arange(rows.size), cut):
            if run.size == 0:
                continue
            gaps: list[np.ndarray | None] = []
            for m, (leg, _) in enumerate(self.links):
                if not legs[leg - 1, run[0]]:
                    gaps.append(None)
                    continue
                lo, hi = along[m, run].min() - self.reach[m], along[m, run].max() + self.reach[m]
                gaps.append(np.maximum(np.maximum(self.box_x[:, 0] - hi, lo - self.box_x[:, 1]), 0.0))
            first = self._pairs([None if gap is None else gap <= 0.0 for gap in gaps])
            self._run(q, rows, run, first, raw, data, gdata, results)
            # Then the boxes nearer than the largest least distance found, per object.
            masks: list[np.ndarray | None] = []
            for (leg, gid), gap in zip(self.links, gaps, strict=True):
                if gap is None:
                    masks.append(None)
                    continue
                columns = np.array([self.pairs[(gid, k)] for k in range(self.segments)])
                seg = raw[np.ix_(run, columns)] + self.padding
                skip = ignore[leg - 1][rows[run]] | np.isnan(seg)
                bound = float(np.where(skip, np.inf, np.maximum(seg, 0.0)).min(axis=1).max())
                masks.append((gap < bound) & (gap > 0.0) & ~solid)
            more = self._pairs(masks)
            if more:
                self._run(q, rows, run, more, raw, data, gdata, results)
        return raw

    def _pairs(self, masks: list[np.ndarray | None]) -> list[int]:
        """The pair ids of each object's boxes (segments, then solids) where its mask is True."""
        boxes = [*range(self.segments), *self.solids]
        return [
            self.pairs[(gid, boxes[b])]
            for (_, gid), mask in zip(self.links, masks, strict=True)
            if mask is not None
            for b in np.flatnonzero(mask)
        ]

    def _run(
        self, q: np.ndarray, rows: np.ndarray, run: np.ndarray, pairs: list[int], raw: np.ndarray, data: pin.Data,
        gdata: pin.GeometryData, results: list[Any],
    ) -> None:  # fmt: skip
        """coal's distances of ``pairs`` only, at the samples ``rows[run]``, into ``raw``."""
        gdata.deactivateAllCollisionPairs()
        for k in pairs:
            gdata.activateCollisionPair(k)
        for j in run:
            pin.updateGeometryPlacements(self.model, data, self.geometry, gdata, q[rows[j]])
            pin.computeDistances(self.geometry, gdata)
            raw[j, pairs] = np.fromiter((results[k].min_distance for k in pairs), float, len(pairs))
