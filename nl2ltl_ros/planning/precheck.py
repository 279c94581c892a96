"""Cheap geometric pre-checks that prove some requests unsatisfiable without a MILP.

1. **Start progression.**  The start fixes the AP valuation ``w_0``.  LTL
   progression (Bacchus & Kabanza) rewrites φ into what the rest of the trace
   must satisfy: ``prog(p) = [p ∈ w_0]``, ``prog(F a) = prog(a) ∨ X F a``,
   ``prog(G a) = prog(a) ∧ X G a``, ``prog(a U b) = prog(b) ∨ (prog(a) ∧ X(a U b))``,
   ``prog(X a) = X a``, with constant folding.  If it folds to ``false`` no
   trace starting at the start position satisfies φ.
2. **Realizability and connectivity.**  For top-level conjuncts ``G β`` (β propositional) the
   invariant ``I = ∧β``, and for each propositional target ``χ`` that a
   top-level ``F`` needs (``F χ``, or the propositional conjuncts of ``F(χ ∧ …)``,
   recursively; also ``b`` of a top-level ``a U b``), some point of the map must satisfy ``χ ∧ I``
   (regions closed, as everywhere: a point on a shared face is in both).  With
   axis-aligned boxes this is exact: every valuation a point can have is the
   valuation of one cell of the complex spanned by all box coordinates (open
   boxes, faces, edges, corners; see :class:`CellGraph`), so one sample per cell is tested.  The
   target must also be reachable from the start through ``I``-cells, and for a
   top-level ``a U b`` (propositional) some ``b`` cell must touch the
   connected set of ``a``-cells holding the start: a continuous path cannot
   jump over what lies between (e.g. ``!second_floor U landmark_2`` with the
   landmark inside the second floor).
"""

from __future__ import annotations

from itertools import product
from typing import Optional

import numpy as np

from ..ltl.ast import TRUE, FALSE, Atom, Binary, Constant, Formula, Unary, And, Or, atoms, children
from ..ltl.grammar import Op
from ..ltl.trace import evaluate
from .world import BOUNDARY_TOL, World


def _and(a: Formula, b: Formula) -> Formula:
    if a == FALSE or b == FALSE:
        return FALSE
    return b if a == TRUE else a if b == TRUE else And(a, b)


def _or(a: Formula, b: Formula) -> Formula:
    if a == TRUE or b == TRUE:
        return TRUE
    return b if a == FALSE else a if b == FALSE else Or(a, b)


def progress(f: Formula, w0: frozenset) -> Formula:
    """What must hold from position 1 on (``X``-free remainder, ``X`` dropped) given ``w_0``."""
    if isinstance(f, Atom):
        return TRUE if f.name in w0 else FALSE
    if isinstance(f, Constant):
        return f
    if isinstance(f, Unary):
        if f.op is Op.NOT:
            a = progress(f.operand, w0)
            return FALSE if a == TRUE else TRUE if a == FALSE else Unary(Op.NOT, a)
        if f.op is Op.NEXT:
            return f.operand
        if f.op is Op.FINALLY:
            return _or(progress(f.operand, w0), f)
        if f.op is Op.GLOBALLY:
            return _and(progress(f.operand, w0), f)
    if isinstance(f, Binary):
        a, b = progress(f.left, w0), progress(f.right, w0)
        if f.op is Op.AND:
            return _and(a, b)
        if f.op is Op.OR:
            return _or(a, b)
        if f.op is Op.IMPLIES:
            na = FALSE if a == TRUE else TRUE if a == FALSE else Unary(Op.NOT, a)
            return _or(na, b)
        if f.op is Op.UNTIL:
            return _or(b, _and(a, f))
    raise TypeError(f"not a formula: {f!r}")


def is_propositional(f: Formula) -> bool:
    if isinstance(f, Unary) and f.op.is_temporal:
        return False
    if isinstance(f, Binary) and f.op.is_temporal:
        return False
    return all(is_propositional(c) for c in children(f))


def conjuncts(f: Formula) -> list[Formula]:
    if isinstance(f, Binary) and f.op is Op.AND:
        return conjuncts(f.left) + conjuncts(f.right)
    return [f]


def _targets(f: Formula) -> list[Formula]:
    """Propositional conditions that some position must satisfy for ``F f``."""
    parts = conjuncts(f)
    prop = [p for p in parts if is_propositional(p)]
    out = [_conj(prop)] if prop else []
    for p in parts:
        if isinstance(p, Unary) and p.op is Op.FINALLY:
            out += _targets(p.operand)
    return out


def _conj(fs: list[Formula]) -> Formula:
    out = TRUE
    for g in fs:
        out = _and(out, g)
    return out


class CellGraph:
    """The cell complex cut by all box coordinates (boxes only), for the regions ``names``.

    Regions are closed (see :mod:`.geometry`), so the complex has the open boxes
    between the cuts *and* their faces, edges and corners: along each axis the
    sample coordinates are ``c_0, m_0, c_1, m_1, …, c_n`` (cuts ``c``, mid points
    ``m``), and the valuation at each sample is the valuation of its whole cell.
    So a point on the face ``z = 3`` between two floors is in both, as for the
    verifier.  Cells next to each other in this refined grid (26-neighbourhood,
    so a path through an edge or a corner is never missed) touch; cells in a
    (closed) obstacle are removed, as the path keeps ``margin`` away from them.  Used only to *prove* unsatisfiability, so
    it errs permissive.
    """

    def __init__(self, world: World, names) -> None:
        self.names = sorted(names)
        regions = [world.regions[n] for n in self.names] + list(world.obstacles)
        self.ok = all(r.is_box for r in regions)
        if not self.ok:
            return
        boxes = [r.box for r in regions]
        self.cuts, axes = [], []
        for i in range(3):
            c = {world.lower[i], world.upper[i]}
            c |= {float(np.clip(b[j][i], world.lower[i], world.upper[i])) for b in boxes for j in (0, 1)}
            c = np.array(sorted(c))
            self.cuts.append(c)
            ax = np.empty(2 * len(c) - 1)
            ax[0::2], ax[1::2] = c, 0.5 * (c[1:] + c[:-1])
            axes.append(ax)
        self.shape = tuple(len(a) for a in axes)
        pts = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
        free = np.ones(len(pts), bool)
        for o in world.obstacles:
            free &= ~o.contains(pts, BOUNDARY_TOL)  # the MILP keeps the path margin away from obstacles
        self.free = free.reshape(self.shape)
        sub = World(world.name, world.lower, world.upper, {n: world.regions[n] for n in self.names})
        self.vals = sub.valuations(pts)

    def mask(self, f: Formula) -> np.ndarray:
        cache: dict = {}
        out = [cache.setdefault(v, evaluate(f, [v])) if v not in cache else cache[v] for v in self.vals]
        return np.array(out, bool).reshape(self.shape) & self.free

    def start_cells(self, p: np.ndarray) -> np.ndarray:
        """The cells whose closure holds ``p`` (a cut within tolerance, or an open interval)."""
        m = np.zeros(self.shape, bool)
        tol = BOUNDARY_TOL
        idx = []
        for i, c in enumerate(self.cuts):
            on_cut = 2 * np.flatnonzero(np.abs(c - p[i]) <= tol)
            between = 2 * np.flatnonzero((c[:-1] <= p[i] + tol) & (c[1:] >= p[i] - tol)) + 1
            idx.append(np.concatenate([on_cut, between]))
        for ijk in product(*idx):
            m[ijk] = True
        return m

    def reachable(self, start: np.ndarray, through: np.ndarray, goal: np.ndarray) -> bool:
        """Is a ``goal`` cell in or next to the ``through``-component holding a start cell?"""
        from scipy.ndimage import binary_dilation, label

        conn = np.ones((3, 3, 3), bool)
        if np.any(start & goal):
            return True
        labels, _ = label(through, structure=conn)
        ids = np.unique(labels[start & through])
        ids = ids[ids > 0]
        if len(ids) == 0:
            return True  # start on no usable cell: cannot conclude, stay permissive
        comp = np.isin(labels, ids)
        return bool(np.any(binary_dilation(comp, structure=conn) & goal))


def unsatisfiable_reason(formula: Formula, world: World, start_pos: np.ndarray) -> Optional[str]:
    """A human-readable proof of unsatisfiability, or None when none was found."""
    w0 = world.valuation(start_pos)
    if progress(formula, w0) == FALSE:
        where = ", ".join(sorted(w0)) or "no region"
        return (f"cannot hold at the start {np.round(start_pos, 3).tolist()} (in {where}): "
                f"the formula already fails at step 0")
    g = CellGraph(world, atoms(formula))
    if not g.ok:
        return None
    inv = _conj([c.operand for c in conjuncts(formula)
                 if isinstance(c, Unary) and c.op is Op.GLOBALLY and is_propositional(c.operand)])
    inside = g.mask(inv)
    if not inside.any():
        return f"no point of world {world.name} satisfies the invariant {inv!r}"
    starts = g.start_cells(np.asarray(start_pos, float))
    extra = f" while {inv!r} always holds" if inv != TRUE else ""
    for c in conjuncts(formula):
        targets = []
        if isinstance(c, Unary) and c.op is Op.FINALLY:
            targets = _targets(c.operand)
        elif isinstance(c, Binary) and c.op is Op.UNTIL:
            targets = _targets(c.right)
        for t in targets:
            goal = g.mask(_and(t, inv))
            if not goal.any():
                return f"no point of world {world.name} satisfies {t!r}{extra}"
            if not g.reachable(starts, inside, goal):
                return f"no path from the start reaches {t!r}{extra}"
        if (isinstance(c, Binary) and c.op is Op.UNTIL and is_propositional(c.left)
                and is_propositional(c.right) and not evaluate(c.right, [w0])):
            through = g.mask(_and(c.left, inv))
            if not g.reachable(starts, through, g.mask(_and(c.right, inv))):
                return (f"every continuous path from the start to {c.right!r} leaves the set where "
                        f"{c.left!r} holds before arriving")
    return None
