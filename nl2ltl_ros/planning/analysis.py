"""Syntactic facts about a formula that the encoding uses.

* :func:`polarity`: the sign of every atom occurrence (flipped under ``¬`` and
  the left side of ``→``; ``U``, ``F``, ``G``, ``X``, ``∧``, ``∨`` are monotone).
  An atom that occurs only positively needs only ``z = 1 ⇒ inside``; only
  negatively, only ``z = 0 ⇒ outside``.
* :func:`needs_steps`: whether the open steps between knots matter.
"""

from __future__ import annotations

from ..ltl.ast import Atom, Binary, Formula, Unary, subformulas
from ..ltl.grammar import Op


def polarity(f: Formula, sign: int = 1, out=None) -> dict:
    """Atom name → set of signs (+1 positive, −1 under an odd number of negations)."""
    out = {} if out is None else out
    if isinstance(f, Atom):
        out.setdefault(f.name, set()).add(sign)
    elif isinstance(f, Unary):
        polarity(f.operand, -sign if f.op is Op.NOT else sign, out)
    elif isinstance(f, Binary):
        polarity(f.left, -sign if f.op is Op.IMPLIES else sign, out)
        polarity(f.right, sign, out)
    return out


def _temporal(f: Formula) -> bool:
    return any(isinstance(g, (Unary, Binary)) and g.op.is_temporal for g in subformulas(f))


def needs_steps(f: Formula) -> bool:
    """Whether the open steps between knots can change the truth of ``f``.

    A step's valuation ``m_k`` is, atom by atom in the direction of its polarity,
    no better than either adjacent knot.  So for formulas built from
    propositional parts with ``F``, ``∧``, ``∨`` only, a witness on a step is
    never better than the knot before it, and the knots decide.  ``G``, ``U`` and
    negated temporal parts can be broken on a step; ``X`` counts positions, so
    formulas with ``X`` are kept on the knots (and checked there)."""
    subs = list(subformulas(f))
    if any(isinstance(g, Unary) and g.op is Op.NEXT for g in subs):
        return False
    for g in subs:
        if isinstance(g, Unary) and g.op is Op.GLOBALLY or isinstance(g, Binary) and g.op is Op.UNTIL:
            return True
        if isinstance(g, Unary) and g.op is Op.NOT and _temporal(g.operand):
            return True
        if isinstance(g, Binary) and g.op is Op.IMPLIES and _temporal(g.left):
            return True
    return False
