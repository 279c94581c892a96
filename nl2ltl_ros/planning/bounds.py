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
formula must visit in order (``F χ``, ``F(χ ∧ F ψ)``, ``… U ψ``, ``G F χ``: the positive box
atoms of each propositional target, intersected).  Each top-level conjunct gives a bound,
and so does the any-order sweep over the targets of all conjuncts (``F a & F b & F c``);
the largest is used.  Free loops and ``G F`` cycles: see :func:`effort_lower_bound`.
Targets that are not boxes are skipped (still valid).
"""

from __future__ import annotations

from functools import lru_cache
from itertools import permutations
from typing import Optional

import numpy as np

from ..ltl.ast import Atom, Binary, Formula, Unary
from ..ltl.grammar import Op
from .legs import lasso_cost, legs_cost, motion_time, sweep_cost
from .precheck import conjuncts, is_propositional
from .robust import OUT_SUFFIX
from .windows import window_bound
from .world import World


def region_box(target: Formula, world: World) -> Optional[tuple[np.ndarray, np.ndarray]]:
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


def _responses(formula: Formula) -> dict:
    """``G (p -> F q)`` conjuncts with propositional ``p``, ``q``: p → [q, …]."""
    out: dict = {}
    for c in conjuncts(formula):
        if isinstance(c, Unary) and c.op is Op.GLOBALLY and isinstance(c.operand, Binary) \
                and c.operand.op is Op.IMPLIES and is_propositional(c.operand.left):
            g = c.operand.right
            if isinstance(g, Unary) and g.op is Op.FINALLY and is_propositional(g.operand):
                out.setdefault(c.operand.left, []).append(g.operand)
    return out


def visit_targets(formula: Formula) -> tuple[list[list[Formula]], list[Formula]]:
    """Ordered visit sequences (top-level ``F`` chains, ``U`` right sides, ``G F`` operands,
    extended by the responses ``G (p -> F q)`` their visits trigger) and the propositional
    targets a lasso's loop must visit again and again (``G F`` operands, response cycles)."""
    chains, cycle = [], []
    for c in conjuncts(formula):
        if isinstance(c, Unary) and c.op is Op.FINALLY and isinstance(c.operand, Unary) \
                and c.operand.op is Op.GLOBALLY and is_propositional(c.operand.operand):
            chains.append([c.operand.operand])  # F G χ: reach χ (and stay)
        elif isinstance(c, Unary) and c.op is Op.FINALLY:
            chains.append(_sequence(c.operand))
        elif isinstance(c, Binary) and c.op is Op.UNTIL and is_propositional(c.right):
            chains.append([c.right])
        elif isinstance(c, Unary) and c.op is Op.GLOBALLY and isinstance(c.operand, Unary) \
                and c.operand.op is Op.FINALLY and is_propositional(c.operand.operand):
            chains.append([c.operand.operand])
            cycle.append(c.operand.operand)
    resp = _responses(formula)
    for p in list(resp):  # robust plans (.robust): p's grown region triggers; a visit of p's shrunk one is in it
        if isinstance(p, Atom) and p.name.endswith(OUT_SUFFIX):
            resp.setdefault(Atom(p.name[:-len(OUT_SUFFIX)]), resp[p])
    for chain in list(chains):
        if not chain or chain[-1] not in resp:
            continue
        seq = list(chain)
        while seq[-1] in resp and len(seq) < len(chain) + 4:  # a visit of p forces a later visit of q
            nxt = resp[seq[-1]][0]
            if nxt in seq:  # p → F q → F p …: both recur forever, so the loop holds them
                cycle += [t for t in seq[seq.index(nxt):] if t not in cycle]
                break
            seq.append(nxt)
        chains.append(seq)
    return chains, cycle


def effort_lower_bound(formula: Formula, world: World, start: np.ndarray, horizon: int, dt: float,
                       hover: bool = True) -> float:
    """Lower bound on ``dt·Σ||u||_1`` for plans from rest at ``start (3,)``.

    Every visit happens at a knot ``k ≤ T−1``, so within ``(T−1)·dt``; the legs' durations sum to
    ``τ = (T−1)·dt − dt`` (hover) or ``− dt/2`` (free loop) at most (:func:`motion_time`: the
    steps at rest at the start and the end move less).  ``hover`` plans end at
    rest: each monotone leg of ``D_j`` in ``t_j`` costs ``≥ 2·D_j/t_j``, giving ``2·C/τ``.  A free
    loop may end moving, so its last leg costs only ``≥ D/t``: ``C/τ``.  ``C`` (per axis, summed) is
    the largest of the ordered-chain costs (:func:`legs_cost`) and the any-order sweep over all
    targets (:func:`sweep_cost`), or over one shared order (:func:`_interleaved_bound`); for each
    chain and order also the bound with leg durations shared by all axes (:func:`_coupled_bound`,
    which gives a free loop's last leg half weight rather than all legs).  The loop
    of a lasso is periodic and must touch every ``G F`` target each period: per axis two legs
    across their span ``R``, plus the way there from the start (:func:`lasso_cost`).
    """
    if horizon < 2:
        return 0.0
    tau = motion_time(horizon, dt, hover)
    factor = 2.0 if hover else 1.0
    chains, cycle = visit_targets(formula)
    best = 0.0
    boxes_all = []
    for seq in chains:
        boxes = [b for b in (region_box(t, world) for t in seq) if b is not None]
        boxes_all += boxes
        if boxes:
            ivs = tuple(tuple((float(b[0][i]), float(b[1][i])) for b in boxes) for i in range(3))
            cost = sum(legs_cost(float(start[i]), list(ivs[i])) for i in range(3))
            best = max(best, _order_bound(tuple(float(v) for v in start[:3]), ivs, tau, hover, factor * cost / tau))
    if len(boxes_all) > 1:
        cost = sum(sweep_cost(float(start[i]), [(b[0][i], b[1][i]) for b in boxes_all]) for i in range(3))
        best = max(best, factor * cost / tau)
        best = max(best, _interleaved_bound(chains, world, start, tau, hover, _firsts(formula)))
    loop_boxes = [b for b in (region_box(t, world) for t in cycle) if b is not None]
    if len(loop_boxes) > 1:
        best = max(best, sum(lasso_cost(float(start[i]), [(b[0][i], b[1][i]) for b in loop_boxes])
                             for i in range(3)) / (horizon * dt))
    return best


MAX_INTERLEAVED = 5  # targets; beyond, the enumeration costs more than the bound is worth


def _firsts(formula: Formula) -> list:
    """``(q, p)`` for each ``¬p U q`` conjunct (propositional): every visit of ``p`` comes at or
    after the first visit of ``q``."""
    out = []
    for c in conjuncts(formula):
        if isinstance(c, Binary) and c.op is Op.UNTIL and is_propositional(c.right) \
                and isinstance(c.left, Unary) and c.left.op is Op.NOT and is_propositional(c.left.operand):
            out.append((c.right, c.left.operand))
    return out


def _interleaved_bound(chains: list, world: World, start: np.ndarray, tau: float, hover: bool, firsts=()) -> float:
    """``min`` over the visiting orders that keep each chain's order of the bound for that order:
    the larger of ``factor·Σ_i (axis-i legs cost)/τ`` and :func:`_coupled_bound`.

    The sweep bound lets every axis pick its own order; a path visits the targets in one
    order, the same on all axes, so the least sum over shared orders is also a bound.  Valid
    only when every target is a distinct formula (one visit could serve two chains that name
    the same target); chains that are prefixes of others (response extensions) are dropped.
    ``firsts`` (``¬p U q``: ``q`` first) orders two targets when ``q`` is a chain of its own, so
    that its visit in the order may be its first one."""
    seqs = [tuple(c) for c in chains if c]
    seqs = [c for c in seqs if not any(d != c and d[:len(c)] == c for d in seqs)]
    seqs = list(dict.fromkeys(seqs))
    flat = [t for c in seqs for t in c]
    if len(flat) < 2 or len(flat) > MAX_INTERLEAVED or len(set(flat)) < len(flat):
        return 0.0
    boxes = [region_box(t, world) for t in flat]
    if any(b is None for b in boxes):
        return 0.0
    ivs = tuple(tuple((float(b[0][i]), float(b[1][i])) for b in boxes) for i in range(3))
    chain_of = tuple(j for j, c in enumerate(seqs) for _ in c)
    before = tuple((flat.index(q), flat.index(p)) for q, p in firsts
                   if q in flat and p in flat and (q,) in seqs)
    return _best_order(tuple(float(v) for v in start[:3]), ivs, chain_of, before, float(tau), bool(hover))


@lru_cache(maxsize=4096)
def _best_order(start: tuple, ivs: tuple, chain_of: tuple, before: tuple, tau: float, hover: bool) -> float:
    """The least over the allowed orders of the order's bound (:func:`_order_bound`).  Orders are
    taken by their per-axis bound, which is at most the order's bound: once that reaches the least
    found, no later order can go below it."""
    n = len(chain_of)
    factor = 2.0 if hover else 1.0
    cheap = []
    for order in permutations(range(n)):
        at = {k: pos for pos, k in enumerate(order)}
        if any(at[a] > at[b] for a, b in before):
            continue
        if any([k for k in order if chain_of[k] == j] != sorted(k for k in order if chain_of[k] == j)
               for j in set(chain_of)):  # keep each chain's own order
            continue
        cost = sum(legs_cost(start[i], [ivs[i][k] for k in order]) for i in range(3))
        cheap.append((factor * cost / tau, order))
    best = np.inf
    for bound, order in sorted(cheap):
        if bound >= best:
            break
        best = min(best, _order_bound(start, tuple(tuple(ivs[i][k] for k in order) for i in range(3)), tau, hover,
                                      bound, best))
    return float(best) if np.isfinite(best) else 0.0


def _order_bound(start: tuple, ivs: tuple, tau: float, hover: bool, cheap: float = 0.0,
                 enough: float = np.inf) -> float:
    """Bound for one visiting order: the largest of the per-axis legs bound ``cheap``, the coupled
    bound and the window bound (:func:`~.windows.window_bound`).  ``enough``: the caller takes the
    least over orders, so once a bound reaches this the others are not computed."""
    bound = max(cheap, _coupled_bound(start, ivs, tau, hover))
    if bound >= enough:
        return bound
    return max(bound, window_bound(start, ivs, tau, hover, enough=float(enough)))


@lru_cache(maxsize=16384)
def _coupled_bound(start: tuple, ivs: tuple, tau: float, hover: bool, rounds: int = 8) -> float:
    """Effort bound for visiting the boxes ``ivs`` (per axis, in visiting order) with the leg
    durations shared by the three axes (the other bounds let each axis split the time its own way).

    Leg ``j`` (visit ``j-1`` to visit ``j``, ``t_j`` seconds, ``Σ t_j ≤ τ``) must move axis ``i``
    by at least the gap ``d_ij`` between the two intervals (the start is a point), in a fixed
    direction, so ``v_i`` reaches ``d_ij / t_j`` in that direction during the leg (``v`` is
    continuous).  In a run of legs of one direction the peak is ``≥`` each of them, hence
    ``≥ Σ_j α_j d_ij / t_j`` for any weights ``α ≥ 0`` summing to 1 over the run; from rest,
    alternating runs, to rest (hover), ``∫|u_i| ≥ TV(v_i) ≥ 2 Σ_runs peak`` (a free loop may end
    moving: its last run counts once).  So ``J ≥ Σ_j c_j / t_j ≥ (Σ_j √c_j)² / τ`` with
    ``c_j = Σ_i w_run α_j d_ij``, valid for *every* choice of ``α``; a few rounds of best
    responses (``α`` on the leg with the largest ``d/t`` at the time split that is optimal for
    the current ``c``) pick a good one, and the largest bound seen is returned."""
    n = len(ivs[0])
    runs = []  # (weight, [(leg, gap)]) per run of one direction, on every axis
    for i in range(3):
        prev, sign, axis_runs = (start[i], start[i]), 0, []
        for j, (lo, hi) in enumerate(ivs[i]):
            d, s = (lo - prev[1], 1) if lo > prev[1] else ((prev[0] - hi, -1) if hi < prev[0] else (0.0, 0))
            if s and s == sign:
                axis_runs[-1].append((j, d))
            elif s:
                axis_runs.append([(j, d)])
                sign = s
            prev = (lo, hi)
        runs += [(1.0 if (not hover and r is axis_runs[-1]) else 2.0, r) for r in axis_runs]
    if not runs or tau <= 0:
        return 0.0
    alphas = [np.array([d for _, d in r]) / sum(d for _, d in r) for _, r in runs]
    best = 0.0
    for _ in range(rounds):
        c = np.zeros(n)
        for (w, r), a in zip(runs, alphas):
            for (j, d), aj in zip(r, a):
                c[j] += w * aj * d
        root = np.sqrt(c)
        best = max(best, float(root.sum() ** 2 / tau))
        t = tau * root / root.sum()
        new = []
        for _, r in runs:
            rate = [d / t[j] if t[j] > 0 else np.inf for j, d in r]
            a = np.zeros(len(r))
            a[int(np.argmax(rate))] = 1.0
            new.append(a)
        if all(np.array_equal(a, b) for a, b in zip(new, alphas)):
            break
        alphas = new
    return best
