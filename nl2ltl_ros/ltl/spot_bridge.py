"""Conversion to and from Spot formulas, and semantic equivalence.

Spot reserves upper-case letters (``F G X U R W M``) that Cleanup and Pick use
as AP letters; atoms are therefore always handed to Spot double-quoted, and for
equivalence checks renamed to ``p0, p1, …`` first, so any AP name is safe.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Mapping

from .ast import FALSE, TRUE, Atom, Binary, Constant, Formula, Unary, atoms, rename_atoms
from .grammar import Op


def _spot():
    import spot  # deferred: keeps `import nl2ltl_ros.ltl` light

    return spot


def _quoted(f: Formula) -> str:
    if isinstance(f, Atom):
        return '"' + f.name.replace('"', "") + '"'
    if isinstance(f, Constant):
        return "1" if f.value else "0"
    if isinstance(f, Unary):
        sym = {Op.NOT: "!", Op.NEXT: "X", Op.FINALLY: "F", Op.GLOBALLY: "G"}[f.op]
        return f"{sym}({_quoted(f.operand)})"
    sym = {Op.AND: "&", Op.OR: "|", Op.UNTIL: "U", Op.IMPLIES: "->"}[f.op]
    return f"({_quoted(f.left)}) {sym} ({_quoted(f.right)})"


def to_spot(f: Formula):
    """The formula as a ``spot.formula`` (AP names kept)."""
    return _spot().formula(_quoted(f))


def to_spot_string(f: Formula) -> str:
    """Spot syntax that Spot and our infix parser read alike, e.g.
    ``F(blue_room & F(green_room))`` (Spot's own ``str()`` would write
    ``Fgreen_room``, which only a reader that knows the APs can split)."""
    from .infix import SPOT_STYLE, print_infix

    return print_infix(f, SPOT_STYLE)


def from_spot(sf) -> Formula:
    """A ``spot.formula`` as our AST.  R, W, M, <->, xor are rewritten into
    the core grammar; n-ary ∧/∨ become left-nested binary nodes."""
    spot = _spot()
    k = sf.kind()
    kids = [from_spot(sf[i]) for i in range(sf.size())]
    if k == spot.op_ap:
        return Atom(sf.ap_name())
    if k == spot.op_tt:
        return TRUE
    if k == spot.op_ff:
        return FALSE
    unary = {spot.op_Not: Op.NOT, spot.op_X: Op.NEXT, spot.op_F: Op.FINALLY, spot.op_G: Op.GLOBALLY}
    if k in unary:
        return Unary(unary[k], kids[0])
    if k in (spot.op_And, spot.op_Or):
        op = Op.AND if k == spot.op_And else Op.OR
        out = kids[0]
        for c in kids[1:]:
            out = Binary(op, out, c)
        return out
    if k == spot.op_U:
        return Binary(Op.UNTIL, *kids)
    if k == spot.op_Implies:
        return Binary(Op.IMPLIES, *kids)
    a, b = kids
    neg = lambda g: Unary(Op.NOT, g)  # noqa: E731
    if k == spot.op_R:
        return neg(Binary(Op.UNTIL, neg(a), neg(b)))
    if k == spot.op_W:
        return Binary(Op.OR, Binary(Op.UNTIL, a, b), Unary(Op.GLOBALLY, a))
    if k == spot.op_M:
        return Binary(Op.UNTIL, b, Binary(Op.AND, a, b))
    if k == spot.op_Equiv:
        return Binary(Op.AND, Binary(Op.IMPLIES, a, b), Binary(Op.IMPLIES, b, a))
    if k == spot.op_Xor:
        return neg(Binary(Op.AND, Binary(Op.IMPLIES, a, b), Binary(Op.IMPLIES, b, a)))
    raise ValueError(f"Spot operator {sf.kindstr()} is outside the LTL grammar")


def _safe_names(*fs: Formula) -> Mapping[str, str]:
    names = sorted(set().union(*(atoms(f) for f in fs)))
    return {n: f"p{i}" for i, n in enumerate(names)}


def equivalent(f: Formula, g: Formula) -> bool:
    """Semantic (infinite-trace LTL) equivalence, decided by Spot."""
    if f == g:
        return True
    ren = _safe_names(f, g)
    return _equivalent_cached(_quoted(rename_atoms(f, ren)), _quoted(rename_atoms(g, ren)))


@lru_cache(maxsize=4096)
def _equivalent_cached(a: str, b: str) -> bool:
    spot = _spot()
    return bool(spot.are_equivalent(spot.formula(a), spot.formula(b)))
