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
    if selected.size:
        f = foot[selected]
        seg_a, seg_b = profile[:-1], profile[1:]
        # Foot vertices against profile segments: (k, 3, m-1); corners against links: (k, m, 2).
        d_vertex = point_segment_distance(f[:, :, None, :], seg_a[None, None], seg_b[None, None])
        d_corner = point_segment_distance(profile[None, :, None, :], f[:, None, :-1, :], f[:, None, 1:, :])
        if ignore is not None:
            skip = ignore[selected]
            d_vertex = np.where(skip[:, None, :], np.inf, d_vertex)
            # A corner counts unless both segments that meet at it are ignored.
            corner_skip = np.ones((selected.size, profile.shape[0]), dtype=bool)
            corner_skip[:, 1:] &= skip
            corner_skip[:, :-1] &= skip
            d_corner = np.where(corner_skip[:, :, None], np.inf, d_corner)
        out[selected] = np.minimum(d_vertex.min(axis=(1, 2)), d_corner.min(axis=(1, 2)))
    return np.where(penetration > 0.0, -penetration, out)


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
