"""Label codecs: how a formula's words become decoder token ids and back.

Two kinds, one interface (``word_tokens``, ``encode``, ``decode``):

* :class:`WordCodec` — the embedded model's decoder has one token per label
  word (``F``, ``(``, ``blue_room``, ``the`` …).  The label vocabulary is tiny
  (tens of words), so the output softmax and every decoding step are cheap on
  a CPU, and constraints map one word to one token.
* :class:`SubwordCodec` — any pretrained seq2seq model keeps its own tokenizer.
  Each word maps to the word pieces of ``" " + word``; labels are encoded as
  the concatenation of those pieces, so training targets and the constraint's
  token trie agree by construction (BERT's lowercasing and ``blue _ room``
  splitting, or BPE's leading-space tokens, never have to round-trip).

Decoding back to text is a longest match over the words' token sequences, so
``f ( blue _ room`` becomes ``F ( blue_room`` again.
"""

from __future__ import annotations

from typing import Iterable, Sequence

from ..domain import Domain
from ..ltl.incremental import END

PAD, START, EOS = "[PAD]", "[START]", "[EOS]"


def label_vocabulary(domain: Domain, syntax: str) -> list[str]:
    """Every word a label in ``syntax`` can use: the words of the formula set
    plus everything the grammar allows one step off their paths (operators such
    as ``X`` or ``implies`` that no enumerated formula uses)."""
    words: dict[str, None] = {}
    for f in domain.formulas:
        state = domain.grammar_start(syntax)
        for w in domain.print(f, syntax).split():
            words.update(dict.fromkeys(sorted(state.allowed_next())))
            state = state.append(w)
    words.pop(END, None)
    return sorted(words)


class LabelCodec:
    pad_id: int
    start_id: int
    eos_id: int

    def word_tokens(self, word: str) -> tuple[int, ...]:
        raise NotImplementedError

    def words(self) -> Sequence[str]:
        raise NotImplementedError

    def encode(self, label: str) -> list[int]:
        ids: list[int] = []
        for w in label.split():
            ids.extend(self.word_tokens(w))
        return ids + [self.eos_id]

    def decode(self, ids: Iterable[int]) -> str:
        """Token ids (start/pad skipped, stops at EOS) → space-joined words."""
        seq = []
        for t in ids:
            t = int(t)
            if t == self.eos_id:
                break
            if t not in (self.pad_id, self.start_id):
                seq.append(t)
        out, i = [], 0
        trie = self._trie()
        while i < len(seq):
            node, j, best = trie, i, None
            while j < len(seq) and seq[j] in node:
                node = node[seq[j]]
                j += 1
                if None in node:
                    best = (j, node[None])
            if best is None:  # a token that starts no label word (unconstrained output)
                out.append(self._fallback(seq[i]))
                i += 1
            else:
                i, word = best
                out.append(word)
        return " ".join(out)

    def _trie(self) -> dict:
        if getattr(self, "_trie_cache", None) is None:
            root: dict = {}
            for w in self.words():
                node = root
                for t in self.word_tokens(w):
                    node = node.setdefault(t, {})
                node[None] = w
            self._trie_cache = root
        return self._trie_cache

    def _fallback(self, token: int) -> str:
        return f"<{token}>"

    def to_dict(self) -> dict:
        raise NotImplementedError


class WordCodec(LabelCodec):
    """ids 0..2 are pad/start/EOS, then one id per word."""

    def __init__(self, words: Sequence[str]):
        if len(set(words)) != len(words):
            raise ValueError("label vocabulary has repeated words")
        self.vocab = [PAD, START, EOS, *words]
        self.pad_id, self.start_id, self.eos_id = 0, 1, 2
        self._ids = {w: i for i, w in enumerate(self.vocab)}
        self._trie_cache = None

    def words(self) -> Sequence[str]:
        return self.vocab[3:]

    def word_tokens(self, word: str) -> tuple[int, ...]:
        try:
            return (self._ids[word],)
        except KeyError:
            raise KeyError(f"word {word!r} is not in the model's label vocabulary") from None

    def _fallback(self, token: int) -> str:
        return self.vocab[token] if 0 <= token < len(self.vocab) else f"<{token}>"

    def to_dict(self) -> dict:
        return {"kind": "word", "vocab": self.vocab}


class SubwordCodec(LabelCodec):
    def __init__(self, tokenizer, words: Sequence[str], start_id: int, eos_id: int, pad_id: int):
        self.tokenizer = tokenizer
        self._words = list(words)
        self.start_id, self.eos_id, self.pad_id = start_id, eos_id, pad_id
        self._tokens = {}
        for w in self._words:
            ids = tuple(tokenizer.encode(" " + w, add_special_tokens=False))
            if not ids:
                raise ValueError(f"the tokenizer maps label word {w!r} to no tokens")
            self._tokens[w] = ids
        self._trie_cache = None

    def words(self) -> Sequence[str]:
        return self._words

    def word_tokens(self, word: str) -> tuple[int, ...]:
        if word not in self._tokens:  # labels outside the vocabulary still encode
            self._tokens[word] = tuple(self.tokenizer.encode(" " + word, add_special_tokens=False))
        return self._tokens[word]

    def _fallback(self, token: int) -> str:
        return self.tokenizer.decode([token]).strip() or f"<{token}>"

    def to_dict(self) -> dict:
        return {"kind": "subword", "words": self._words, "start_id": self.start_id,
                "eos_id": self.eos_id, "pad_id": self.pad_id}


def codec_from_dict(d: dict, tokenizer) -> LabelCodec:
    kind = d.get("kind")
    if kind == "word":
        vocab = d["vocab"]
        if vocab[:3] != [PAD, START, EOS]:
            raise ValueError("word codec vocabulary must start with the special tokens")
        return WordCodec(vocab[3:])
    if kind == "subword":
        return SubwordCodec(tokenizer, d["words"], d["start_id"], d["eos_id"], d["pad_id"])
    raise ValueError(f"unknown label codec kind {kind!r}")
