"""Prefix (Polish) notation, as in Cleanup World and Pick-and-place: ``F & B F C``.

Tokens are separated by white space.  Operators are ``! X F G & | U ->``
(:data:`~.grammar.OP_SPECS`); every other token is an atom.  A domain gives a
``letter → atom name`` map; **its letters shadow operator tokens** — Cleanup
names an AP ``X``, so in Cleanup's prefix syntax ``X`` is that AP and the next
operator can only be written in infix.
"""

from __future__ import annotations

from typing import Mapping, Optional

from .ast import Atom, Binary, Constant, Formula, Unary
from .errors import LTLSyntaxError
from .limits import MAX_DEPTH, too_deep
from .grammar import FALSE_SPELLINGS, OP_SPECS, TRUE_SPELLINGS, prefix_symbol_table

_SYMBOLS = prefix_symbol_table()


def tokenize_words(text: str) -> list[tuple[str, int]]:
    """White-space separated tokens with their character offsets."""
    out, i, n = [], 0, len(text)
    while i < n:
        if text[i].isspace():
            i += 1
            continue
        j = i
        while j < n and not text[j].isspace():
            j += 1
        out.append((text[i:j], i))
        i = j
    return out


def parse_prefix(text: str, letters: Optional[Mapping[str, str]] = None, *, strict: bool = False) -> Formula:
    """Parse prefix notation.

    ``letters`` maps tokens to atom names (a domain's letters).  With
    ``strict``, a token that is neither an operator nor a known letter is an
    error; otherwise it is an atom of that name.
    """
    letters = dict(letters or {})
    toks = tokenize_words(text)
    if not toks:
        raise LTLSyntaxError("empty formula", text, 0, syntax="prefix")
    pos = 0

    def node(depth: int = 1) -> Formula:
        nonlocal pos
        if depth > MAX_DEPTH:
            raise LTLSyntaxError(too_deep(MAX_DEPTH), text, toks[min(pos, len(toks) - 1)][1], syntax="prefix")
        if pos >= len(toks):
            raise LTLSyntaxError("unexpected end of formula, expected an operand", text, len(text), syntax="prefix")
        tok, at = toks[pos]
        pos += 1
        if tok in letters:
            return Atom(letters[tok])
        op = _SYMBOLS.get(tok)
        if op is not None:
            if OP_SPECS[op].arity == 1:
                return Unary(op, node(depth + 1))
            left = node(depth + 1)
            return Binary(op, left, node(depth + 1))
        if tok in TRUE_SPELLINGS:
            return Constant(True)
        if tok in FALSE_SPELLINGS:
            return Constant(False)
        if strict or tok in ("(", ")", ","):
            raise LTLSyntaxError(f"unknown token {tok!r}", text, at, syntax="prefix")
        return Atom(tok)

    f = node()
    if pos < len(toks):
        tok, at = toks[pos]
        raise LTLSyntaxError(f"unexpected {tok!r} after a complete formula", text, at, syntax="prefix")
    return f


def print_prefix(f: Formula, letters: Optional[Mapping[str, str]] = None) -> str:
    """Print prefix notation; ``letters`` maps atom names back to tokens."""
    to_letter = dict(letters or {})
    shadowed = set(to_letter.values())
    out: list[str] = []

    def walk(g: Formula) -> None:
        if isinstance(g, Atom):
            if g.name not in to_letter and (g.name in _SYMBOLS or any(c.isspace() for c in g.name)):
                raise ValueError(f"atom {g.name!r} has no prefix-notation token")
            out.append(to_letter.get(g.name, g.name))
        elif isinstance(g, Constant):
            out.append("true" if g.value else "false")
        else:
            tok = OP_SPECS[g.op].prefix[0]
            if tok in shadowed:
                raise ValueError(f"this domain uses {tok!r} as an atom letter; {g.op.value} cannot be written in its prefix syntax")
            out.append(tok)
            for c in (g.operand,) if isinstance(g, Unary) else (g.left, g.right):
                walk(c)

    walk(f)
    return " ".join(out)
