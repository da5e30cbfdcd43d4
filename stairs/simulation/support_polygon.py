"""Support polygons in the ground plane: the convex hull of touching points, a point's margin in it."""

from __future__ import annotations

import numpy as np

__all__ = ["hull_corners", "margin"]


def hull_corners(xy: np.ndarray, most: int) -> np.ndarray:
    """Indices of the convex hull's corners of points ``xy`` (m, 2), counter-clockwise (Andrew's
    monotone chain), thinned to ``most`` spread evenly around it; a point or segment as it is."""
    # x rounded to a nanometre: points one above another that forward kinematics puts 1e-16 m
    # apart in x are then taken bottom to top, as the chain needs (sorted by that noise, a
    # vertical edge's top point can come before its middle one and be dropped as collinear).
    order = np.lexsort((xy[:, 1], np.round(xy[:, 0], 9)))
    if order.size <= 2:
        return order

    def chain(indices: np.ndarray) -> list[int]:
        out: list[int] = []
        for i in indices:
            while len(out) >= 2:
                o, a = xy[out[-2]], xy[out[-1]]
                if (a[0] - o[0]) * (xy[i][1] - o[1]) - (a[1] - o[1]) * (xy[i][0] - o[0]) > 1e-12:
                    break
                out.pop()
            out.append(int(i))
        return out

    hull = np.array(chain(order)[:-1] + chain(order[::-1])[:-1])
    if hull.size > most:
        hull = hull[np.linspace(0, hull.size, most, endpoint=False).astype(int)]
    return hull


def margin(xy: np.ndarray, point: np.ndarray) -> float:
    """Signed distance [m] of ``point`` (2,) inside the convex polygon of the points ``xy``
    (m, 2): positive inside (the distance to its nearest edge), negative outside (minus the
    distance to the polygon, exactly for a point beyond an edge, less for one beyond a corner's
    two edges); a segment or a point has no inside, its margin is minus the distance to it."""
    corners = xy[hull_corners(xy, len(xy))]
    if len(corners) == 0:
        return -np.inf
    if len(corners) == 1:
        return -float(np.linalg.norm(point - corners[0]))
    if len(corners) == 2:
        a, b = corners
        along = np.clip(np.dot(point - a, b - a) / max(np.dot(b - a, b - a), 1e-300), 0.0, 1.0)
        return -float(np.linalg.norm(point - (a + along * (b - a))))
    edges = np.roll(corners, -1, axis=0) - corners
    lengths = np.linalg.norm(edges, axis=1)
    relative = point - corners
    inward = (edges[:, 0] * relative[:, 1] - edges[:, 1] * relative[:, 0]) / lengths  # left of each edge: inside
    return float(inward.min())
