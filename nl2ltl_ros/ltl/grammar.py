"""The one LTL grammar of the project.

    φ ::= p | true | false | ¬φ | X φ | F φ | G φ | φ ∧ φ | φ ∨ φ | φ U φ | φ → φ

The paper's grammar (AP, ¬, ∧, ∨, G, F, U) plus X, the constants and →.  Every
surface syntax (infix/Spot, prefix, canonical English-like form), the
back-translator and the grammar-constrained decoder read their operator
symbols, words, arities and precedences from the table below, so adding an
operator is a change to this file only.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass


class Op(enum.Enum):
    """LTL operators.  The value is the operator's default canonical word."""

    NOT = "not"
    NEXT = "next"
    FINALLY = "finally"
    GLOBALLY = "globally"
    AND = "and"
    OR = "or"
    UNTIL = "until"
    IMPLIES = "implies"

    @property
    def arity(self) -> int:
        return OP_SPECS[self].arity

    @property
    def is_temporal(self) -> bool:
        return self in (Op.NEXT, Op.FINALLY, Op.GLOBALLY, Op.UNTIL)


@dataclass(frozen=True)
class OpSpec:
    """How one operator is written in each syntax.

    ``infix`` lists accepted infix symbols, the first one is printed.
    ``prefix`` lists accepted prefix-notation tokens, the first one is printed.
    ``precedence``: larger binds tighter (unary operators bind tightest).
    ``right_assoc``: how a chain ``a op b op c`` groups when parsing infix.
    """

    arity: int
    infix: tuple[str, ...]
    prefix: tuple[str, ...]
    precedence: int
    right_assoc: bool = False


OP_SPECS: dict[Op, OpSpec] = {
    Op.NOT: OpSpec(1, ("!", "~"), ("!", "~"), 5),
    Op.NEXT: OpSpec(1, ("X",), ("X",), 5),
    Op.FINALLY: OpSpec(1, ("F", "<>"), ("F",), 5),
    Op.GLOBALLY: OpSpec(1, ("G", "[]"), ("G",), 5),
    Op.UNTIL: OpSpec(2, ("U",), ("U",), 4, right_assoc=True),
    Op.AND: OpSpec(2, ("&", "&&", "/\\"), ("&",), 3),
    Op.OR: OpSpec(2, ("|", "||", "\\/"), ("|",), 2),
    Op.IMPLIES: OpSpec(2, ("->", "=>"), ("->", "i"), 1, right_assoc=True),
}

UNARY_OPS: tuple[Op, ...] = tuple(op for op, s in OP_SPECS.items() if s.arity == 1)
BINARY_OPS: tuple[Op, ...] = tuple(op for op, s in OP_SPECS.items() if s.arity == 2)

#: Spellings of the constants accepted by the infix and prefix parsers.
TRUE_SPELLINGS = ("true", "True", "1")
FALSE_SPELLINGS = ("false", "False", "0")

#: Punctuation of the canonical form.
OPEN, CLOSE, COMMA = "(", ")", ","

#: Default canonical words of the constants (a domain may override them).
DEFAULT_CONSTANT_WORDS = {True: "true", False: "false"}


def infix_symbol_table() -> dict[str, Op]:
    """Every accepted infix spelling → operator."""
    return {sym: op for op, spec in OP_SPECS.items() for sym in spec.infix}


def prefix_symbol_table() -> dict[str, Op]:
    """Every accepted prefix-notation token → operator."""
    return {sym: op for op, spec in OP_SPECS.items() for sym in spec.prefix}
