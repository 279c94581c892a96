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
from .limits import MAX_DEPTH, MAX_NODES, FormulaTooLargeError, too_deep, too_large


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


def _measure(sf) -> tuple[int, int]:
    """Nodes and depth that :func:`from_spot` would build, computed on Spot's shared DAG
    (iteratively, no tree built): ``<->`` and ``xor`` double their operands."""
    spot = _spot()
    supported = {spot.op_ap, spot.op_tt, spot.op_ff, spot.op_Not, spot.op_X, spot.op_F, spot.op_G,
                 spot.op_And, spot.op_Or, spot.op_U, spot.op_Implies, spot.op_R, spot.op_W, spot.op_M,
                 spot.op_Equiv, spot.op_Xor}
    # kind -> ((constant nodes, copies of a, copies of b), extra depth)
    rewritten = {spot.op_Equiv: ((3, 2, 2), 1), spot.op_Xor: ((4, 2, 2), 2), spot.op_R: ((4, 1, 1), 2),
                 spot.op_W: ((3, 2, 1), 1), spot.op_M: ((2, 1, 2), 1)}
    memo: dict = {}
    stack = [sf]
    while stack:
        g = stack[-1]
        if g.kind() not in supported:
            raise ValueError(f"Spot operator {g.kindstr()} is not supported: only LTL operators are "
                             "(no SEREs, PSL or bounded operators beyond X[n], F[n..m], G[n..m])")
        kids = [g[i] for i in range(g.size())]
        todo = [c for c in kids if c not in memo]
        if todo:
            stack.extend(todo)
            continue
        stack.pop()
        sizes = [memo[c][0] for c in kids]
        depth = 1 + max((memo[c][1] for c in kids), default=0)
        k = g.kind()
        if k in (spot.op_And, spot.op_Or):
            n = len(kids) - 1 + sum(sizes)
            depth = len(kids) - 1 + max(memo[c][1] for c in kids)
        elif k in rewritten:  # exactly what _convert builds (see the rewritings there)
            (base, wa, wb), extra = rewritten[k]
            n = base + wa * sizes[0] + wb * sizes[1]
            depth += extra
        else:
            n = 1 + sum(sizes)
        memo[g] = (n, depth)
    return memo[sf]


def from_spot(sf, *, max_nodes: int = MAX_NODES, max_depth: int = MAX_DEPTH) -> Formula:
    """A ``spot.formula`` as our AST.  R, W, M, <->, xor are rewritten into
    the core grammar; n-ary ∧/∨ become left-nested binary nodes.  A result over
    ``max_nodes`` nodes or ``max_depth`` levels raises :class:`FormulaTooLargeError`
    before anything is built."""
    nodes, depth = _measure(sf)
    if nodes > max_nodes:
        raise FormulaTooLargeError(too_large(nodes, max_nodes))
    if depth > max_depth:
        raise FormulaTooLargeError(too_deep(max_depth))
    return _convert(sf)


def _convert(sf) -> Formula:
    spot = _spot()
    k = sf.kind()
    kids = [_convert(sf[i]) for i in range(sf.size())]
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
    if len(kids) != 2:
        raise ValueError(f"Spot operator {sf.kindstr()} is not supported: it is outside LTL "
                         "(SEREs, bounded or PSL operators)")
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
    raise ValueError(f"Spot operator {sf.kindstr()} is not supported: it is outside LTL "
                     "(SEREs, bounded or PSL operators)")


def parse_spot(text: str, *, max_nodes: int = MAX_NODES, max_depth: int = MAX_DEPTH) -> Formula:
    """A formula in Spot syntax (what the translator sends: ``F(a & Fb)``), else in our infix.

    Raises :class:`LTLSyntaxError` (positioned, from our parser, when Spot does not read
    it either), :class:`FormulaTooLargeError` past the bounds, and ``ValueError`` for Spot
    operators outside LTL.  Spot parses iteratively, so deep nesting is safe to hand it.
    """
    from .infix import parse_infix

    try:
        sf = _spot().formula(text)
    except SyntaxError:
        return parse_infix(text)  # our message has a position; raises LTLSyntaxError
    return from_spot(sf, max_nodes=max_nodes, max_depth=max_depth)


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
