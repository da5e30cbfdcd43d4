"""Signed distance between a foot polyline (A, S, T) and the stair profile."""

from __future__ import annotations

import numpy as np

__all__ = ["foot_clearance", "point_segment_distance"]

_EPS = 1e-9  # [m] contact by design touches the surface; rounding must not count as penetration


def point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance [m] from points ``p`` (..., 2) to segments ``a``-``b`` (..., 2), broadcast."""
    abx, abz = b[..., 0] - a[..., 0], b[..., 1] - a[..., 1]
    apx, apz = p[..., 0] - a[..., 0], p[..., 1] - a[..., 1]
    denom = np.maximum(abx * abx + abz * abz, 1e-300)
    u = np.clip((apx * abx + apz * abz) / denom, 0.0, 1.0)
    return np.hypot(apx - u * abx, apz - u * abz)


def foot_clearance(
    foot: np.ndarray,
    profile: np.ndarray,
    surface_z: np.ndarray,
    ignore: np.ndarray | None = None,
    rows: np.ndarray | None = None,
) -> np.ndarray:
    """Signed clearance of each foot pose from the stairs, in [m].

    Positive: the distance between the foot polyline and the stair outline. Negative: the
    foot is inside the stairs, by the depth of its deepest vertex below the surface or of a
    nosing poking through a foot link.

    Args:
        foot: (n, 3, 2) points A, S, T per sample.
        profile: (m, 2) corner points of the stair outline (see Stairs.profile).
        surface_z: (n, 3) height of the walking surface under each foot point.
        ignore: optional (n, m - 1) mask of profile segments left out of the distance (the
            treads a foot leaves from or lands on, where contact is by design). Penetration
            is always checked against the whole outline.
        rows: optional sample indices where the distance is wanted; elsewhere a foot that
            does not penetrate reports 0 (it is in contact by design).
    """
    n = foot.shape[0]
    penetration = _penetration_depth(foot, profile, surface_z)
    out = np.zeros(n)
    selected = np.arange(n) if rows is None else np.asarray(rows)
    # Runs of consecutive samples (the swings), each against only the outline parts that can
    # be nearest it: a segment or corner is no nearer a foot point than the gap between its x
    # extent and the run's. First those the run's x range meets, then those whose gap is under
    # the largest least distance that found; the rest cannot lower any sample's minimum, so
    # the answer is the same as against the whole outline (a flight of 10 steps has 21).
    seg_x = np.sort(np.stack([profile[:-1, 0], profile[1:, 0]], axis=1), axis=1)
    for run in np.split(selected, np.flatnonzero(np.diff(selected) != 1) + 1):
        if run.size == 0:
            continue
        f = foot[run]
        lo, hi = float(f[..., 0].min()), float(f[..., 0].max())
        seg_gap = np.maximum(np.maximum(seg_x[:, 0] - hi, lo - seg_x[:, 1]), 0.0)
        corner_gap = np.maximum(np.maximum(profile[:, 0] - hi, lo - profile[:, 0]), 0.0)
        skip = None if ignore is None else ignore[run]
        least = _distance(f, profile, skip, seg_gap <= 0.0, corner_gap <= 0.0)
        bound = float(least.max())
        more_seg, more_corner = (seg_gap > 0.0) & (seg_gap < bound), (corner_gap > 0.0) & (corner_gap < bound)
        if more_seg.any() or more_corner.any():
            least = np.minimum(least, _distance(f, profile, skip, more_seg, more_corner))
        out[run] = least
    return np.where(penetration > 0.0, -penetration, out)


def _distance(
    f: np.ndarray, profile: np.ndarray, skip: np.ndarray | None, segments: np.ndarray, corners: np.ndarray
) -> np.ndarray:
    """Least distance (k,) [m] of feet ``f`` (k, 3, 2) from the chosen ``segments`` (m - 1,) and
    ``corners`` (m,) of the outline (inf where none counts); ``skip`` (k, m - 1) marks the
    segments left out per sample (a corner counts unless both its segments are)."""
    k = f.shape[0]
    least = np.full(k, np.inf)
    chosen = np.flatnonzero(segments)
    if chosen.size:
        # Foot vertices against profile segments: (k, 3, s).
        d_vertex = point_segment_distance(
            f[:, :, None, :], profile[chosen][None, None], profile[chosen + 1][None, None]
        )
        if skip is not None:
            d_vertex = np.where(skip[:, None, chosen], np.inf, d_vertex)
        least = np.minimum(least, d_vertex.min(axis=(1, 2)))
    chosen = np.flatnonzero(corners)
    if chosen.size:
        # Corners against the foot links: (k, c, 2).
        d_corner = point_segment_distance(profile[chosen][None, :, None, :], f[:, None, :-1, :], f[:, None, 1:, :])
        if skip is not None:
            corner_skip = np.ones((k, profile.shape[0]), dtype=bool)
            corner_skip[:, 1:] &= skip
            corner_skip[:, :-1] &= skip
            d_corner = np.where(corner_skip[:, chosen, None], np.inf, d_corner)
        least = np.minimum(least, d_corner.min(axis=(1, 2)))
    return least


def _penetration_depth(foot: np.ndarray, profile: np.ndarray, surface_z: np.ndarray) -> np.ndarray:
    """Depth [m] of the foot inside the stairs per sample, 0 where it is outside."""
    depth_vertex = np.maximum(surface_z - foot[:, :, 1], 0.0)
    depth_vertex = np.where(depth_vertex > _EPS, depth_vertex, 0.0).max(axis=1)
    # A foot link that crosses a nosing's x below the nosing passes through the tread's edge.
    nosings = profile[1:-1:2]
    a = foot[:, None, :-1, :]
    b = foot[:, None, 1:, :]
    xe = nosings[None, :, None, 0]
    ze = nosings[None, :, None, 1]
    lo = np.minimum(a[..., 0], b[..., 0])
    hi = np.maximum(a[..., 0], b[..., 0])
    spans = (lo < xe - _EPS) & (hi > xe + _EPS)
    if not np.any(spans):
        return depth_vertex
    run = np.where(spans, b[..., 0] - a[..., 0], 1.0)
    z_at = a[..., 1] + (xe - a[..., 0]) * (b[..., 1] - a[..., 1]) / run
    pokes = spans & (z_at < ze - _EPS)
    if not np.any(pokes):
        return depth_vertex
    d_nosing = point_segment_distance(nosings[None, :, None, :], a, b)
    return np.maximum(depth_vertex, np.where(pokes, d_nosing, 0.0).max(axis=(1, 2)))
