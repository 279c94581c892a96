"""The window bound: an effort lower bound for one visiting order, legs sharing one clock.

:func:`~.bounds._coupled_bound` gives each leg (visit ``j−1`` to visit ``j``) the gap between
two consecutive boxes.  That loses what a run of legs must cover together: from a box at
``y ≤ 2`` through two boxes that both touch ``y = 4`` to a box at ``y ≥ 6``, each leg's own
gap is 0 but the three legs must climb 4 m.  Here every *window* of consecutive legs counts:

* visits ``a < b`` (visit 0 is the start, a point) are at least ``d_i(a, b)`` apart on axis ``i``
  (the gap between the two intervals), in a known direction, so during the window (duration
  ``t_{a+1} + … + t_b``) the velocity reaches ``d_i(a, b) / (t_{a+1} + … + t_b)`` that way;
* for disjoint windows of alternating directions, in time order, ``v`` goes from rest to the
  first peak, from each peak to the next one of the other sign, and to rest (hover), so
  ``∫|u_i| ≥ 2 Σ peaks`` (a free loop may end moving: its last peak counts once);
* so for the true leg durations ``t``, ``J ≥ F(t) = Σ_i max_W Σ_{w∈W} weight·d_w / (A_w·t)``,
  the max over alternating window sequences ``W`` (all enumerated once per axis), with
  ``Σ_j t_j ≤ τ`` (the discrete budget of :func:`~.legs.motion_time`: a window that starts
  at the start or ends at a hover plan's last visit is charged the shorter durations there,
  and the displacement bound holds for those).

A lower bound on ``min_t F`` in closed form: for weights ``ω`` mixing each axis's patterns,
``F ≥ G(t) = Σ_W c_W / s_W`` with ``s_W = A_W·t`` the window's duration and ``c_W`` the mixed
weight·gap.  Relaxing ``s_W ≤ A_W·t`` with multipliers ``λ_W ≥ 0`` and the budget with ``μ``,
``min_{s,t} Σ c_W/s_W + Σ λ_W (s_W − A_W t) + μ (Σ t − τ)`` is ``2 Σ √(c_W λ_W) − μτ`` when
``μ ≥ max_j Σ_{W∋j} λ_W`` (else −∞); the best scale of ``λ`` gives

    min_t F  ≥  (Σ_W √(c_W λ_W))² / (τ · max_j Σ_{W∋j} λ_W)        for every ω, λ ≥ 0,

(one leg per window and ``λ = 1`` is the coupled bound's ``(Σ √c_j)² / τ``).  The iteration
takes ``ω`` = how often each pattern was the largest so far, ``λ_W = c_W / s_W²`` (the
optimality condition) and the fixed-point step ``t_j ← t_j √(Σ_{W∋j} c_W / s_W²)``; every
iterate's bound is valid, so the largest is returned, converged or not.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


def _gap(lo1: float, hi1: float, lo2: float, hi2: float) -> tuple[float, int]:
    if lo2 > hi1:
        return lo2 - hi1, 1
    if hi2 < lo1:
        return lo1 - hi2, -1
    return 0.0, 0


def _patterns(points: list, hover: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """All windows ``(a, b)`` with a positive gap → (A (W, n) leg masks, d (W,), P (patterns, W)
    weights): every sequence of disjoint windows in time order with alternating directions."""
    n = len(points) - 1
    wins = []
    for a in range(n):
        for b in range(a + 1, n + 1):
            d, s = _gap(*points[a], *points[b])
            if s:
                wins.append((a, b, d, s))
    A = np.zeros((len(wins), n))
    for w, (a, b, _, _) in enumerate(wins):
        A[w, a:b] = 1.0
    seqs: list = []

    def grow(seq: list) -> None:
        if seq:
            seqs.append(list(seq))
        end = wins[seq[-1]][1] if seq else 0
        sign = wins[seq[-1]][3] if seq else 0
        for w, (a, _, _, s) in enumerate(wins):
            if a >= end and s != sign:
                seq.append(w)
                grow(seq)
                seq.pop()

    grow([])
    P = np.zeros((len(seqs), len(wins)))
    for k, seq in enumerate(seqs):
        for w in seq:
            P[k, w] = 2.0
        if not hover:
            P[k, seq[-1]] = 1.0
    return A, np.array([w[2] for w in wins]), P


@lru_cache(maxsize=4096)
def window_bound(start: tuple, ivs: tuple, tau: float, hover: bool, iters: int = 80, stall: int = 8,
                 enough: float = np.inf) -> float:
    """Lower bound on the effort of visiting the boxes ``ivs`` (per axis, in visiting order) from
    rest at ``start`` within the budget ``tau`` (see the module docstring); it stops once the
    bound reaches ``enough``."""
    n = len(ivs[0])
    if n == 0 or tau <= 0:
        return 0.0
    rows, dist, pats, offs = [], [], [], [0]
    for i in range(3):
        pts = [(start[i], start[i])] + [tuple(map(float, iv)) for iv in ivs[i]]
        A, d, P = _patterns(pts, hover)
        if len(d):
            rows.append(A)
            dist.append(d)
            pats.append(P)
            offs.append(offs[-1] + len(d))
    if not rows:
        return 0.0
    A, d = np.vstack(rows), np.concatenate(dist)
    counts = [np.zeros(len(P)) for P in pats]
    t = np.full(n, tau / n)
    best, since = 0.0, 0
    for _ in range(iters):
        s = np.maximum(A @ t, 1e-12)
        vals = d / s
        mix = np.zeros(len(d))
        for a, P, cnt in zip(offs, pats, counts):  # the pattern each axis uses at t, averaged
            k = int(np.argmax(P @ vals[a:a + P.shape[1]]))
            cnt[k] += 1.0
            mix[a:a + P.shape[1]] = (cnt / cnt.sum()) @ P
        c = mix * d  # G(t) = sum_W c_W / s_W <= F(t) for every t
        m = A.T @ (c / s ** 2)  # = -dG/dt
        if m.max() <= 0:
            break
        bound = float((c / s).sum() ** 2 / (tau * m.max()))  # the dual bound of min_t G
        since = 0 if bound > best * (1 + 1e-5) else since + 1
        best = max(best, bound)
        if since >= stall or best >= enough:  # converged (or stuck; still valid), or enough for the caller
            break
        t = t * np.sqrt(np.maximum(m, 0.0))  # fixed point of min G: every leg with the same m
        if t.sum() <= 0:
            break
        t = np.maximum(tau * t / t.sum(), 1e-9 * tau)
    return best
