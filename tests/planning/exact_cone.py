"""The exact test of a planar contact wrench: inside the cone of the contact points' friction cones (for tests)."""

from __future__ import annotations

import itertools

import numpy as np

from stairs.planning.feet import FLAT, SOLE_PIVOT, TOE_PIVOT


def contact_points(points: dict[str, np.ndarray], contact: np.ndarray, heel: float, i: int, shrink: float) -> list:
    """Sample ``i``'s ground contacts (x, z) [m]: a flat sole's heel and toe (each ``shrink`` [m]
    inside, on its lowest point's height), a foot turning about S its S and T, on its toe its T."""
    out = []
    for leg in (1, 2):
        a, s, t = (points[f"{name}{leg}"][i] for name in "AST")
        state = contact[leg - 1, i]
        if state == FLAT:
            z = min(a[1], s[1], t[1])
            out += [(a[0] - heel + shrink, z), (t[0] - shrink, z)]
        elif state == SOLE_PIVOT:
            out += [(s[0], s[1]), (t[0], t[1])]
        elif state == TOE_PIVOT:
            out.append((t[0], t[1]))
    return out


def in_cone(wrench: np.ndarray, contacts: list, mu: float) -> bool:
    """Whether the planar wrench (f_x, f_z, n_y about the origin) [N, N m] is a sum of forces at
    ``contacts`` (x, z) [m], each in its friction cone |f_x| <= ``mu`` f_z: by Caratheodory, a
    non-negative combination of at most three of the cones' edges (the least squares of every
    such set, nonnegative, with no residual)."""
    edges = np.array([(s * mu, 1.0, z * s * mu - x) for x, z in contacts for s in (-1.0, 1.0)])
    scale = float(np.linalg.norm(wrench))
    for size in (1, 2, 3):
        sets = np.stack([edges[list(c)].T for c in itertools.combinations(range(len(edges)), size)])
        weights = np.einsum("mij,j->mi", np.linalg.pinv(sets), wrench)
        residual = np.linalg.norm(np.einsum("mij,mj->mi", sets, weights) - wrench, axis=1)
        if np.any(np.all(weights >= -1e-12, axis=1) & (residual <= 1e-9 * scale)):
            return True
    return False
