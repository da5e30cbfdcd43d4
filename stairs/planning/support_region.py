"""Each instant's support polygon in x-y, from the feet's own collision geometry, and its
sideways extent at a given x: where the lateral balance may put the ZMP."""

from __future__ import annotations

import functools
import threading
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from stairs.planning.feet import AIRBORNE, FeetTrajectory
from stairs.robot.parameters import LegGeometry
from stairs.robot.real_robot import RealRobot
from stairs.robot.robot import Robot

__all__ = ["REGION_RATE_HZ", "SupportRegion", "support_region"]

REGION_RATE_HZ = 200.0
"""[Hz] at most the polygons are computed at, besides the first and last sample of each contact
phase; between them a polygon's extent is interpolated (the feet move smoothly within a phase)."""


@dataclass(frozen=True)
class SupportRegion:
    """The convex hull in x-y of the points where the feet in contact touch their treads.

    Attributes:
        index: (k,) the samples the polygons were computed at (increasing; every phase's ends).
        corners: per computed sample, (m, 2) the hull's corners [m], counter-clockwise.
        phase: (n,) which contact phase each sample is in (a change of either foot's state
            starts the next): the extent is interpolated within a phase, never across one.
    """

    index: np.ndarray
    corners: tuple[np.ndarray, ...]
    phase: np.ndarray

    @classmethod
    def of(
        cls, robot: Robot, points: dict[str, np.ndarray], contact: np.ndarray, dt: float,
        rate_hz: float = REGION_RATE_HZ,
    ) -> SupportRegion:  # fmt: skip
        """The polygons of a real robot's feet on the planned foot points ``points`` (``A1`` ...
        ``T2``, (n, 2) [m]; where the soles go does not depend on the hip) in the contact
        states ``contact`` (2, n), samples ``dt`` [s] apart."""
        from stairs.robot.sole_targets import sole_targets
        from stairs.simulation.foot_contacts import CONTACT_TOLERANCE, MAX_POINTS, FootContacts  # builds on planning
        from stairs.simulation.support_polygon import hull_corners

        if not isinstance(robot, RealRobot):
            raise TypeError(f"{robot.name} has no 3-D feet: its support is the sagittal interval")
        n = contact.shape[1]
        change = np.r_[False, np.any(contact[:, 1:] != contact[:, :-1], axis=0)]
        phase = np.cumsum(change)
        starts = np.flatnonzero(np.r_[True, change[1:]])
        ends = np.r_[starts[1:] - 1, n - 1]
        step = max(1, round(1.0 / (rate_hz * dt)))
        index = np.unique(np.r_[np.arange(0, n, step), starts, ends])
        soles = sole_targets({k: v[index] for k, v in points.items()}, robot.geometry.leg_y, robot.sole_offsets)
        # Each foot's geometry in its sole frame: the neutral pose's placements, once.
        model = robot.full_model
        data = model.createData()
        pin.framesForwardKinematics(model, data, robot.neutral())
        local = []
        for leg, parts in enumerate(FootContacts.of(robot).parts):
            sole = data.oMf[robot.sole_ids[leg]].inverse()
            placed = [(sole * data.oMi[j], p) for j, p in parts]
            local.append(np.concatenate([p @ m.rotation.T + m.translation for m, p in placed]))
        world = [soles[leg][:, None, :3, :3] @ local[leg][None, :, :, None] for leg in (0, 1)]
        world = [w[..., 0] + soles[leg][:, None, :3, 3] for leg, w in enumerate(world)]
        corners = []
        # A foot's touching points lie in one plane, which the foot's motion maps affinely onto
        # the ground: the same points have the same hull corners, found once.
        hulls: dict[tuple[int, bytes], np.ndarray] = {}
        for row, i in enumerate(index):
            touching = []
            for leg in (0, 1):
                if contact[leg, i] == AIRBORNE:
                    continue
                z = world[leg][row, :, 2]
                low = np.flatnonzero(z <= z.min() + CONTACT_TOLERANCE)
                key = (leg, low.tobytes())
                if key not in hulls:
                    hulls[key] = low[hull_corners(world[leg][row, low, :2], MAX_POINTS)]  # as the 3-D checks take them
                touching.append(world[leg][row, hulls[key], :2])
            xy = np.concatenate(touching) if touching else np.zeros((0, 2))
            corners.append(xy[hull_corners(xy, len(xy))])
        return cls(index, tuple(corners), phase)

    def sagittal_bounds(self, y: np.ndarray | None, margin: float) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi), each (n,) [m]: the x that lie ``margin`` [m] inside the polygon's heel and
        toe edges (those that run more along y than along x) at each sample's ``y`` (n,) [m],
        or where None, at the middle of the polygon's y (a first guess before the ZMP's y is
        known; a slanted toe, as a human's, leaves less room off it); the sides bound y
        (:meth:`lateral_bounds`)."""
        return self._bounds(y, margin, axis=0)

    def lateral_bounds(self, x: np.ndarray, margin: float) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi), each (n,) [m]: the y that lie ``margin`` [m] inside every side of the
        polygon at each sample's ``x`` (n,) [m].

        A side is an edge that runs more along x than along y (a sole's long edges, the edges
        joining two soles); the edges across x (a sole's heel and toe) bound the ZMP's x, which
        is the sagittal balance's. Where a polygon has no side (a point, one toe edge across x)
        the bounds are those of its corners (no inside: the margin cannot be had there)."""
        return self._bounds(x, margin, axis=1)

    def _bounds(self, at: np.ndarray | None, margin: float, axis: int) -> tuple[np.ndarray, np.ndarray]:
        """Each sample's interval along ``axis`` (0: x, 1: y) at the other coordinate ``at``
        (None: the middle of the polygon's extent in it)."""
        lo_k, hi_k = _slices(self._padded, self._counts, None if at is None else at[self.index], margin, axis)
        lo = np.empty(self.phase.size)
        hi = np.empty(self.phase.size)
        samples = np.arange(self.phase.size)
        for p in np.unique(self.phase):
            inside = self.phase == p
            mine = self.phase[self.index] == p
            lo[inside] = np.interp(samples[inside], self.index[mine], lo_k[mine])
            hi[inside] = np.interp(samples[inside], self.index[mine], hi_k[mine])
        return lo, hi

    @functools.cached_property
    def _padded(self) -> np.ndarray:
        """(k, m, 2) every computed polygon's corners, the last repeated up to the most any has."""
        most = max((len(c) for c in self.corners), default=0)
        out = np.zeros((len(self.corners), max(most, 1), 2))
        for row, c in enumerate(self.corners):
            if len(c):
                out[row, : len(c)] = c
                out[row, len(c) :] = c[-1]
        return out

    @functools.cached_property
    def _counts(self) -> np.ndarray:
        return np.array([len(c) for c in self.corners], dtype=int)

    def depth(self, sample: int) -> float:
        """The most any point lies inside the polygon at ``sample`` [m] (its inscribed circle's
        radius; 0 for a point or segment): no ZMP can be farther inside it. A grid of 1 mm,
        then of 0.05 mm about the deepest point (exact to 0.05 mm)."""
        corners = self.polygon(sample)
        if len(corners) < 3:
            return 0.0
        edges = np.roll(corners, -1, axis=0) - corners
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1) / np.hypot(edges[:, 0], edges[:, 1])[:, None]

        def inside(points: np.ndarray) -> np.ndarray:  # each point's distance inside the nearest edge
            return np.min(np.einsum("pek,ek->pe", points[:, None, :] - corners[None], normals), axis=1)

        lo, hi = corners.min(axis=0), corners.max(axis=0)
        grid = np.stack(np.meshgrid(*(np.arange(a, b + 1e-3, 1e-3) for a, b in zip(lo, hi, strict=True))), -1)
        points = grid.reshape(-1, 2)
        best = points[int(np.argmax(inside(points)))]
        fine = np.arange(-1e-3, 1e-3 + 1e-9, 5e-5)
        points = (best + np.stack(np.meshgrid(fine, fine), -1).reshape(-1, 2)).reshape(-1, 2)
        return max(0.0, float(inside(points).max()))

    def polygon(self, sample: int) -> np.ndarray:
        """(m, 2) the corners [m] of the polygon computed nearest before ``sample``."""
        row = int(np.searchsorted(self.index, sample, side="right")) - 1
        return self.corners[max(row, 0)]


def support_region(
    robot: Robot, feet: FeetTrajectory, legs: tuple[LegGeometry, LegGeometry], dt: float
) -> SupportRegion:
    """:meth:`SupportRegion.of` the planned ``feet``, built once per feet (a strategy's
    balance asks for it in every round; the feet are the same)."""
    key = (id(robot), id(feet), dt)
    with _CACHE_LOCK:
        found = _CACHE.get(key)
        if found is not None and found[0] is robot and found[1] is feet:
            return found[2]
    region = SupportRegion.of(robot, feet.points(legs), feet.contact, dt)
    with _CACHE_LOCK:
        _CACHE[key] = (robot, feet, region)  # holds both, so their ids are not reused meanwhile
        while len(_CACHE) > _CACHE_SIZE:
            _CACHE.pop(next(iter(_CACHE)))
    return region


_CACHE: dict[tuple[int, int, float], tuple[Robot, FeetTrajectory, SupportRegion]] = {}
_CACHE_SIZE = 8
_CACHE_LOCK = threading.Lock()


def _slices(
    corners: np.ndarray, counts: np.ndarray, at: np.ndarray | None, margin: float, axis: int
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_slice` of every polygon ``corners`` (k, m, 2) with ``counts`` (k,) corners at
    ``at`` (k,) (None: each one's middle), at once."""
    uv = corners[..., [1 - axis, axis]]
    where = 0.5 * (uv[..., 0].min(axis=1) + uv[..., 0].max(axis=1)) if at is None else at
    sign = 1.0 if axis == 1 else -1.0
    edges = np.roll(uv, -1, axis=1) - uv
    lengths = np.hypot(edges[..., 0], edges[..., 1])
    side = (np.abs(edges[..., 0]) > np.abs(edges[..., 1])) & (counts[:, None] >= 3)
    with np.errstate(divide="ignore", invalid="ignore"):
        bound = uv[..., 1] + (sign * margin * lengths + edges[..., 1] * (where[:, None] - uv[..., 0])) / edges[..., 0]
    lower = side & (sign * edges[..., 0] > 0.0)
    upper = side & (sign * edges[..., 0] < 0.0)
    lo = np.where(lower, bound, -np.inf).max(axis=1)
    hi = np.where(upper, bound, np.inf).min(axis=1)
    none = ~(np.isfinite(lo) & np.isfinite(hi))
    lo = np.where(none, uv[..., 1].min(axis=1), lo)
    hi = np.where(none, uv[..., 1].max(axis=1), hi)
    empty = counts == 0
    return np.where(empty, -np.inf, lo), np.where(empty, np.inf, hi)


def _slice(corners: np.ndarray, at: float, margin: float, axis: int) -> tuple[float, float]:
    """The interval along ``axis`` (0: x, 1: y) at the other coordinate ``at`` of the polygon
    ``corners`` (counter-clockwise), each edge that runs more across ``axis`` than along it
    moved ``margin`` inward (see :meth:`SupportRegion.lateral_bounds`)."""
    if len(corners) == 0:
        return -np.inf, np.inf  # no foot in contact: nothing to keep the ZMP in (not planned)
    # In the frame (u, v) = (the other coordinate, axis), a counter-clockwise polygon in x-y is
    # counter-clockwise for axis y, clockwise for axis x.
    uv = corners[:, [1 - axis, axis]]
    sign = 1.0 if axis == 1 else -1.0
    lo, hi = -np.inf, np.inf
    if len(corners) >= 3:
        edges = np.roll(uv, -1, axis=0) - uv
        lengths = np.hypot(edges[:, 0], edges[:, 1])
        for a, e, length in zip(uv, edges, lengths, strict=True):
            if abs(e[0]) <= abs(e[1]):
                continue
            # Inside (left of a counter-clockwise edge): sign (e_u (v - a_v) - e_v (u - a_u)) >= margin |e|.
            bound = a[1] + (sign * margin * length + e[1] * (at - a[0])) / e[0]
            if sign * e[0] > 0.0:
                lo = max(lo, bound)
            else:
                hi = min(hi, bound)
    if not (np.isfinite(lo) and np.isfinite(hi)):
        lo, hi = float(uv[:, 1].min()), float(uv[:, 1].max())
    return float(lo), float(hi)
