"""Recognise the task idioms of robot LTL ("visit a, then b", "avoid a until b", …).

A :class:`Frame` is a named pattern over the AST with its argument atoms bound
to roles ``a``, ``b``, ``c``; :mod:`.phrasebook` holds the English ways of
saying each frame.  Matching is purely structural (operators from
:mod:`nl2ltl_ros.ltl.grammar`), so it works for any domain, and a formula that
no frame matches is left to the compositional back-translator.

``swaps`` lists role pairs whose mention order may be exchanged because the
operator between them is commutative (∨ in "a or b, then c"); the exchanged
formula is what the row is labelled with when it is in the domain's formula set,
so mention order and label order stay consistent as in the human data.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Optional

from ..ltl.ast import Atom, Binary, Formula, Unary
from ..ltl.grammar import Op


@dataclass(frozen=True)
class Frame:
    kind: str
    roles: dict[str, str]  # role → atom name
    swaps: tuple[tuple[str, str], ...] = field(default=())


def _atom(f: Formula) -> Optional[str]:
    return f.name if isinstance(f, Atom) else None


def _neg_atom(f: Formula) -> Optional[str]:
    if isinstance(f, Unary) and f.op is Op.NOT:
        return _atom(f.operand)
    return None


def _unary(f: Formula, op: Op) -> Optional[Formula]:
    return f.operand if isinstance(f, Unary) and f.op is op else None


def _binary(f: Formula, op: Op) -> Optional[tuple[Formula, Formula]]:
    return (f.left, f.right) if isinstance(f, Binary) and f.op is op else None


def sequence_atoms(f: Formula) -> Optional[list[str]]:
    """``F(a1 & F(a2 & … F an))`` → ``[a1, …, an]`` (n ≥ 1), else None."""
    inner = _unary(f, Op.FINALLY)
    if inner is None:
        return None
    if _atom(inner):
        return [inner.name]
    pair = _binary(inner, Op.AND)
    if pair is None or _atom(pair[0]) is None:
        return None
    rest = sequence_atoms(pair[1])
    return None if rest is None else [pair[0].name] + rest


def match_frame(f: Formula) -> Optional[Frame]:
    """The idiom ``f`` is an instance of, or None."""
    seq = sequence_atoms(f)
    if seq is not None:
        if len(seq) == 1:
            return Frame("visit", {"a": seq[0]})
        if len(seq) == 2:
            return Frame("sequence", {"a": seq[0], "b": seq[1]})
        return Frame("chain", {f"a{i}": name for i, name in enumerate(seq)})

    inner = _unary(f, Op.FINALLY)
    if inner is not None and (pair := _binary(inner, Op.AND)):
        left, right = pair
        # F(a & !b) / F(!b & a): reach a at a moment outside b
        if _atom(left) and _neg_atom(right):
            return Frame("visit_while_not", {"a": left.name, "b": _neg_atom(right)})
        if _neg_atom(left) and _atom(right):
            return Frame("visit_while_not", {"a": right.name, "b": _neg_atom(left)})
        # F((a | b) & F c)
        either = _binary(left, Op.OR)
        last = _unary(right, Op.FINALLY)
        if either and _atom(either[0]) and _atom(either[1]) and last is not None and _atom(last):
            return Frame("either_then", {"a": either[0].name, "b": either[1].name, "c": last.name},
                         swaps=(("a", "b"),))

    if (pair := _binary(f, Op.AND)):
        for visit, other in (pair, pair[::-1]):
            target = _atom(_unary(visit, Op.FINALLY)) if _unary(visit, Op.FINALLY) else None
            glob = _unary(other, Op.GLOBALLY)
            if target is None or glob is None:
                continue
            if _neg_atom(glob):
                return Frame("visit_avoid_always", {"a": target, "b": _neg_atom(glob)})
            if _atom(glob):
                return Frame("visit_within", {"a": target, "b": glob.name})

    if (pair := _binary(f, Op.UNTIL)):
        if _neg_atom(pair[0]) and _atom(pair[1]):
            return Frame("avoid_until", {"a": _neg_atom(pair[0]), "b": pair[1].name})
        if _atom(pair[0]) and _atom(pair[1]):
            return Frame("stay_until", {"a": pair[0].name, "b": pair[1].name})

    glob = _unary(f, Op.GLOBALLY)
    if glob is not None:
        if _neg_atom(glob):
            return Frame("never", {"a": _neg_atom(glob)})
        if _atom(glob):
            return Frame("always_in", {"a": glob.name})
        again = _unary(glob, Op.FINALLY)
        if again is not None and _atom(again):
            return Frame("repeatedly", {"a": again.name})
    return None
