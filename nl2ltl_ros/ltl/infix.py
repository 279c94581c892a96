"""Infix syntax (Spot-like): ``F ( blue_room & F ( green_room ) )``.

Grammar (precedence from :data:`~.grammar.OP_SPECS`, tightest first):
unary ``! ~ X F G`` (also ``<>``, ``[]``), then ``U`` (right-assoc), ``&``,
``|``, ``->`` (right-assoc).  Atoms are identifiers ``[A-Za-z_][A-Za-z0-9_]*``
or double-quoted strings (Spot's way of naming an AP ``"X"``); ``true``/``1``
and ``false``/``0`` are the constants.  When the parser is told which atoms
exist, a Spot-style glued ``Fb`` or ``GFa`` is split into operators + atom.

The printer is driven by an :class:`InfixStyle`, which is how a domain file
states its dataset's bracket conventions (see ``config/domains/drone.yaml``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Collection, Mapping, Optional

from .ast import Atom, Binary, Constant, Formula, Unary
from .errors import LTLSyntaxError
from .grammar import FALSE_SPELLINGS, OP_SPECS, TRUE_SPELLINGS, Op, infix_symbol_table
from .limits import MAX_DEPTH, too_deep

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")
_NUMBER = re.compile(r"[0-9]+")
_SYMBOLS = infix_symbol_table()
_PUNCT = sorted([s for s in _SYMBOLS if not s.isalpha()] + ["(", ")"], key=len, reverse=True)
_GLUABLE = {s: op for s, op in _SYMBOLS.items() if s.isalpha() and OP_SPECS[op].arity == 1}
RESERVED_WORDS = frozenset(s for s in _SYMBOLS if s.isalpha()) | set(TRUE_SPELLINGS) | set(FALSE_SPELLINGS)


@dataclass(frozen=True)
class InfixStyle:
    """Bracket and symbol conventions of an infix printer.

    ``bracket_unary_operand``: ``F ( a )`` rather than ``F a``.
    ``bare_negated_atom_under``: parents under which ``¬a`` prints as ``~ a``
    even when unary operands are bracketed (drone: ``F ( a & ~ b )``).
    ``bracket_atom_operands_of``: binary operators whose atom operands are
    bracketed (drone: ``~ ( a ) U ( b )``).
    ``spaced``: a space between every token; otherwise only around binary ops.
    """

    symbols: Mapping[Op, str] = field(default_factory=dict)
    bracket_unary_operand: bool = True
    bare_negated_atom_under: frozenset = frozenset()
    bracket_atom_operands_of: frozenset = frozenset()
    spaced: bool = True
    spot_safe_atoms: bool = False

    def symbol(self, op: Op) -> str:
        return self.symbols.get(op, OP_SPECS[op].infix[0])


#: Spot's syntax, written so that Spot and :func:`parse_infix` read it alike:
#: full brackets after unary operators and every atom that is not a plain
#: lower-case identifier double-quoted (Spot's own compact ``Fred_room`` is
#: ambiguous to any reader that does not know the APs).
SPOT_STYLE = InfixStyle(spaced=False, spot_safe_atoms=True)
_SPOT_PLAIN = re.compile(r"[a-z_][a-z0-9_]*")
_SPOT_KEYWORDS = frozenset({"true", "false", "xor"})


def _tokenize(text: str) -> list[tuple[str, str, int]]:
    """Tokens as (kind, value, position); kinds: punct, ident, quoted."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c.isspace():
            i += 1
            continue
        if c == '"':
            j = text.find('"', i + 1)
            if j < 0:
                raise LTLSyntaxError("unterminated quoted atom", text, i, syntax="infix")
            if j == i + 1:
                raise LTLSyntaxError("empty quoted atom", text, i, syntax="infix")
            out.append(("quoted", text[i + 1 : j], i))
            i = j + 1
            continue
        m = (_NUMBER if c.isdigit() else _IDENT).match(text, i)
        if m:
            out.append(("ident", m.group(), i))
            i = m.end()
            continue
        for p in _PUNCT:
            if text.startswith(p, i):
                out.append(("punct", p, i))
                i += len(p)
                break
        else:
            raise LTLSyntaxError(_unexpected(text, i), text, i, syntax="infix")
    return out


def _unexpected(text: str, i: int) -> str:
    """Why character ``i`` does not lex, naming Spot syntax that is valid there but not here."""
    c = text[i]
    if c == "[" and (text[i + 1 : i + 2].isdigit() or text[i + 1 : i + 2] in ("*", "=", ":", "-")):
        return ("bounded operators such as X[3] or F[1..3] (Spot syntax) are not supported here; "
                "write them out (X X X a) or send the formula in Spot syntax to the planner")
    if c in "{};":
        return "SERE operators such as {a;b}[]-> c (Spot syntax) are not supported: they are outside LTL"
    if text.startswith(("<->", "<=>"), i):
        return "'<->' (equivalence) is not supported by this parser; write (a -> b) & (b -> a)"
    if c == "^":
        return "'^' (xor) is not supported by this parser; write !((a -> b) & (b -> a))"
    return f"unexpected character {c!r}"


class _Parser:
    def __init__(self, text: str, known_atoms: Optional[Collection[str]]):
        self.text = text
        self.known = set(known_atoms) if known_atoms is not None else None
        self.toks = _tokenize(text)
        self.i = 0
        self.depth = 0

    def error(self, msg: str, pos: Optional[int] = None) -> LTLSyntaxError:
        if pos is None:
            pos = self.toks[self.i][2] if self.i < len(self.toks) else len(self.text)
        return LTLSyntaxError(msg, self.text, pos, syntax="infix")

    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else None

    def binary_op(self) -> Optional[Op]:
        t = self.peek()
        if t is None or t[0] == "quoted":
            return None
        op = _SYMBOLS.get(t[1])
        return op if op is not None and OP_SPECS[op].arity == 2 else None

    def parse(self) -> Formula:
        if not self.toks:
            raise self.error("empty formula")
        f = self.expr(0)
        if self.i < len(self.toks):
            raise self.error(f"unexpected {self.toks[self.i][1]!r} after a complete formula")
        return f

    def nested(self, parse, *args) -> Formula:
        """``parse(*args)`` one nesting level deeper (an error past MAX_DEPTH, never a RecursionError)."""
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.error(too_deep(MAX_DEPTH))
        f = parse(*args)
        self.depth -= 1
        return f

    def expr(self, min_prec: int) -> Formula:
        left = self.unary()
        while True:
            op = self.binary_op()
            if op is None or OP_SPECS[op].precedence < min_prec:
                return left
            self.i += 1
            spec = OP_SPECS[op]
            right = self.nested(self.expr, spec.precedence if spec.right_assoc else spec.precedence + 1)
            left = Binary(op, left, right)

    def unary(self) -> Formula:
        t = self.peek()
        if t is None:
            raise self.error("unexpected end of formula, expected an operand")
        kind, val, pos = t
        if kind == "quoted":
            self.i += 1
            return Atom(val)
        if val == "(":
            self.i += 1
            f = self.nested(self.expr, 0)
            t = self.peek()
            if t is None or t[1] != ")" or t[0] == "quoted":
                raise self.error(f"expected ')' to close '(' at position {pos}")
            self.i += 1
            return f
        op = _SYMBOLS.get(val)
        if op is not None:
            if OP_SPECS[op].arity != 1:
                raise self.error(f"binary operator {val!r} where an operand was expected")
            self.i += 1
            return Unary(op, self.nested(self.unary))
        if kind == "punct":
            raise self.error(f"unexpected {val!r}, expected an operand")
        self.i += 1
        if val in TRUE_SPELLINGS:
            return Constant(True)
        if val in FALSE_SPELLINGS:
            return Constant(False)
        if val[0].isdigit():
            raise self.error(f"{val!r} is not an atom or constant", pos)
        if len(val) > 1 and all(ch in _GLUABLE for ch in val) and (self.known is None or val not in self.known):
            self.depth += len(val) - 1  # each glued operator is a level
            f = self.nested(self.unary)  # Spot prints ``XX(0)``, ``GF(a)``: a run of unary operators
            self.depth -= len(val) - 1
            for ch in reversed(val):
                f = Unary(_GLUABLE[ch], f)
            return f
        return self.glued(val, pos)

    def glued(self, val: str, pos: int) -> Formula:
        """``GFa`` → G F a when ``a`` is a known atom and ``GFa`` is not."""
        if self.known is None or val in self.known:
            return Atom(val)
        ops, k = [], 0
        while k < len(val) - 1 and val[k] in _GLUABLE:
            ops.append(_GLUABLE[val[k]])
            k += 1
            if val[k:] in self.known:
                if self.depth + len(ops) > MAX_DEPTH:
                    raise self.error(too_deep(MAX_DEPTH), pos)
                f: Formula = Atom(val[k:])
                for op in reversed(ops):
                    f = Unary(op, f)
                return f
        raise self.error(f"unknown atomic proposition {val!r}", pos)


def parse_infix(text: str, known_atoms: Optional[Collection[str]] = None) -> Formula:
    """Parse infix/Spot syntax.  With ``known_atoms``, other atoms are an error."""
    f = _Parser(text, known_atoms).parse()
    if known_atoms is not None:
        from .ast import atoms

        unknown = sorted(atoms(f) - set(known_atoms))
        if unknown:
            pos = max(text.find(unknown[0]), 0)
            raise LTLSyntaxError(f"unknown atomic proposition {unknown[0]!r}", text, pos, syntax="infix")
    return f


def atom_token(name: str, spot_safe: bool = False) -> str:
    """An atom as the infix syntax writes it (quoted when it would not lex as itself)."""
    if spot_safe:
        if _SPOT_PLAIN.fullmatch(name) and name not in _SPOT_KEYWORDS:
            return name
    elif _IDENT.fullmatch(name) and name not in RESERVED_WORDS:
        return name
    return '"' + name.replace('"', "") + '"'


def print_infix(f: Formula, style: InfixStyle = InfixStyle()) -> str:
    toks = _emit(f, style, None)
    if style.spaced:
        return " ".join(toks)
    out = ""
    for t in toks:
        op = _SYMBOLS.get(t)
        if op is not None and OP_SPECS[op].arity == 2:
            out += f" {t} "
        elif out and out[-1].isalnum() and (t[0].isalnum() or t[0] in "_\""):
            out += " " + t  # keep ``F a`` from gluing into an atom ``Fa``
        else:
            out += t
    return out


def _emit(f: Formula, st: InfixStyle, parent: Optional[Op]) -> list[str]:
    if isinstance(f, Atom):
        tok = atom_token(f.name, st.spot_safe_atoms)
        return ["(", tok, ")"] if parent in st.bracket_atom_operands_of else [tok]
    if isinstance(f, Constant):
        return ["true" if f.value else "false"]
    if isinstance(f, Unary):
        inner = _emit(f.operand, st, f.op)
        bare_neg = f.op is Op.NOT and isinstance(f.operand, Atom) and parent in st.bare_negated_atom_under
        needs = isinstance(f.operand, Binary) or (st.bracket_unary_operand and not bare_neg)
        if needs and not (inner[0] == "(" and isinstance(f.operand, Atom)):
            inner = ["(", *inner, ")"]
        return [st.symbol(f.op), *inner]
    spec = OP_SPECS[f.op]
    parts = []
    for side, child in (("left", f.left), ("right", f.right)):
        toks = _emit(child, st, f.op)
        if isinstance(child, Binary):
            same_assoc_side = child.op is f.op and (side == "right") == spec.right_assoc
            if not same_assoc_side:
                toks = ["(", *toks, ")"]
        parts.append(toks)
    return [*parts[0], st.symbol(f.op), *parts[1]]
