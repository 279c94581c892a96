"""The canonical form (paper §IV-B.2): LTL as bracketed English-like text.

    finally ( and ( the blue room , finally ( the green room ) ) )

A unary operator prints as ``word ( φ )``, a binary one as
``word ( φ , ψ )``; atoms print as their domain phrase.  Operator words and
phrases come from a :class:`CanonicalStyle`, which a domain file fills.  A
domain may ask for ``bare_root_unary_atom`` (Cleanup writes
``finally go to the blue room`` at the top level); the parser accepts the bare
form anywhere a unary operator is applied to an atom.

Tokens are separated by white space; comparisons of canonical strings are
white-space normalised (:func:`normalize`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Mapping, Optional

from .ast import Atom, Binary, Constant, Formula, Unary
from .errors import LTLSyntaxError
from .limits import MAX_DEPTH, too_deep
from .grammar import CLOSE, COMMA, DEFAULT_CONSTANT_WORDS, OP_SPECS, OPEN, Op
from .prefix import tokenize_words

_PUNCT = (OPEN, CLOSE, COMMA)


def normalize(text: str) -> str:
    """Collapse white space, the form in which canonical strings are compared."""
    return " ".join(text.split())


@dataclass(frozen=True)
class CanonicalStyle:
    """Words of one domain's canonical form.

    ``phrases`` maps atom names to their phrase (``blue_room`` → ``the blue
    room``); with no phrases, atoms print as their name with ``_`` → space and
    parse as the maximal run of plain words.
    """

    op_words: Mapping[Op, str] = field(default_factory=dict)
    constant_words: Mapping[bool, str] = field(default_factory=dict)
    phrases: Mapping[str, str] = field(default_factory=dict)
    bare_root_unary_atom: bool = False

    def word(self, op: Op) -> str:
        return self.op_words.get(op, op.value)

    def constant(self, value: bool) -> str:
        return self.constant_words.get(value, DEFAULT_CONSTANT_WORDS[value])

    def phrase(self, name: str) -> str:
        return self.phrases.get(name, name.replace("_", " "))

    @cached_property
    def word_to_op(self) -> dict[str, Op]:
        return {self.word(op): op for op in OP_SPECS}

    @cached_property
    def word_to_constant(self) -> dict[str, bool]:
        return {self.constant(v): v for v in (True, False)}

    @cached_property
    def phrase_to_name(self) -> dict[tuple[str, ...], str]:
        return {tuple(p.split()): n for n, p in self.phrases.items()}

    @cached_property
    def max_phrase_len(self) -> int:
        return max((len(k) for k in self.phrase_to_name), default=0)


def print_canonical(f: Formula, style: CanonicalStyle = CanonicalStyle()) -> str:
    def walk(g: Formula) -> str:
        if isinstance(g, Atom):
            return style.phrase(g.name)
        if isinstance(g, Constant):
            return style.constant(g.value)
        if isinstance(g, Unary):
            return f"{style.word(g.op)} ( {walk(g.operand)} )"
        return f"{style.word(g.op)} ( {walk(g.left)} , {walk(g.right)} )"

    if style.bare_root_unary_atom and isinstance(f, Unary) and isinstance(f.operand, Atom):
        return f"{style.word(f.op)} {style.phrase(f.operand.name)}"
    return walk(f)


_OPERATOR_CHARS = frozenset("[]{};<>|&!~=^*#")


def parse_canonical(text: str, style: CanonicalStyle = CanonicalStyle()) -> Formula:
    return _CanonicalParser(text, style).parse()


class _CanonicalParser:
    def __init__(self, text: str, style: CanonicalStyle):
        self.text, self.st = text, style
        self.toks = tokenize_words(text)
        self.i = 0
        self.depth = 0

    def error(self, msg: str) -> LTLSyntaxError:
        pos = self.toks[self.i][1] if self.i < len(self.toks) else len(self.text)
        return LTLSyntaxError(msg, self.text, pos, syntax="canonical")

    def tok(self, k: int = 0) -> Optional[str]:
        j = self.i + k
        return self.toks[j][0] if j < len(self.toks) else None

    def expect(self, word: str) -> None:
        if self.tok() != word:
            found = "end of text" if self.tok() is None else repr(self.tok())
            raise self.error(f"expected {word!r}, found {found}")
        self.i += 1

    def parse(self) -> Formula:
        if not self.toks:
            raise self.error("empty formula")
        f = self.formula()
        if self.i < len(self.toks):
            raise self.error(f"unexpected {self.tok()!r} after a complete formula")
        return f

    def formula(self) -> Formula:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.error(too_deep(MAX_DEPTH))
        f = self._formula()
        self.depth -= 1
        return f

    def _formula(self) -> Formula:
        t = self.tok()
        if t is None:
            raise self.error("unexpected end of text, expected a formula")
        op = self.st.word_to_op.get(t)
        if op is not None and self.tok(1) == OPEN:
            self.i += 2
            first = self.formula()
            if OP_SPECS[op].arity == 1:
                self.expect(CLOSE)
                return Unary(op, first)
            self.expect(COMMA)
            second = self.formula()
            self.expect(CLOSE)
            return Binary(op, first, second)
        if t in self.st.word_to_constant and self.tok(1) in (None, CLOSE, COMMA):
            self.i += 1
            return Constant(self.st.word_to_constant[t])
        if op is not None and OP_SPECS[op].arity == 1 and not self.st.phrases:
            self.i += 1  # bare form, e.g. ``finally go to the blue room``
            return Unary(op, self.atom())
        atom = self.atom(required=op is None)
        if atom is not None:
            return atom
        if OP_SPECS[op].arity != 1:
            self.i += 1
            raise self.error(f"expected '(' after {t!r}")
        self.i += 1  # bare form with a domain: the operand must be a phrase
        return Unary(op, self.atom())

    def atom(self, required: bool = True) -> Optional[Atom]:
        if self.st.phrases:
            for n in range(min(self.st.max_phrase_len, len(self.toks) - self.i), 0, -1):
                key = tuple(t for t, _ in self.toks[self.i : self.i + n])
                name = self.st.phrase_to_name.get(key)
                if name is not None:
                    self.i += n
                    return Atom(name)
            if not required:
                return None
            raise self.error("expected an operator or an atomic proposition of this domain")
        words = []
        while self.tok() is not None and self.tok() not in _PUNCT:
            if self.tok() in self.st.word_to_op and self.tok(1) == OPEN:
                break
            if _OPERATOR_CHARS.intersection(self.tok()):  # e.g. Spot's X[3] a: not English words
                raise self.error(f"unexpected operator character in {self.tok()!r}, expected a word")
            words.append(self.tok())
            self.i += 1
        if not words:
            raise self.error("expected an atomic proposition")
        return Atom("_".join(words))
