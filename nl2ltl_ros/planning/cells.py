"""Convex free-space cells of a world with box obstacles, for the MILP's obstacle avoidance.

Why: keeping a step outside an obstacle by its faces costs one binary per face per step
(the walls world's 14 boxes gave about 2000 binaries at T = 40).  Free space minus the
obstacles is instead covered once per world by axis-aligned boxes ("cells"), and the MILP
picks one cell per step (one binary per cell per step, ``Σ_c s_ck = 1``): the step's hull
points (knot ``k``, Bézier mid point, knot ``k+1``) lie in that cell, so by convexity the
whole continuous step does, and never touches an obstacle.  Consecutive steps in different
cells meet at a knot in both, i.e. in their overlap or on a face they share, which is how a
path moves from cell to cell.

The cover: cut each axis at the bounds and at every (``margin``-inflated, so the path keeps
``margin`` away as before) obstacle face; each grid box is then wholly free or wholly in an
obstacle.  From every free grid box grow a maximal free box, once per axis order (the first
axis grown fully first), so a doorway gets strips that run through it along each axis; drop
duplicates and boxes inside others.  The cells overlap, so a step can switch cells anywhere
in an overlap, not only on a face.  Only worlds whose obstacles are all boxes get cells;
others keep the face encoding of :mod:`.geometry`.
"""

from __future__ import annotations

import weakref
from itertools import permutations
from typing import Optional

import numpy as np

from .world import World

_CACHE: "weakref.WeakKeyDictionary[World, dict]" = weakref.WeakKeyDictionary()


def free_cells(world: World, margin: float) -> Optional[tuple[np.ndarray, np.ndarray]]:
    """``(lo (n, 3), hi (n, 3))`` of the free cells, or None (no obstacles, or one is not a box).

    Computed once per world and margin (a few ms for the walls world)."""
    if not world.obstacles or not all(o.is_box for o in world.obstacles):
        return None
    per_world = _CACHE.setdefault(world, {})
    key = float(margin)
    if key not in per_world:
        per_world[key] = _cover(world, key)
    return per_world[key]


def _cover(world: World, margin: float) -> tuple[np.ndarray, np.ndarray]:
    lo_w, hi_w = world.lower, world.upper
    boxes = [(np.maximum(o.box[0] - margin, lo_w), np.minimum(o.box[1] + margin, hi_w)) for o in world.obstacles]
    cuts = [np.unique(np.concatenate([[lo_w[i], hi_w[i]], [b[j][i] for b in boxes for j in (0, 1)]]))
            for i in range(3)]
    mids = np.stack(np.meshgrid(*[0.5 * (c[1:] + c[:-1]) for c in cuts], indexing="ij"), axis=-1)
    free = np.ones(mids.shape[:3], bool)
    for blo, bhi in boxes:
        free &= ~np.all((mids > blo) & (mids < bhi), axis=-1)
    if not free.any():
        raise ValueError(f"world {world.name}: the obstacles fill the whole map")
    found = set()
    for seed in zip(*np.nonzero(free)):
        for order in permutations(range(3)):
            found.add(_grow(free, seed, order))
    ranges = sorted(found)
    keep = [r for r in ranges if not any(s != r and _inside(r, s) for s in ranges)]
    lo = np.array([[cuts[i][r[i][0]] for i in range(3)] for r in keep])
    hi = np.array([[cuts[i][r[i][1]] for i in range(3)] for r in keep])
    return lo, hi


def _grow(free: np.ndarray, seed, order) -> tuple:
    """Index ranges ``((i0, i1), (j0, j1), (k0, k1))`` (half-open) of a maximal free box around
    ``seed``, growing the axes in ``order``, each as far as it goes before the next."""
    r = [[int(s), int(s) + 1] for s in seed]

    def slab_free(axis: int, at: int) -> bool:
        if at < 0 or at >= free.shape[axis]:
            return False
        idx = [slice(a, b) for a, b in r]
        idx[axis] = slice(at, at + 1)
        return bool(free[tuple(idx)].all())

    for axis in order:
        while slab_free(axis, r[axis][0] - 1):
            r[axis][0] -= 1
        while slab_free(axis, r[axis][1]):
            r[axis][1] += 1
    return tuple(tuple(x) for x in r)


def _inside(a: tuple, b: tuple) -> bool:
    """Box ``a`` (index ranges) lies in box ``b``."""
    return all(b[i][0] <= a[i][0] and a[i][1] <= b[i][1] for i in range(3))


def cells_holding(lo: np.ndarray, hi: np.ndarray, points: np.ndarray, tol: float = 1e-6) -> np.ndarray:
    """``(n_points, n_cells)`` membership of each point in each closed cell (within ``tol``)."""
    p = np.asarray(points, float)[:, None, :]
    return np.all((p >= lo[None] - tol) & (p <= hi[None] + tol), axis=-1)
