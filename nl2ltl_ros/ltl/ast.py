"""Immutable LTL formula values.

A formula is one of four frozen node types: :class:`Atom`, :class:`Constant`,
:class:`Unary` and :class:`Binary` (operators from :mod:`.grammar`).  Nodes
compare and hash structurally, so formulas can be dictionary keys and set
members, and "exact match" of two translations is plain ``==``.

The shorthand constructors (``F(a)``, ``And(a, b)``, …) read like the maths::

    >>> from nl2ltl_ros.ltl.ast import Atom, F, And
    >>> F(And(Atom("blue_room"), F(Atom("green_room"))))
    F(blue_room & F(green_room))
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Iterator, Mapping, Union

from .grammar import OP_SPECS, Op


@dataclass(frozen=True, slots=True)
class Atom:
    """An atomic proposition, identified by its domain name (e.g. ``blue_room``)."""

    name: str

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ValueError(f"atom name must be a non-empty string, got {self.name!r}")

    def __repr__(self) -> str:
        return self.name


@dataclass(frozen=True, slots=True)
class Constant:
    """``true`` or ``false``."""

    value: bool

    def __repr__(self) -> str:
        return "true" if self.value else "false"


@dataclass(frozen=True, slots=True)
class Unary:
    """``op operand`` for a unary operator (¬, X, F, G)."""

    op: Op
    operand: "Formula"

    def __post_init__(self) -> None:
        if OP_SPECS[self.op].arity != 1:
            raise ValueError(f"{self.op.name} is not a unary operator")

    def __repr__(self) -> str:
        return f"{OP_SPECS[self.op].infix[0]}({self.operand!r})"


@dataclass(frozen=True, slots=True)
class Binary:
    """``left op right`` for a binary operator (∧, ∨, U, →)."""

    op: Op
    left: "Formula"
    right: "Formula"

    def __post_init__(self) -> None:
        if OP_SPECS[self.op].arity != 2:
            raise ValueError(f"{self.op.name} is not a binary operator")

    def __repr__(self) -> str:
        left = repr(self.left) if not isinstance(self.left, Binary) else f"({self.left!r})"
        right = repr(self.right) if not isinstance(self.right, Binary) else f"({self.right!r})"
        return f"{left} {OP_SPECS[self.op].infix[0]} {right}"


Formula = Union[Atom, Constant, Unary, Binary]
FORMULA_TYPES = (Atom, Constant, Unary, Binary)

TRUE = Constant(True)
FALSE = Constant(False)


def Not(f: Formula) -> Unary:  # noqa: N802 - reads as the operator
    return Unary(Op.NOT, f)


def X(f: Formula) -> Unary:  # noqa: N802
    return Unary(Op.NEXT, f)


def F(f: Formula) -> Unary:  # noqa: N802
    return Unary(Op.FINALLY, f)


def G(f: Formula) -> Unary:  # noqa: N802
    return Unary(Op.GLOBALLY, f)


def And(a: Formula, b: Formula) -> Binary:  # noqa: N802
    return Binary(Op.AND, a, b)


def Or(a: Formula, b: Formula) -> Binary:  # noqa: N802
    return Binary(Op.OR, a, b)


def Until(a: Formula, b: Formula) -> Binary:  # noqa: N802
    return Binary(Op.UNTIL, a, b)


def Implies(a: Formula, b: Formula) -> Binary:  # noqa: N802
    return Binary(Op.IMPLIES, a, b)


def children(f: Formula) -> tuple[Formula, ...]:
    if isinstance(f, Unary):
        return (f.operand,)
    if isinstance(f, Binary):
        return (f.left, f.right)
    return ()


def subformulas(f: Formula) -> Iterator[Formula]:
    """All subformulas in post-order (children before parents), duplicates kept."""
    for c in children(f):
        yield from subformulas(c)
    yield f


def atoms(f: Formula) -> frozenset[str]:
    """Names of the atomic propositions that occur in ``f``."""
    return frozenset(g.name for g in subformulas(f) if isinstance(g, Atom))


def size(f: Formula) -> int:
    """Number of nodes."""
    return sum(1 for _ in subformulas(f))


def depth(f: Formula) -> int:
    """Height of the parse tree (an atom has depth 1)."""
    return 1 + max((depth(c) for c in children(f)), default=0)


def transform(f: Formula, fn: Callable[[Formula], Formula]) -> Formula:
    """Rebuild ``f`` bottom-up, applying ``fn`` to every rebuilt node."""
    if isinstance(f, Unary):
        return fn(Unary(f.op, transform(f.operand, fn)))
    if isinstance(f, Binary):
        return fn(Binary(f.op, transform(f.left, fn), transform(f.right, fn)))
    return fn(f)


def substitute(f: Formula, mapping: Mapping[str, Formula]) -> Formula:
    """Replace atoms by name (used to fill structure templates with APs)."""
    return transform(f, lambda g: mapping.get(g.name, g) if isinstance(g, Atom) else g)


def rename_atoms(f: Formula, mapping: Mapping[str, str]) -> Formula:
    """Rename atoms; names missing from ``mapping`` are kept."""
    return transform(f, lambda g: Atom(mapping.get(g.name, g.name)) if isinstance(g, Atom) else g)


def ac_key(f: Formula) -> tuple:
    """A hashable key equal for formulas that differ only by the order, grouping or repetition of
    the operands of ``∧`` and ``∨`` (``a | b`` and ``b | a``; ``(a & b) & c`` and ``c & (b & a)``).

    Why: such formulas mean the same, and a translator whose beams split their mass between two
    operand orders is sure of the meaning, not unsure of it.  Only these laws (commutativity,
    associativity, idempotence), so the key is cheap and never joins two different meanings;
    other equivalences are Spot's job (:func:`.spot_bridge.equivalent`)."""
    if isinstance(f, Binary) and f.op in (Op.AND, Op.OR):
        operands: list = []
        stack = [f]
        while stack:  # flatten the chain of this operator, left to right
            g = stack.pop()
            if isinstance(g, Binary) and g.op is f.op:
                stack += [g.right, g.left]
            else:
                operands.append(ac_key(g))
        return (f.op.value, tuple(sorted(set(operands), key=repr)))
    if isinstance(f, Binary):
        return (f.op.value, ac_key(f.left), ac_key(f.right))
    if isinstance(f, Unary):
        return (f.op.value, ac_key(f.operand))
    return (repr(f),)
