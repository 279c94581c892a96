"""Cheap geometric pre-checks that prove some requests unsatisfiable without a MILP.

1. **Start progression.**  The start fixes the AP valuation ``w_0``.  LTL
   progression (Bacchus & Kabanza) rewrites φ into what the rest of the trace
   must satisfy: ``prog(p) = [p ∈ w_0]``, ``prog(F a) = prog(a) ∨ X F a``,
   ``prog(G a) = prog(a) ∧ X G a``, ``prog(a U b) = prog(b) ∨ (prog(a) ∧ X(a U b))``,
   ``prog(X a) = X a``, with constant folding.  If it folds to ``false`` no
   trace starting at the start position satisfies φ.
2. **Realizability.**  For top-level conjuncts ``G β`` (β propositional) the
   invariant ``I = ∧β``, and for each propositional target ``χ`` that a
   top-level ``F`` needs (``F χ``, or the propositional conjuncts of ``F(χ ∧ …)``,
   recursively; also ``b`` of a top-level ``a U b``), some point of the map must satisfy ``χ ∧ I`` with margin.  With
   axis-aligned boxes this is exact: every valuation a point can have (ε away
   from all faces) is the valuation of the centre of some cell of the grid
   spanned by all box coordinates, so only those centres are tested.
"""

from __future__ import annotations

from itertools import product
from typing import Optional

import numpy as np

from ..ltl.ast import TRUE, FALSE, Atom, Binary, Constant, Formula, Unary, And, Or, atoms, children
from ..ltl.grammar import Op
from ..ltl.trace import evaluate
from .world import World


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


def cell_valuations(world: World, margin: float, names=None) -> Optional[list[frozenset]]:
    """Distinct valuations of the regions ``names`` (default all) realizable ε-robustly
    in the free map; None unless those regions and the obstacles are all boxes."""
    names = list(world.regions) if names is None else sorted(names)
    regions = [world.regions[n] for n in names] + list(world.obstacles)
    if not all(r.is_box for r in regions):
        return None
    boxes = [r.box for r in regions]
    axes = []
    for i in range(3):
        cuts = {world.lower[i], world.upper[i]}
        cuts |= {float(np.clip(b[j][i], world.lower[i], world.upper[i])) for b in boxes for j in (0, 1)}
        c = np.array(sorted(cuts))
        mids = 0.5 * (c[1:] + c[:-1])
        axes.append(mids[np.diff(c) > 2 * margin])
    pts = np.array(list(product(*axes)))
    if len(pts) == 0:
        return []
    free = np.ones(len(pts), bool)
    for o in world.obstacles:
        free &= ~o.contains(pts)
    sub = World(world.name, world.lower, world.upper, {n: world.regions[n] for n in names})
    return sorted(set(sub.valuations(pts[free])), key=sorted)


def unsatisfiable_reason(formula: Formula, world: World, start_pos: np.ndarray, margin: float) -> Optional[str]:
    """A human-readable proof of unsatisfiability, or None when none was found."""
    w0 = world.valuation(start_pos)
    if progress(formula, w0) == FALSE:
        where = ", ".join(sorted(w0)) or "no region"
        return (f"cannot hold at the start {np.round(start_pos, 3).tolist()} (in {where}): "
                f"the formula already fails at step 0")
    vals = cell_valuations(world, margin, atoms(formula))
    if vals is None:
        return None
    inv = _conj([c.operand for c in conjuncts(formula)
                 if isinstance(c, Unary) and c.op is Op.GLOBALLY and is_propositional(c.operand)])
    if not any(evaluate(inv, [v]) for v in vals):
        return f"no point of world {world.name} satisfies the invariant {inv!r}"
    for c in conjuncts(formula):
        targets = []
        if isinstance(c, Unary) and c.op is Op.FINALLY:
            targets = _targets(c.operand)
        elif isinstance(c, Binary) and c.op is Op.UNTIL:
            targets = _targets(c.right)
        for t in targets:
            if not any(evaluate(_and(t, inv), [v]) for v in vals):
                extra = f" while {inv!r} always holds" if inv != TRUE else ""
                return f"no point of world {world.name} satisfies {t!r}{extra}"
    return None
