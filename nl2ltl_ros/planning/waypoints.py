"""The waypoint graph of :mod:`.schedule`: points in the free cells, their letters, segment words.

Waypoints ``W``: the start, the centre of each free cell (``lo_c, hi_c``, :mod:`.cells`) and of
each overlap of two cells, of each region box ∩ cell of positive volume (regions of the formula:
the *visit* points), and, for each region the formula negates, the centres of the parts of each
cell or overlap that the region's faces (``AVOID_GAP`` out) cut off it (points to pass it by).
Two waypoints are joined when some cell holds both: the cells are convex, so the straight
segment stays in that cell and off every obstacle.  A move costs the rest-to-rest time of its
longest axis under the per-axis limits ``v, a`` (bang-bang, cruising when ``d > v²/a``)::

        τ(d) = 2 √(d / a)            if d ≤ v² / a,       d / v + v / a   otherwise.

Labels.  Regions are convex, so a segment ``p + t (q − p)``, ``t ∈ [0, 1]``, is inside region
``r`` on one interval; between the interval ends its letter (the set of regions holding it) is
constant, which gives the segment's exact word ``σ_0 σ_1 … σ_n`` (:func:`segment_word`).
"""

from __future__ import annotations

from itertools import product

import numpy as np

from .cells import cells_holding
from .world import BOUNDARY_TOL, World

MIN_SIDE = 0.05  # m; a region ∩ cell thinner than this gives no waypoint
AVOID_GAP = 0.05  # m; waypoints beside an avoided region keep this far from it (more than the margin)


def _beside(region: tuple, blo: np.ndarray, bhi: np.ndarray) -> np.ndarray:
    """Centres of the parts of each box that meets ``region`` (a box) cut at the region's faces
    (``AVOID_GAP`` away), except the part inside it: points to pass the region by."""
    rlo, rhi = region
    out = []
    for bl, bh in zip(blo, bhi):
        if np.any(rhi <= bl) or np.any(rlo >= bh):
            continue
        pieces = []
        for i in range(3):
            ax = [((max(bl[i], rlo[i]), min(bh[i], rhi[i])), True)]
            if rlo[i] - AVOID_GAP - bl[i] >= MIN_SIDE:
                ax.append(((bl[i], rlo[i] - AVOID_GAP), False))
            if bh[i] - rhi[i] - AVOID_GAP >= MIN_SIDE:
                ax.append(((rhi[i] + AVOID_GAP, bh[i]), False))
            pieces.append(ax)
        out += [[0.5 * sum(c[0]) for c in combo] for combo in product(*pieces) if not all(c[1] for c in combo)]
    return np.array(out).reshape(-1, 3)


def travel_time(d: np.ndarray, v: float, a: float) -> np.ndarray:
    """Rest-to-rest time of the per-axis distances ``d (..., 3)``: the slowest axis."""
    d = np.abs(np.asarray(d, float))
    t = np.where(d <= v * v / a, 2 * np.sqrt(d / a), d / v + v / a)
    return t.max(axis=-1)


class ScheduleGraph:
    """Waypoints, their cells and letters, and segment words for one formula and world."""

    def __init__(self, world: World, names, lo: np.ndarray, hi: np.ndarray, start: np.ndarray, avoid=()):
        self.names = sorted(names)
        self.regions = [world.regions[n] for n in self.names]
        blo, bhi = [lo], [hi]  # the cells and their overlaps
        for i in range(len(lo)):
            olo, ohi = np.maximum(lo[i], lo[i + 1:]), np.minimum(hi[i], hi[i + 1:])
            ok = np.all(olo <= ohi + 1e-9, axis=1)
            blo.append(olo[ok])
            bhi.append(ohi[ok])
        blo, bhi = np.vstack(blo), np.vstack(bhi)
        pts = [np.asarray(start, float)[None], 0.5 * (blo + bhi)]
        for r in self.regions:
            rlo, rhi = r.box
            olo, ohi = np.maximum(rlo, lo), np.minimum(rhi, hi)
            c = 0.5 * (olo + ohi)
            ok = np.all(ohi - olo >= MIN_SIDE, axis=1) & r.contains(c, BOUNDARY_TOL)
            pts.append(c[ok])
        visits = {tuple(x) for x in np.round(np.vstack([pts[0]] + pts[2:]), 6)}
        for n in avoid:  # beside each avoided region: the boxes cut at its faces, less the region
            pts.append(_beside(world.regions[n].box, blo, bhi))
        P = np.vstack([np.atleast_2d(p) for p in pts])
        _, first = np.unique(np.round(P, 6), axis=0, return_index=True)
        keep = np.sort(first)
        if 0 not in keep:
            keep = np.concatenate([[0], keep])
        self.P = P[keep]
        self.visit = np.array([tuple(x) in visits for x in np.round(self.P, 6)])  # start, region points
        member = cells_holding(lo, hi, self.P)
        self.adj = (member.astype(int) @ member.T.astype(int)) > 0
        np.fill_diagonal(self.adj, False)
        self.letters = [letter_of(self.names, self.regions, p) for p in self.P]
        self._words: dict = {}

    def word(self, i: int, j: int) -> tuple:
        """The letters along the segment from waypoint ``i`` to ``j``, repeats merged."""
        key = (i, j)
        if key not in self._words:
            self._words[key] = segment_word(self.names, self.regions, self.P[i], self.P[j])
        return self._words[key]


def letter_of(names, regions, p: np.ndarray) -> frozenset:
    """The letter of point ``p``: the ``names`` whose regions hold it."""
    return frozenset(n for n, r in zip(names, regions) if r.contains(p, BOUNDARY_TOL))


def segment_word(names, regions, p: np.ndarray, q: np.ndarray) -> tuple:
    """The letters (sets of ``names`` holding the point) along the segment ``p → q``, repeats merged."""
    d = q - p
    ends, ivs = {0.0, 1.0}, []
    for r in regions:
        ad, slack = r.A @ d, r.b + BOUNDARY_TOL - r.A @ p
        lo, hi = 0.0, 1.0
        for s, x in zip(ad, slack):
            if abs(s) < 1e-12:
                if x < 0:
                    lo, hi = 1.0, 0.0
            elif s > 0:
                hi = min(hi, x / s)
            else:
                lo = max(lo, x / s)
        ivs.append((lo, hi))
        ends |= {t for t in (lo, hi) if 0.0 < t < 1.0 and lo <= hi}
    ts = sorted(ends)
    word = []
    for t in sorted(set(ts) | {0.5 * (x + y) for x, y in zip(ts, ts[1:])}):
        letter = frozenset(n for n, (lo, hi) in zip(names, ivs) if lo <= t <= hi)
        if not word or word[-1] != letter:
            word.append(letter)
    return tuple(word)
