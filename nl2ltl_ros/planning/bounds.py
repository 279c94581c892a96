"""A valid lower bound on the L1 control effort, to close the MILP's gap early.

The time-indexed encoding's LP relaxation spreads each visit over many steps
with tiny weights, so its bound on ``J = dt · Σ_k ||u_k||_1`` is ~0 and proving
optimality means branching on all visit times.  A cheap bound from geometry
fixes much of that.  On one axis ``i`` (the cost is separable per axis), for a
plan that starts and ends at rest (``hover`` lasso, start velocity 0):

* ``v_i(t) = ∫_0^t u_i = −∫_t^{t_end} u_i`` gives ``2·max_t |v_i(t)| ≤ ∫ |u_i|``;
* more generally, if the ``i``-coordinate must make monotone legs of lengths
  ``D_1, D_2, …`` (direction reversals between them) in durations ``t_j``,
  ``v_i`` swings ``0 → ±D_1/t_1 → ∓D_2/t_2 … → 0``, so
  ``∫|u_i| ≥ TV(v_i) ≥ Σ_j 2·D_j/t_j``;
* all motion happens on ``[0, (T−1)·dt]`` (knot ``T−1`` is the hover), so
  ``Σ t_j ≤ (T−1)·dt`` and, minimising over the split (Cauchy–Schwarz),
  ``∫|u_i| ≥ 2·(Σ_j √D_j)² / ((T−1)·dt)``.

Hence ``J ≥ Σ_i 2·C_i / ((T−1)·dt)`` with ``C_i`` the least ``(Σ_j √D_j)²``
over 1D paths from the start through the (closed) intervals of the boxes the
formula must visit in order (``F χ``, ``F(χ ∧ F ψ)``, ``… U ψ``: the positive box atoms of each
propositional target, intersected).  Each top-level conjunct gives a bound;
the largest is used.  Targets that are not boxes are skipped (still valid).
"""

from __future__ import annotations

from itertools import product
from typing import Optional

import numpy as np

from ..ltl.ast import Atom, Binary, Formula, Unary
from ..ltl.grammar import Op
from .precheck import conjuncts, is_propositional
from .world import World


def _box(target: Formula, world: World) -> Optional[tuple[np.ndarray, np.ndarray]]:
    """Intersection of the positive atom boxes among ``target``'s conjuncts (None: no constraint)."""
    lo, hi, found = world.lower.copy(), world.upper.copy(), False
    for c in conjuncts(target):
        if isinstance(c, Atom) and world.regions[c.name].is_box:
            blo, bhi = world.regions[c.name].box
            lo, hi, found = np.maximum(lo, blo), np.minimum(hi, bhi), True
    return (lo, hi) if found and np.all(lo <= hi) else None


def _sequence(f: Formula) -> list[Formula]:
    """Propositional targets that must be visited in this order (for the operand of an F)."""
    parts = conjuncts(f)
    head = [p for p in parts if is_propositional(p)]
    out = [head[0] if len(head) == 1 else _conj(head)] if head else []
    for p in parts:
        if isinstance(p, Unary) and p.op is Op.FINALLY:
            return out + _sequence(p.operand)
    return out


def _conj(fs):
    g = fs[0]
    for h in fs[1:]:
        g = Binary(Op.AND, g, h)
    return g


def _legs_cost(p0: float, intervals: list[tuple[float, float]]) -> float:
    """``min (Σ_j √D_j)²`` over 1D paths from ``p0`` through the intervals in order,
    ``D_j`` the lengths of its monotone legs (between direction reversals).

    On each set of paths with a fixed reversal pattern ``(Σ√D_j)`` is concave
    in the chosen points, so the minimum sits at a vertex: every point equal
    to the start or an interval endpoint.  Those candidates are enumerated.
    """
    values = [p0] + [v for iv in intervals for v in iv]
    cands = [sorted({v for v in values if lo <= v <= hi}) for lo, hi in intervals]
    best = np.inf
    for pts in product(*cands):
        legs, cur, direction, x = [], 0.0, 0, p0
        for y in pts:
            step = y - x
            d = int(np.sign(step))
            if d and direction and d != direction:
                legs.append(cur)
                cur = 0.0
            if d:
                direction, cur = d, cur + abs(step)
            x = y
        legs.append(cur)
        best = min(best, sum(np.sqrt(legs)) ** 2)
    return float(best)


def effort_lower_bound(formula: Formula, world: World, start: np.ndarray, horizon: int, dt: float) -> float:
    """Lower bound on ``dt·Σ||u||_1`` for hover-terminated plans from rest at ``start (3,)``."""
    if horizon < 2:
        return 0.0
    best = 0.0
    for c in conjuncts(formula):
        seq: list[Formula] = []
        if isinstance(c, Unary) and c.op is Op.FINALLY:
            seq = _sequence(c.operand)
        elif isinstance(c, Binary) and c.op is Op.UNTIL and is_propositional(c.right):
            seq = [c.right]
        boxes = [b for b in (_box(t, world) for t in seq) if b is not None]
        if not boxes:
            continue
        cost = sum(_legs_cost(float(start[i]), [(b[0][i], b[1][i]) for b in boxes]) for i in range(3))
        best = max(best, 2.0 * cost / ((horizon - 1) * dt))
    return best
