"""The contact wrench inside the cone of the contact points' friction cones, for feet on two treads."""

from __future__ import annotations

from itertools import combinations

import numpy as np

from stairs.planning.feet import AIRBORNE, FLAT, SOLE_PIVOT

__all__ = ["cone_slack", "contact_points"]


def contact_points(
    points: dict[str, np.ndarray], contact: np.ndarray, heel: float, shrink: float
) -> tuple[np.ndarray, np.ndarray]:
    """(n, 4, 2) ground contacts (x, z) [m] of both feet at every sample and (n, 4) which of them
    are: a flat sole's heel (``heel`` [m] behind A) and toe T, each ``shrink`` [m] inside, on the
    sole's lowest point; a foot turning about S its S and T; a foot on its toe its T alone."""
    n = contact.shape[1]
    out = np.zeros((n, 4, 2))
    used = np.zeros((n, 4), dtype=bool)
    for k in (0, 1):
        a, s, t = (points[f"{name}{k + 1}"] for name in "AST")
        state = contact[k]
        flat, turning = state == FLAT, state == SOLE_PIVOT
        low = np.minimum(np.minimum(a[:, 1], s[:, 1]), t[:, 1])
        out[:, 2 * k, 0] = np.where(flat, a[:, 0] - heel + shrink, s[:, 0])
        out[:, 2 * k, 1] = np.where(flat, low, s[:, 1])
        out[:, 2 * k + 1, 0] = np.where(flat, t[:, 0] - shrink, t[:, 0])
        out[:, 2 * k + 1, 1] = np.where(flat, low, t[:, 1])
        used[:, 2 * k] = flat | turning
        used[:, 2 * k + 1] = state != AIRBORNE
    return out, used


def cone_slack(wrench: np.ndarray, contacts: np.ndarray, used: np.ndarray, mu: float) -> np.ndarray:
    """(n,) how far inside the cone of the contacts' friction cones the planar wrench (f_x, f_z,
    n_y about the origin) (n, 3) [N, N m] lies: the least, over the cone's faces, of the wrench's
    component along the face's inward unit normal over its own norm (>= 0: some forces at the
    contacts, each with |f_x| <= ``mu`` f_z, sum to it; < 0: none do).

    The cone is that of the friction cones' edges (mu f, f) and (-mu f, f) at each contact
    (x, z), moment z f_x - x f_z. A face of a cone in 3-D spanned by edges g_i, g_j has normal
    g_i x g_j with every other edge on one side: each pair is tried (at most 28 for four
    contacts). A sample whose cone is no solid (one contact, or contacts at one point) has no
    face to test: -inf (the support test refuses those before). Moments are taken about the
    contacts' centre, so that the slack does not depend on where the world origin is."""
    n = wrench.shape[0]
    count = np.maximum(used.sum(axis=1), 1)
    centre = np.where(used[..., None], contacts, 0.0).sum(axis=1) / count[:, None]  # (n, 2)
    x, z = contacts[..., 0] - centre[:, :1], contacts[..., 1] - centre[:, 1:]
    # the moment about the centre c: n_c = n_o - (z_c f_x - x_c f_z)
    wrench = np.column_stack(
        [wrench[:, 0], wrench[:, 1], wrench[:, 2] - (centre[:, 1] * wrench[:, 0] - centre[:, 0] * wrench[:, 1])]
    )
    edges = np.concatenate(
        [np.stack([s * mu * np.ones_like(x), np.ones_like(x), z * s * mu - x], axis=-1) for s in (-1.0, 1.0)], axis=1
    )  # (n, 8, 3)
    present = np.concatenate([used, used], axis=1)
    slack = np.full(n, np.inf)
    solid = np.zeros(n, dtype=bool)  # a face with the edges strictly on one side somewhere: a solid cone
    scale = np.linalg.norm(wrench, axis=1)
    for i, j in combinations(range(edges.shape[1]), 2):
        normal = np.cross(edges[:, i], edges[:, j])
        length = np.linalg.norm(normal, axis=1)
        dots = np.einsum("nk,nmk->nm", normal, edges)
        dots = np.where(present, dots, 0.0)
        tol = 1e-9 * length[:, None] * np.linalg.norm(edges, axis=2)
        inward = np.all(dots >= -tol, axis=1)
        outward = np.all(dots <= tol, axis=1)
        face = present[:, i] & present[:, j] & (length > 1e-12) & (inward | outward)
        side = np.where(inward, 1.0, -1.0)
        value = side * np.einsum("nk,nk->n", normal, wrench) / np.where(face, length * scale, 1.0)
        slack = np.where(face, np.minimum(slack, value), slack)
        solid |= face & ~(inward & outward)
    # A non-finite wrench (a zero one: 0/0) is no verdict: the worst.
    return np.where(solid & (used.sum(axis=1) >= 2) & ~np.isnan(slack), slack, -np.inf)
