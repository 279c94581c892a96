"""Evaluate a formula on a finite or lasso-shaped trace of AP valuations.

A trace is a sequence ``w = w_0 … w_{n-1}`` of sets of true atom names.

* **Lasso** (``loop_start = l``): ``w`` stands for the infinite word
  ``w_0 … w_{l-1} (w_l … w_{n-1})^ω``; position ``n-1`` is followed by ``l``.
  This is the standard LTL semantics, and the one the planner's bounded lasso
  encoding promises.
* **Finite** (``loop_start = None``): LTLf semantics — ``X φ`` is false at the
  last position, ``F``/``G``/``U`` range over the remaining suffix.

Temporal operators are computed as fixpoints over positions:
``F φ = μv. φ ∨ X v``, ``G φ = νv. φ ∧ X v``, ``φ U ψ = μv. ψ ∨ (φ ∧ X v)``.
On a lasso the fixpoints are found by backward sweeps until nothing changes
(two sweeps suffice; the loop is bounded by ``n + 1`` anyway).  Cost is
``O(|φ| · n)`` with ``|φ|`` the number of *distinct* nodes: a subformula shared several
times (as negation normal form shares them) is evaluated once.  This module is deliberately independent of Spot and of the
planner's encoding so it can check both.
"""

from __future__ import annotations

from typing import Collection, Optional, Sequence

from .ast import Atom, Binary, Constant, Formula, Unary
from .dag import dag_nodes
from .grammar import Op

Trace = Sequence[Collection[str]]


def evaluate(formula: Formula, trace: Trace, loop_start: Optional[int] = None) -> bool:
    """Truth of ``formula`` at position 0 of ``trace``."""
    return evaluate_positions(formula, trace, loop_start)[0]


def evaluate_positions(
    formula: Formula, trace: Trace, loop_start: Optional[int] = None
) -> list[bool]:
    """Truth of ``formula`` at every position of ``trace`` (length ``n`` list)."""
    n = len(trace)
    if n == 0:
        raise ValueError("cannot evaluate a formula on an empty trace")
    if loop_start is not None and not 0 <= loop_start < n:
        raise ValueError(f"loop_start {loop_start} outside the trace of length {n}")
    sets = [frozenset(step) for step in trace]
    succ = [i + 1 for i in range(n - 1)] + [loop_start]  # None ends a finite trace
    return _eval(formula, sets, succ)


def _eval(f: Formula, sets: list[frozenset], succ: list[Optional[int]]) -> list[bool]:
    """Truth at every position of every distinct node of ``f``, children first: each shared
    subformula is evaluated once (memo by node identity, :mod:`.dag`), so the cost is
    ``O(DAG size · n)`` even where a tree walk would be exponential."""
    val: dict[int, list[bool]] = {}
    for g in dag_nodes(f):
        val[id(g)] = _node(g, val, sets, succ)
    return val[id(f)]


def _node(f: Formula, val: dict, sets: list[frozenset], succ: list[Optional[int]]) -> list[bool]:
    n = len(sets)
    if isinstance(f, Atom):
        return [f.name in s for s in sets]
    if isinstance(f, Constant):
        return [f.value] * n
    if isinstance(f, Unary):
        a = val[id(f.operand)]
        if f.op is Op.NOT:
            return [not x for x in a]
        if f.op is Op.NEXT:
            return [a[j] if j is not None else False for j in succ]
        if f.op is Op.FINALLY:
            return _fixpoint(lambda i, nxt: a[i] or nxt, succ, least=True)
        if f.op is Op.GLOBALLY:
            return _fixpoint(lambda i, nxt: a[i] and nxt, succ, least=False)
    if isinstance(f, Binary):
        a = val[id(f.left)]
        b = val[id(f.right)]
        if f.op is Op.AND:
            return [x and y for x, y in zip(a, b)]
        if f.op is Op.OR:
            return [x or y for x, y in zip(a, b)]
        if f.op is Op.IMPLIES:
            return [(not x) or y for x, y in zip(a, b)]
        if f.op is Op.UNTIL:
            return _fixpoint(lambda i, nxt: b[i] or (a[i] and nxt), succ, least=True)
    raise TypeError(f"not a formula: {f!r}")


def _fixpoint(step, succ: list[Optional[int]], *, least: bool) -> list[bool]:
    """Solve ``v[i] = step(i, v[succ(i)])`` by backward sweeps.

    Past the end of a finite trace ``v`` reads as false for μ (nothing more to
    find) and true for ν (nothing left to violate), which gives LTLf's F/G/U.
    """
    n = len(succ)
    v = [not least] * n
    beyond = not least
    for _ in range(n + 1):
        changed = False
        for i in range(n - 1, -1, -1):
            j = succ[i]
            new = step(i, v[j] if j is not None else beyond)
            if new != v[i]:
                v[i] = new
                changed = True
        if not changed:
            break
    return v
