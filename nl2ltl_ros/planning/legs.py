"""Per-axis costs of the effort lower bound (:mod:`.bounds`): one coordinate, one dimension.

Each function gives ``C`` such that a 1D path with the stated visits costs ``∫|u| ≥ factor·C / τ``
(``τ`` from :func:`motion_time`); :mod:`.bounds` sums them over the three axes and picks the
targets from the formula.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def legs_cost(p0: float, intervals: list[tuple[float, float]]) -> float:
    """``min (Σ_j √D_j)²`` over 1D paths from ``p0`` through the intervals in order,
    ``D_j`` the lengths of its monotone legs (between direction reversals).

    On each set of paths with a fixed reversal pattern ``(Σ√D_j)`` is concave
    in the chosen points, so the minimum sits at a vertex: every point equal
    to the start or an interval endpoint.  A dynamic programme over those candidates keeps, per
    (start of the current leg, current point, direction), the least ``Σ√D`` of the finished legs.
    """
    return _legs_cost_cached(float(p0), tuple((float(lo), float(hi)) for lo, hi in intervals))


@lru_cache(maxsize=65536)
def _legs_cost_cached(p0: float, intervals: tuple) -> float:
    values = [p0] + [v for iv in intervals for v in iv]
    cands = [sorted({v for v in values if lo <= v <= hi}) for lo, hi in intervals]
    states = {(p0, p0, 0): 0.0}  # (leg start, point, direction) -> least sum of sqrt of finished legs
    for pts in cands:
        nxt: dict = {}
        for (s, x, direction), g in states.items():
            for y in pts:
                d = int(np.sign(y - x))
                if not d:
                    key, cost = (s, y, direction), g
                elif not direction or d == direction:
                    key, cost = (s if direction else x, y, d), g
                else:  # a reversal at x ends the leg s -> x
                    key, cost = (x, y, d), g + np.sqrt(abs(x - s))
                if cost < nxt.get(key, np.inf):
                    nxt[key] = cost
        states = nxt
    return float(min((g + np.sqrt(abs(x - s))) ** 2 for (s, x, _), g in states.items()))


def sweep_cost(p0: float, intervals: list[tuple[float, float]]) -> float:
    """``min (Σ_j √D_j)²`` over 1D paths from ``p0`` that touch every interval, in any order.

    A path touches ``[lo_j, hi_j]`` iff its range ``[m, M]`` has ``m ≤ hi_j`` and ``M ≥ lo_j``,
    so the cheapest is one sweep to one end of ``[min(p0, min hi), max(p0, max lo)]`` and on
    to the other (two legs), or a single leg when ``p0`` already is one end."""
    m = min(p0, min(hi for _, hi in intervals))
    big = max(p0, max(lo for lo, _ in intervals))
    span = big - m
    return float(min((np.sqrt(p0 - m) + np.sqrt(span)) ** 2, (np.sqrt(big - p0) + np.sqrt(span)) ** 2))


def motion_time(horizon: int, dt: float, hover: bool) -> float:
    """The time budget ``τ`` of the leg bounds: ``(T−1)·dt`` less what the discrete steps lose.

    Visits happen at knots ``0..T−1``; the velocity is continuous and piecewise linear (zero-order
    hold on the acceleration), so over a leg of knots ``a..b`` the displacement is
    ``dt·(v_a/2 + v_{a+1} + … + v_{b−1} + v_b/2) ≤ dt·(b − a)·peak``, and ``≤ dt·(b − a − ½)·peak``
    when ``v_a = 0`` or ``v_b = 0``.  The first leg that moves starts at rest at knot 0 (on every
    axis), and a hover plan rests at knot ``T−1``: its last visit is either there (that leg
    also loses half a step) or at a knot ``≤ T−2``.  So every leg bound holds with durations that
    sum to ``(T−1)·dt − dt`` (hover) or ``(T−1)·dt − dt/2`` (free loop, the end may move)."""
    tau = (horizon - 1) * dt
    less = dt if hover else 0.5 * dt
    return tau - less if tau - less > 0 else tau


def lasso_cost(p0: float, intervals: list[tuple[float, float]]) -> float:
    """``C`` with ``∫|u| ≥ C / (T·dt)`` on one axis for a lasso from rest at ``p0`` whose loop
    touches every interval each period.

    The loop's range ``[a, b]`` must reach ``[m, M]`` (``m`` = least upper end, ``M`` = largest
    lower end); a periodic velocity over a range ``R`` costs ``≥ 8R/P`` per period ``P`` (two legs),
    and the prefix from rest over the distance ``D`` to the range ``≥ D/t₁``, in disjoint times
    ``t₁ + P ≤ T·dt``, so ``≥ (√(8R) + √D)² / (T·dt)``.  Stretching the loop to ``p0`` instead
    (``D = 0``) gives ``8(R + D)``; both ends of that linear trade are taken, the least kept."""
    m, big = min(hi for _, hi in intervals), max(lo for lo, _ in intervals)
    if big <= m:  # the intervals overlap: the loop may stand still in [big, m]
        return float(max(0.0, big - p0, p0 - m))
    span, dist = big - m, max(0.0, m - p0, p0 - big)
    return float(min((np.sqrt(8 * span) + np.sqrt(dist)) ** 2, 8 * (span + dist)))
