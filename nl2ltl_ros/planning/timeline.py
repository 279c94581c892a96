"""A waypoint path of :mod:`.schedule` → shortened, timed, and sampled at the fine knots.

Shortening.  Move ``k`` of the path lies in a free cell ``C_k`` that holds both of its ends, so
waypoint ``p_k`` may be anywhere in ``B_k = C_{k−1} ∩ C_k`` (inset a little, and inside the
boxes of the regions holding it) without leaving the cells.  A few Gauss–Seidel sweeps of
``p_k ← clip_{B_k}((p_{k−1} + p_{k+1}) / 2)`` pull the path straight (corners cut within the
overlaps, as a flown path does); the caller keeps the shortened path only when the automaton
still accepts its words.

Times.  Flown without stopping, an axis must be at rest only where it reverses or pauses.  Per
axis ``i``, the moves whose ``i``-components have one sign form a *run* of length ``D``, flown
rest-to-rest (bang-bang, :func:`~.waypoints.travel_time`); a move takes the longest time any axis
spends on its part of a run::

        t_k = max_i [θ_i(X_{i,k+1}) − θ_i(X_{i,k})],    θ(x): the time a rest-to-rest run
                                                        reaches x (inverse of its profile),

an estimate, not a bound: the MILP, within its windows, finds the real timing.
"""

from __future__ import annotations

from typing import Optional

import numpy as np

from .config import PlannerConfig
from .results import PlanResult, PlanStatus

INSET = 0.1  # m; waypoints stay this far inside their boxes (at most a quarter of the side)
SWEEPS = 60
# a hovering path is stretched (or compressed) to this share of the horizon: slower is cheaper in
# effort, and the rest leaves slack for the time estimate (walls dataset, 14 formulas: effort 0.97x
# the coarse-to-fine plans' at 0.9, 1.42x with the estimated times kept; at 1.0 five of eight
# formulas the old pipeline timed out on were lost, at 0.9 none)
FILL = 0.9


def smooth(points: np.ndarray, lo: np.ndarray, hi: np.ndarray, keep: set, boxes_of) -> np.ndarray:
    """The path with its free waypoints (not in ``keep``) pulled straight within their boxes;
    ``boxes_of(p)``: the ``(lo, hi)`` boxes (regions) a waypoint must stay in."""
    P = np.array(points, float)
    n = len(P)
    if n < 3:
        return P
    hold = [np.all((P[k][None] >= lo - 1e-9) & (P[k][None] <= hi + 1e-9), axis=1) for k in range(n)]
    seg = [int(np.argmax(hold[k] & hold[k + 1])) for k in range(n - 1)]
    blo, bhi = np.empty((n, 3)), np.empty((n, 3))
    for k in range(n):
        cells = [seg[j] for j in (k - 1, k) if 0 <= j < n - 1]
        b_lo = np.max([lo[c] for c in cells], axis=0)
        b_hi = np.min([hi[c] for c in cells], axis=0)
        for rlo, rhi in boxes_of(P[k]):
            b_lo, b_hi = np.maximum(b_lo, rlo), np.minimum(b_hi, rhi)
        inset = np.minimum(INSET, 0.25 * np.maximum(b_hi - b_lo, 0))
        blo[k], bhi[k] = b_lo + inset, b_hi - inset
    free = [k for k in range(n) if k not in keep and np.all(blo[k] <= bhi[k])]
    for _ in range(SWEEPS):
        for k in free:
            target = 0.5 * (P[k - 1] + P[k + 1]) if k < n - 1 else P[k - 1]
            P[k] = np.clip(target, blo[k], bhi[k])
    return P


def _theta(x: np.ndarray, D: float, v: float, a: float) -> np.ndarray:
    """Time at which a rest-to-rest run of length ``D`` reaches ``x ∈ [0, D]``."""
    ta = min(v / a, np.sqrt(D / a))
    vp, xa = a * ta, 0.5 * a * ta * ta
    tau = 2 * ta + (D - 2 * xa) / vp
    x = np.clip(x, 0.0, D)
    return np.where(x <= xa, np.sqrt(2 * x / a),
                    np.where(x <= D - xa, ta + (x - xa) / vp, tau - np.sqrt(np.maximum(2 * (D - x) / a, 0.0))))


def move_times(points: np.ndarray, v: float, a: float) -> np.ndarray:
    """``t_k`` of the module docstring for each move of the path."""
    d = np.diff(np.asarray(points, float), axis=0)
    out = np.zeros(len(d))
    for i in range(3):
        sign = np.where(np.abs(d[:, i]) < 1e-6, 0, np.sign(d[:, i]))
        k = 0
        while k < len(d):
            if sign[k] == 0:
                k += 1
                continue
            e = k
            while e + 1 < len(d) and sign[e + 1] == sign[k]:
                e += 1
            X = np.concatenate([[0.0], np.cumsum(np.abs(d[k:e + 1, i]))])
            th = _theta(X, float(X[-1]), v, a)
            out[k:e + 1] = np.maximum(out[k:e + 1], np.diff(th))
            k = e + 1
    return out


def duration(points: np.ndarray, cfg: PlannerConfig, dwell=()) -> float:
    """Seconds the path takes at the limits (its moves timed as :func:`stamp` times them, per-axis runs) plus a
    ``dt`` rest per visit: the estimate :func:`stamp` compares with the horizon."""
    seg = move_times(np.asarray(points, float), float(cfg.max_velocity), float(cfg.max_acceleration))
    return float(seg.sum()) + float(cfg.dt) * len(_rests(dwell, len(points)))


def _rests(dwell, n: int) -> list:
    """The waypoints of ``dwell`` the path rests at, in order (not its ends)."""
    return [k for k in sorted(dwell) if 0 < k < n - 1]


def stamp(points: np.ndarray, loop: Optional[int], cfg: PlannerConfig, x0: np.ndarray,
          max_stretch: float, dwell=()) -> Optional[PlanResult]:
    """The path at the fine knots ``k·dt`` (straight moves at constant speed), as a plan at the fine
    steps for :func:`~.refine.restrict_to_schedule`; None when its time exceeds ``max_stretch``
    horizons.  A hovering path is scaled to end at ``FILL`` of the horizon (then waits at its end); a
    lasso (``loop``: the waypoint its cycle starts from) is scaled to end at ``T``.  The
    path rests ``dt`` at the waypoints in ``dwell`` (region visits), so a knot lies on each."""
    T, dt = int(cfg.horizon), float(cfg.dt)
    points = np.asarray(points, float)
    seg = move_times(points, float(cfg.max_velocity), float(cfg.max_acceleration))
    rest = _rests(dwell, len(points))
    total, H = float(seg.sum()), T * dt - len(rest) * dt
    if H <= 0 or total > max_stretch * H:
        return None
    scale = (H if loop is not None else FILL * H) / total if total > 0 else 1.0
    times = np.concatenate([[0.0], np.cumsum(seg * scale)])
    for k in rest[::-1]:  # rest at waypoint k: it appears twice, dt apart
        times = np.concatenate([times[:k + 1], times[k:] + dt])
        points = np.concatenate([points[:k + 1], points[k:]])
        if loop is not None and loop > k:
            loop += 1
    t = np.minimum(np.arange(T + 1) * dt, times[-1])
    pos = np.column_stack([np.interp(t, times, np.asarray(points, float)[:, i]) for i in range(3)])
    states = np.zeros((T + 1, 12))
    states[:, :3] = pos
    states[0] = x0
    loop_index = T - 1 if loop is None else min(int(round(times[loop] / dt)), T - 1)
    return PlanResult(PlanStatus.FEASIBLE, "a first schedule from the free-cell graph", states=states,
                      loop_index=loop_index, horizon=T, dt=dt)
