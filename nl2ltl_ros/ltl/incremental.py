"""Incremental recognisers of the LTL grammar, one word at a time.

The grammar-constrained decoder needs, for a partial output, the set of words
that can come next while the output can still become a well-formed formula.
Each recogniser is an immutable state with the tiny interface of
microsoft/semantic_parsing_with_constrained_lm::

    state.allowed_next() -> frozenset[str]   # may contain END
    state.append(word)   -> new state        # raises ValueError if not allowed
    state.is_complete    -> bool             # END is allowed

Words are the white-space separated tokens that the printers of
:mod:`.canonical`, :mod:`.prefix` and :mod:`.infix` (spaced style) produce.
States are hashable values, so beam search can share and cache them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Mapping, Optional

from .canonical import CanonicalStyle
from .grammar import BINARY_OPS, CLOSE, COMMA, FALSE_SPELLINGS, OP_SPECS, OPEN, TRUE_SPELLINGS, UNARY_OPS

END = "</s>"


def _phrase_trie(phrases: Iterable[str]) -> dict:
    root: dict = {}
    for p in phrases:
        node = root
        for w in p.split():
            node = node.setdefault(w, {})
        node[END] = {}
    return root


@dataclass(frozen=True)
class CanonicalState:
    """Pushdown state for the canonical form.

    ``stack`` holds what must still be read, top last: ``"F"`` a formula,
    ``"U"`` the operand of a unary word (``(`` or, at the root under the
    bare style, a phrase), or a literal punctuation word.  ``phrase`` is the
    path inside the AP phrase being read.
    """

    style: CanonicalStyle = field(compare=False, repr=False)
    trie: dict = field(compare=False, repr=False)
    stack: tuple = ("F",)
    phrase: Optional[tuple] = None
    at_root: bool = True

    def _trie(self) -> dict:
        return self.trie

    def _with(self, stack: tuple, phrase: Optional[tuple], at_root: bool) -> "CanonicalState":
        return CanonicalState(self.style, self.trie, stack, phrase, at_root)

    def _node(self) -> dict:
        node = self.trie
        for w in self.phrase or ():
            node = node[w]
        return node

    def _after_phrase(self) -> "CanonicalState":
        return self._with(self.stack, None, False)

    def allowed_next(self) -> frozenset:
        if self.phrase is not None:
            node = self._node()
            words = {w for w in node if w != END}
            if END in node:
                words |= self._after_phrase().allowed_next()
            return frozenset(words)
        if not self.stack:
            return frozenset({END})
        top = self.stack[-1]
        if top == "F":
            st = self.style
            return frozenset({st.word(op) for op in OP_SPECS} | {st.constant(True), st.constant(False)} | set(self._trie()) - {END})
        if top == "U":
            return frozenset({OPEN} | (set(self._trie()) - {END} if self.at_root and self.style.bare_root_unary_atom else set()))
        return frozenset({top})

    @property
    def is_complete(self) -> bool:
        return END in self.allowed_next()

    def append(self, word: str) -> "CanonicalState":
        if word not in self.allowed_next():
            raise ValueError(f"{word!r} cannot follow here")
        st = self.style
        if self.phrase is not None:
            node = self._node()
            if word in node and word != END:
                return self._with(self.stack, self.phrase + (word,), self.at_root)
            return self._after_phrase().append(word)
        rest, top = self.stack[:-1], self.stack[-1]
        if top == "U":
            if word == OPEN:
                return self._with(rest + (CLOSE, "F"), None, False)
            return self._with(rest, (word,), False)
        if top == "F":
            op = st.word_to_op.get(word)
            if op is not None and op in UNARY_OPS:
                return self._with(rest + ("U",), None, self.at_root)
            if op is not None and op in BINARY_OPS:
                return self._with(rest + (CLOSE, "F", COMMA, "F", OPEN), None, False)
            if word in st.word_to_constant:
                return self._with(rest, None, False)
            return self._with(rest, (word,), False)
        return self._with(rest, None, False)  # matched punctuation



@dataclass(frozen=True)
class PrefixState:
    """Prefix notation: ``need`` operands still to read."""

    letters: frozenset
    need: int = 1

    def allowed_next(self) -> frozenset:
        if self.need == 0:
            return frozenset({END})
        ops = {OP_SPECS[op].prefix[0] for op in OP_SPECS} - self.letters
        return frozenset(ops | self.letters | {TRUE_SPELLINGS[0], FALSE_SPELLINGS[0]})

    @property
    def is_complete(self) -> bool:
        return self.need == 0

    def append(self, word: str) -> "PrefixState":
        if word not in self.allowed_next():
            raise ValueError(f"{word!r} cannot follow here")
        if word in self.letters:
            return PrefixState(self.letters, self.need - 1)
        for op, spec in OP_SPECS.items():
            if spec.prefix[0] == word:
                return PrefixState(self.letters, self.need - 1 + spec.arity)
        return PrefixState(self.letters, self.need - 1)


@dataclass(frozen=True)
class InfixState:
    """Spaced infix syntax: are we before an operand, and how deep in brackets."""

    atoms: frozenset
    symbols: tuple  # (op, symbol) pairs the domain prints
    expect_operand: bool = True
    depth: int = 0

    def allowed_next(self) -> frozenset:
        sym = dict(self.symbols)
        if self.expect_operand:
            return frozenset({sym[op] for op in UNARY_OPS} | {OPEN, "true", "false"} | self.atoms)
        out = {sym[op] for op in BINARY_OPS}
        out.add(CLOSE if self.depth else END)
        return frozenset(out)

    @property
    def is_complete(self) -> bool:
        return not self.expect_operand and self.depth == 0

    def append(self, word: str) -> "InfixState":
        if word not in self.allowed_next():
            raise ValueError(f"{word!r} cannot follow here")
        unary = {s for op, s in self.symbols if op in UNARY_OPS}
        if word == OPEN:
            return InfixState(self.atoms, self.symbols, True, self.depth + 1)
        if word == CLOSE:
            return InfixState(self.atoms, self.symbols, False, self.depth - 1)
        if word in unary:
            return InfixState(self.atoms, self.symbols, True, self.depth)
        if self.expect_operand:  # atom or constant
            return InfixState(self.atoms, self.symbols, False, self.depth)
        return InfixState(self.atoms, self.symbols, True, self.depth)  # binary operator


def canonical_start(style: CanonicalStyle) -> CanonicalState:
    return CanonicalState(style, _phrase_trie(style.phrases.values()))


def prefix_start(letters: Mapping[str, str]) -> PrefixState:
    return PrefixState(frozenset(letters))


def infix_start(atom_names: Iterable[str], symbols: Mapping) -> InfixState:
    """``symbols``: op → printed symbol (the domain's InfixStyle.symbol)."""
    return InfixState(frozenset(atom_names), tuple(symbols.items()))
