"""Robust satisfaction: plan against regions shrunk or grown by ρ, and measure the space robustness.

**Planning with a margin ρ** (``PlannerConfig.robustness``).  Every atom occurrence has a
polarity (:func:`~.analysis.polarity`: flipped under ``¬`` and the left side of ``→``; all other
operators are monotone).  :func:`robust_problem` rewrites the problem into an ordinary one:

* an atom used positively is planned against its region **shrunk** by ρ on every side (each face
  ``a_j·p ≤ b_j`` moved in by ``ρ·|a_j|``), so the knots that make an ``F``, ``U`` or ``G`` hold,
  and with the encoding's segment constraints the steps between them, are ρ deep inside;
* an atom used negatively (avoided) is planned against its region **grown** by ρ (faces moved
  out), so the path stays ρ away from it on the knots and, by the hull constraints, all along;
  an atom used with both signs gets a second name (``<name>__out``) for its negative occurrences;
* obstacles are grown by ρ (at most what keeps the start outside them, less ``2·margin``).

The formula is monotone in each occurrence along its polarity, and shrunk ⊆ region ⊆ grown, so a
plan of the rewritten problem satisfies the original one: the whole pipeline (pre-checks, bounds,
schedule, coarse-to-fine MILPs, verifier) runs unchanged on the rewritten world.  A region
narrower than ``2ρ`` is shrunk by at most ``NARROW_SHARE`` of its inner radius (the reason says
so).  When the rewritten problem has no plan (a tight horizon, regions that meet only on a shared
face such as ``first_floor U green_room``, a start less than ρ inside a ``G`` region), the planner
tries ρ/2, then 0, and says so in the reason (:meth:`~.planner.Planner.plan`).

**Achieved robustness** (:func:`space_robustness`): the standard STL space robustness of the plan
for the original formula.  Each sample's signed distance to each atom's region (depth inside,
minus the distance outside; Euclidean for boxes, by faces for general polytopes) is combined
through the formula with ``¬ = −``, ``∧ = min``, ``∨ = max``, ``F = max``, ``G = min`` and
``U`` = ``max_k min(b_k, min_{j<k} a_j)`` over the lasso.  Positive means every steady offset of
the whole plan shorter than it keeps the formula true on that trace (it is a lower bound: at a
face two regions share it is 0 even where crossing it robustly would hold).  It is taken on the
knot trace and on the dense re-sampling of the continuous path, and the smaller is reported (the
knot trace alone for formulas with ``X``).
"""

from __future__ import annotations

import math
from typing import Optional

import numpy as np

from ..ltl.ast import Atom, Binary, Constant, Formula, Unary, subformulas
from ..ltl.dag import dag_nodes
from ..ltl.grammar import Op
from .analysis import polarity
from .world import BOUNDARY_TOL, Region, World

NARROW_SHARE = 0.75  # a region narrower than 2ρ is shrunk by at most this share of its inner radius
OUT_SUFFIX = "__out"  # the name of an atom's grown region, for its negative occurrences


# -- geometry ---------------------------------------------------------------------------------------
def _norms(r: Region) -> np.ndarray:
    return np.linalg.norm(r.A, axis=1)


def offset_region(r: Region, d: float, name: Optional[str] = None) -> Region:
    """``r`` with every face moved out by ``d`` (in by ``-d``) metres."""
    return Region(name or r.name, r.A.copy(), r.b + d * _norms(r), r.color)


def inner_radius(r: Region) -> float:
    """The largest ball radius inside ``r`` (half the narrowest side of a box)."""
    if r.is_box:
        lo, hi = r.box
        return float(0.5 * np.min(hi - lo))
    from scipy.optimize import linprog

    n = _norms(r)  # Chebyshev centre: max t s.t. A p + |a_j| t <= b
    res = linprog([0, 0, 0, -1], A_ub=np.column_stack([r.A, n]), b_ub=r.b,
                  bounds=[(None, None)] * 3 + [(0, None)])
    return float(-res.fun) if res.status == 0 else 0.0


def signed_distance(r: Region, points: np.ndarray) -> np.ndarray:
    """``(N,)`` depth of each point inside ``r`` (> 0), or minus its distance outside (< 0):
    exact for boxes; for other polytopes the face distance ``min_j (b_j − a_j·p)/|a_j|``."""
    p = np.asarray(points, float).reshape(-1, 3)
    s = ((r.b[None, :] - p @ r.A.T) / _norms(r)[None, :]).min(axis=1)
    if r.is_box:
        lo, hi = r.box
        out = np.linalg.norm(np.maximum(np.maximum(lo - p, p - hi), 0.0), axis=1)
        s = np.where(s >= 0, s, -out)
    return s


# -- the rewritten problem --------------------------------------------------------------------------
def _split(f: Formula, mixed: set, sign: int = 1) -> Formula:
    """``f`` with the negative occurrences of the ``mixed`` atoms renamed ``<name>__out``."""
    if isinstance(f, Atom):
        return Atom(f.name + OUT_SUFFIX) if sign < 0 and f.name in mixed else f
    if isinstance(f, Unary):
        return Unary(f.op, _split(f.operand, mixed, -sign if f.op is Op.NOT else sign))
    if isinstance(f, Binary):
        return Binary(f.op, _split(f.left, mixed, -sign if f.op is Op.IMPLIES else sign), _split(f.right, mixed, sign))
    return f


def _separation(r: Region, p: np.ndarray) -> float:
    """How far ``p`` is outside ``r`` by its best face (≤ 0: inside)."""
    return float(np.max((r.A @ p - r.b) / _norms(r)))


def robust_problem(formula: Formula, world: World, rho: float, start: np.ndarray, margin: float = 0.0):
    """``(formula', world', notes)``: the problem whose plans satisfy ``formula`` with margin ``rho``
    (module docstring); ``notes``: where the margin had to be smaller (narrow regions, obstacles
    near the start)."""
    rho = float(rho)
    signs = polarity(formula)
    mixed = {n for n, s in signs.items() if s == {1, -1}}
    f2 = _split(formula, mixed) if mixed else formula
    regions = dict(world.regions)
    notes = []
    for name, s in signs.items():
        r = world.regions[name]
        if 1 in s:
            half = inner_radius(r)
            d = min(rho, NARROW_SHARE * half)
            if d < rho - 1e-12:
                notes.append(f"{name} is only {2 * half:.2g} m across: entered {d:.2g} m deep")
            regions[name] = offset_region(r, -d)
        if -1 in s:
            out = name + OUT_SUFFIX if name in mixed else name
            regions[out] = offset_region(r, rho, out)
    start = np.asarray(start, float)[:3]
    obstacles = []
    for o in world.obstacles:
        d = min(rho, max(0.0, _separation(o, start) - 2 * margin))
        if d < rho - 1e-12:
            notes.append(f"the start is {_separation(o, start):.2g} m from obstacle {o.name}: it is kept "
                         f"{d:.2g} m away")
        obstacles.append(offset_region(o, d))
    w2 = World(world.name, world.lower, world.upper, regions, tuple(obstacles), world.start, world.description)
    return f2, w2, notes


# -- achieved robustness ----------------------------------------------------------------------------
def _fix(step, succ: list, init: float) -> list:
    """``v[i] = step(i, v[succ i])`` by backward sweeps from ``init`` (−∞: least, +∞: greatest)."""
    n = len(succ)
    v = [init] * n
    for _ in range(n + 2):
        changed = False
        for i in range(n - 1, -1, -1):
            j = succ[i]
            new = step(i, v[j] if j is not None else init)
            if new != v[i]:
                v[i], changed = new, True
        if not changed:
            break
    return v


def trace_robustness(formula: Formula, world: World, points: np.ndarray, loop_start: Optional[int]) -> float:
    """STL space robustness of ``formula`` at position 0 of the trace of ``points (n, 3)`` (a lasso
    looping to ``loop_start``, or finite when None)."""
    pts = np.asarray(points, float).reshape(-1, 3)
    n = len(pts)
    succ = [i + 1 for i in range(n - 1)] + [loop_start]
    val: dict = {}
    dist: dict = {}
    for g in dag_nodes(formula):
        if isinstance(g, Atom):
            if g.name not in dist:
                dist[g.name] = signed_distance(world.regions[g.name], pts).tolist()
            v = dist[g.name]
        elif isinstance(g, Constant):
            v = [math.inf if g.value else -math.inf] * n
        elif isinstance(g, Unary):
            a = val[id(g.operand)]
            if g.op is Op.NOT:
                v = [-x for x in a]
            elif g.op is Op.NEXT:
                v = [a[j] if j is not None else -math.inf for j in succ]
            elif g.op is Op.FINALLY:
                v = _fix(lambda i, nxt, a=a: max(a[i], nxt), succ, -math.inf)
            else:
                v = _fix(lambda i, nxt, a=a: min(a[i], nxt), succ, math.inf)
        else:
            a, b = val[id(g.left)], val[id(g.right)]
            if g.op is Op.AND:
                v = [min(x, y) for x, y in zip(a, b)]
            elif g.op is Op.OR:
                v = [max(x, y) for x, y in zip(a, b)]
            elif g.op is Op.IMPLIES:
                v = [max(-x, y) for x, y in zip(a, b)]
            else:
                v = _fix(lambda i, nxt, a=a, b=b: max(b[i], min(a[i], nxt)), succ, -math.inf)
        val[id(g)] = v
    return float(val[id(formula)][0])


def _has_next(formula: Formula) -> bool:
    return any(isinstance(g, Unary) and g.op is Op.NEXT for g in subformulas(formula))


def space_robustness(formula: Formula, world: World, states: np.ndarray, inputs: np.ndarray, loop_index: int,
                     dt: float, dense_samples: int, dynamics=None) -> float:
    """The plan's space robustness [m] for ``formula`` (module docstring): the least of the knot
    trace's and the dense trace's (the knots alone for formulas with ``X``), so a steady offset
    shorter than it keeps the formula on both."""
    from .dynamics import DOUBLE_INTEGRATOR, POS

    states, inputs = np.asarray(states, float), np.asarray(inputs, float)
    T = inputs.shape[0]
    knots = trace_robustness(formula, world, states[:T, POS], loop_index)
    if _has_next(formula):
        return knots
    _, dense = (dynamics or DOUBLE_INTEGRATOR).sample(states, inputs, dt, dense_samples)
    return min(knots, trace_robustness(formula, world, dense[:, POS], loop_index * dense_samples))


def offset_holds(formula: Formula, world: World, states: np.ndarray, inputs: np.ndarray, loop_index: int,
                 offset, dt: float, dense_samples: int, dynamics=None) -> tuple[bool, bool]:
    """Whether the plan shifted by the steady ``offset (3,)`` still satisfies ``formula``:
    ``(on the knot trace, on the dense trace)`` (the dense one is the knot one for ``X``)."""
    from ..ltl.trace import evaluate
    from .dynamics import DOUBLE_INTEGRATOR, POS

    states = np.array(states, float)
    inputs = np.asarray(inputs, float)
    states[:, POS] += np.asarray(offset, float)
    T = inputs.shape[0]
    knots = evaluate(formula, world.valuations(states[:T, POS], BOUNDARY_TOL), loop_start=loop_index)
    if _has_next(formula):
        return knots, knots
    _, dense = (dynamics or DOUBLE_INTEGRATOR).sample(states, inputs, dt, dense_samples)
    dense_ok = evaluate(formula, world.valuations(dense[:, POS], BOUNDARY_TOL), loop_start=loop_index * dense_samples)
    return knots, dense_ok
