"""Formula walks that visit each *shared* node once: linear in the formula's DAG size.

Formulas are frozen dataclasses that compare and hash structurally, and nothing stops a
rewrite from sharing one subformula several times (negation normal form shares ``¬b``
three times per negated ``U``: ``¬(a U b) = G ¬b ∨ (¬b U (¬a ∧ ¬b))``).  A tree walk of
such a formula is exponential in its nesting, and so is hashing it (a dataclass hash is
not cached: it hashes the whole tree below), so these walks key their memos on node
*identity* (``id``), never on the formula's value, and run without recursion.  The memo
holds the nodes themselves, so no id is reused while a walk runs.
"""

from __future__ import annotations

from typing import Callable, Optional, TypeVar

from .ast import Atom, Binary, Formula, Unary
from .grammar import Op
from .limits import FormulaTooLargeError, too_large

T = TypeVar("T")


def _kids(f: Formula) -> tuple:
    if isinstance(f, Unary):
        return (f.operand,)
    if isinstance(f, Binary):
        return (f.left, f.right)
    return ()


def dag_nodes(f: Formula) -> list[Formula]:
    """The distinct nodes of ``f`` (by identity), children before parents; iterative."""
    seen: set[int] = set()
    out: list[Formula] = []
    stack: list[tuple[Formula, bool]] = [(f, False)]
    while stack:
        g, expanded = stack.pop()
        if expanded:
            out.append(g)
            continue
        if id(g) in seen:
            continue
        seen.add(id(g))
        stack.append((g, True))
        for c in reversed(_kids(g)):
            if id(c) not in seen:
                stack.append((c, False))
    return out


def fold(f: Formula, fn: Callable[[Formula, tuple], T]) -> T:
    """``fn(node, results of its children)`` bottom-up, once per distinct node; the root's result."""
    memo: dict[int, T] = {}
    for g in dag_nodes(f):
        memo[id(g)] = fn(g, tuple(memo[id(c)] for c in _kids(g)))
    return memo[id(f)]


def dag_size(f: Formula) -> int:
    """Number of distinct nodes (by identity)."""
    return len(dag_nodes(f))


def tree_size(f: Formula, limit: Optional[int] = None) -> int:
    """Number of nodes of ``f`` written out as a tree (what :func:`.ast.size` counts), computed on
    the DAG; counting stops early (returning a number above ``limit``) once it passes ``limit``."""
    cap = None if limit is None else limit + 1
    return fold(f, lambda g, ks: 1 + sum(ks) if cap is None else min(cap, 1 + sum(ks)))


def check_size(f: Formula, limit: int) -> None:
    """FormulaTooLargeError when ``f`` has more than ``limit`` tree nodes."""
    n = tree_size(f, limit)
    if n > limit:
        raise FormulaTooLargeError(too_large(n, limit).replace(f"{n} nodes", f"more than {limit} nodes"))


def dag_atoms(f: Formula) -> frozenset[str]:
    """Names of the atoms of ``f``."""
    return frozenset(g.name for g in dag_nodes(f) if isinstance(g, Atom))


def has_op(f: Formula, op: Op) -> bool:
    """Whether some node of ``f`` has operator ``op``."""
    return any(getattr(g, "op", None) is op for g in dag_nodes(f))
