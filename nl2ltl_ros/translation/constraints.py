"""Decoding constraints behind one small interface, plugged into ``generate``.

A word-level recogniser (``allowed_next() -> frozenset[str]`` with ``END``,
``append(word)``) says which label words may come next:

* ``trie``    — :class:`FormulaTrieState`, a word trie over the domain's formula
  set printed in the label syntax (the paper's constrained decoding);
* ``grammar`` — the LTL core's incremental recogniser over the domain's APs;
* ``none``    — no constraint at all (``make_constraint`` returns ``None``).

:class:`TokenConstraint` lifts a word recogniser to decoder tokens with the
codec's word→tokens map (a word may be several word pieces), and
:meth:`TokenConstraint.prefix_allowed_tokens_fn` is what ``generate`` calls for
each beam.  States are cached by token prefix, so each beam step is a dict
lookup plus, on first sight of a prefix, one recogniser step.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Optional

from ..domain import Domain
from ..ltl.incremental import END
from .config import DecodingMode
from .label_codec import LabelCodec


@dataclass(frozen=True)
class FormulaTrieState:
    """Position in the word trie of all labels; hashed by its path."""

    root: dict
    path: tuple = ()

    def __hash__(self) -> int:
        return hash(self.path)

    def __eq__(self, other) -> bool:
        return isinstance(other, FormulaTrieState) and other.path == self.path and other.root is self.root

    def _node(self) -> dict:
        node = self.root
        for w in self.path:
            node = node[w]
        return node

    def allowed_next(self) -> frozenset:
        return frozenset(self._node())

    @property
    def is_complete(self) -> bool:
        return END in self._node()

    def append(self, word: str) -> "FormulaTrieState":
        if word not in self._node() or word == END:
            raise ValueError(f"{word!r} cannot follow here")
        return FormulaTrieState(self.root, self.path + (word,))


def formula_trie(labels) -> FormulaTrieState:
    root: dict = {}
    for label in labels:
        node = root
        for w in label.split():
            node = node.setdefault(w, {})
        node[END] = {}
    return FormulaTrieState(root)


@dataclass(frozen=True)
class TokenState:
    words: object            # the word-level recogniser state
    partial: tuple = ()      # tokens of a word read so far
    done: bool = False       # EOS was emitted


class TokenConstraint:
    """Token-level view of a word recogniser: ``allowed_next(state)`` and
    ``append(state, token)``."""

    def __init__(self, start_words, codec: LabelCodec):
        self.codec = codec
        self._start = TokenState(start_words)
        self._allowed: dict[TokenState, frozenset] = {}
        self._by_prefix: dict[tuple, Optional[TokenState]] = {(): self._start}
        self._mask_rows: dict = {}  # prefix -> its row of allowed_mask
        self._forced: dict[tuple, tuple] = {}  # prefix -> forced_run(prefix)
        self._mask_vocab = 0

    def start(self) -> TokenState:
        return self._start

    def _completed_word(self, state: TokenState) -> Optional[str]:
        if not state.partial:
            return None
        for w in state.words.allowed_next():
            if w != END and self.codec.word_tokens(w) == state.partial:
                return w
        return None

    def allowed_next(self, state: TokenState) -> frozenset:
        hit = self._allowed.get(state)
        if hit is not None:
            return hit
        if state.done:
            out = frozenset({self.codec.eos_id, self.codec.pad_id})
        else:
            out, n = set(), len(state.partial)
            for w in state.words.allowed_next():
                if w == END:
                    if n == 0:
                        out.add(self.codec.eos_id)
                    continue
                toks = self.codec.word_tokens(w)
                if len(toks) > n and toks[:n] == state.partial:
                    out.add(toks[n])
            done_word = self._completed_word(state)
            if done_word is not None:  # a whole word that is also a prefix of a longer one
                out |= self.allowed_next(TokenState(state.words.append(done_word)))
            out = frozenset(out)
        self._allowed[state] = out
        return out

    def append(self, state: TokenState, token: int) -> TokenState:
        if token not in self.allowed_next(state):
            raise ValueError(f"token {token} is not allowed here")
        if state.done or token == self.codec.eos_id and not state.partial:
            return TokenState(state.words, (), True)
        grown = state.partial + (token,)
        longer, exact = False, None
        for w in state.words.allowed_next():
            if w == END:
                continue
            toks = self.codec.word_tokens(w)
            if toks[: len(grown)] == grown:
                if len(toks) == len(grown):
                    exact = w
                else:
                    longer = True
        if exact is not None and not longer:
            return TokenState(state.words.append(exact))
        if exact is not None or longer:
            return TokenState(state.words, grown)
        # the token starts the next word: the partial one was complete
        return self.append(TokenState(state.words.append(self._completed_word(state))), token)

    def state_for(self, prefix: tuple) -> Optional[TokenState]:
        """State after the generated tokens ``prefix`` (None if they left the language)."""
        if prefix in self._by_prefix:
            return self._by_prefix[prefix]
        parent = self.state_for(prefix[:-1])
        state = None
        if parent is not None:
            try:
                state = self.append(parent, prefix[-1])
            except ValueError:
                state = None
        self._by_prefix[prefix] = state
        return state

    def allowed_mask(self, prefixes: list, vocab: int, as_numpy: bool = False):
        """(len(prefixes), vocab) float32 tensor (``as_numpy``: array): 0 where a token may follow each
        generated token prefix, −inf elsewhere; a prefix that left the language may only end (EOS or
        pad), as in :meth:`prefix_allowed_tokens_fn`.  The lean searches add it to the step's
        log-probabilities.  Each prefix's mask row is cached, so a step is a dict lookup per row and one stack."""
        import numpy as np

        if vocab != self._mask_vocab or len(self._mask_rows) * vocab > 50_000_000:  # bound the memory (~200 MB)
            self._mask_rows, self._mask_vocab = {}, vocab
        rows = []
        for prefix in prefixes:
            row = self._mask_rows.get(prefix)
            if row is None:
                s = self.state_for(prefix)
                allowed = sorted(self.allowed_next(s)) if s is not None else [self.codec.eos_id, self.codec.pad_id]
                row = np.full(vocab, -np.inf, dtype=np.float32)
                row[allowed] = 0.0
                self._mask_rows[prefix] = row
            rows.append(row)
        if as_numpy:
            return np.stack(rows)
        import torch

        return torch.from_numpy(np.stack(rows))

    def forced_run(self, prefix: tuple) -> tuple:
        """The tokens that must follow the generated ``prefix``, one allowed at a time, up to the first
        choice (EOS excluded: it ends the hypothesis).  The lean beam search feeds such a run in one
        decoder step instead of one step per token.  Cached per prefix, like the masks."""
        run = self._forced.get(prefix)
        if run is None:
            state, out = self.state_for(prefix), []
            while state is not None and not state.done:
                allowed = self.allowed_next(state)
                if len(allowed) != 1 or self.codec.eos_id in allowed:
                    break
                (token,) = allowed
                out.append(token)
                state = self.append(state, token)
            run = self._forced[prefix] = tuple(out)
        return run

    def prefix_allowed_tokens_fn(self, skip: int = 1) -> Callable:
        """For ``generate``: ``skip`` leading tokens (the decoder start) are ignored."""
        fallback = [self.codec.eos_id, self.codec.pad_id]

        def fn(batch_id, input_ids) -> list:
            state = self.state_for(tuple(input_ids[skip:].tolist()))
            if state is None:
                return fallback
            return list(self.allowed_next(state))

        return fn

    def accepts(self, label: str) -> bool:
        """True when the token encoding of ``label`` (with EOS) is allowed throughout."""
        state = self.start()
        for t in self.codec.encode(label):
            if t not in self.allowed_next(state):
                return False
            state = self.append(state, t)
        return state.done


def make_constraint(mode: str, domain: Domain, syntax: str, codec: LabelCodec) -> Optional[TokenConstraint]:
    mode = DecodingMode(mode)
    if mode is DecodingMode.NONE:
        return None
    if mode is DecodingMode.TRIE:
        words = formula_trie(domain.print(f, syntax) for f in domain.formulas)
    else:
        words = domain.grammar_start(syntax)
    return TokenConstraint(words, codec)
