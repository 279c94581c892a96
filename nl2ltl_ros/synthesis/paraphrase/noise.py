"""Surface transforms that keep meaning: registers, synonyms, user noise, formatting.

Each transform is a small named function of ``(text, rng, …) -> text`` so tests
can check it alone.  None touches a word in ``protected`` (logic and order
words, words that tell APs apart), which is how "an ordering constraint is
never flipped" and "the blue room stays the blue room" hold for noise too.
"""

from __future__ import annotations

import random
import re
from typing import Iterable

from .. import lexicon as lx

_PUNCT = re.compile(r"\s*([,;.?!])\s*")


def tidy(text: str, *, lowercase: bool = True) -> str:
    """One space between tokens, punctuation spaced like the datasets (``a , b``)."""
    text = _PUNCT.sub(r" \1 ", text.lower() if lowercase else text)
    words = text.split()
    while words and words[0] in ",;.?!":
        words.pop(0)
    out: list[str] = []
    for w in words:
        if out and w in ",;" and out[-1] in ",;":
            continue
        out.append(w)
    return " ".join(out)


def protected_words(ap_texts: Iterable[str]) -> frozenset[str]:
    """Logic words plus every word of an AP's referring expressions except articles."""
    words = {w for t in ap_texts for w in t.lower().split()} - lx.ARTICLES
    return frozenset(words | lx.LOGIC_WORDS)


def substitute_synonyms(text: str, rng: random.Random, p: float = 0.5) -> str:
    """Swap content words for synonyms of the same meaning (``SYNONYM_GROUPS``)."""
    index = {w: g for g in lx.SYNONYM_GROUPS for w in g}
    keys = sorted(index, key=lambda k: -len(k))
    pattern = re.compile(r"\b(" + "|".join(re.escape(k) for k in keys) + r")\b")

    def one(m: re.Match) -> str:
        return rng.choice(index[m.group(1)]) if rng.random() < p else m.group(1)

    return pattern.sub(one, text)


def starts_with_verb(text: str) -> bool:
    first = text.split()[0] if text.split() else ""
    return first not in lx.NON_VERB_OPENERS


def polite(text: str, rng: random.Random) -> str:
    if not starts_with_verb(text):
        return f"please , {text}" if rng.random() < 0.5 else f"{text} , please"
    wrapped = rng.choice(lx.POLITE).format(s=text)
    return f"{wrapped} ?" if wrapped.split()[0] in ("could", "can", "would") else wrapped


def narrative(text: str, rng: random.Random) -> str:
    if not starts_with_verb(text):
        return text
    return rng.choice(lx.NARRATIVE).format(s=text)


def terse(text: str, rng: random.Random) -> str:
    """Telegraphic: no articles, no punctuation (``go to blue room then green room``)."""
    return drop_punctuation(" ".join(w for w in text.split() if w not in lx.ARTICLES), rng)


def contract(text: str, rng: random.Random) -> str:
    """"do not" as typed ("don't") or as the datasets tokenise it ("do n't")."""
    return re.sub(r"\bdo not\b", lambda m: rng.choice(("don't", "do n't")), text)


def drop_punctuation(text: str, rng: random.Random) -> str:
    return " ".join(w for w in text.split() if w not in {",", ";", ".", "?", "!"})


def drop_article(text: str, rng: random.Random) -> str:
    words = text.split()
    spots = [i for i, w in enumerate(words) if w in lx.ARTICLES]
    if not spots:
        return text
    if rng.random() < 0.5:
        return " ".join(w for w in words if w not in lx.ARTICLES)
    del words[rng.choice(spots)]
    return " ".join(words)


def typo(text: str, rng: random.Random, protected: frozenset[str]) -> str:
    """One keyboard slip (delete, double, swap or hit a neighbour key) in an unprotected word."""
    words = text.split()
    spots = [i for i, w in enumerate(words) if len(w) >= 4 and w.isalpha() and w not in protected]
    if not spots:
        return text
    i = rng.choice(spots)
    w, k = words[i], rng.randrange(1, len(words[i]) - 1)
    op = rng.randrange(4)
    if op == 0:
        w = w[:k] + w[k + 1:]
    elif op == 1:
        w = w[:k] + w[k] + w[k:]
    elif op == 2:
        w = w[:k] + w[k + 1] + w[k] + w[k + 2:]
    else:
        w = w[:k] + rng.choice(lx.KEYBOARD_NEIGHBOURS.get(w[k], w[k])) + w[k + 1:]
    words[i] = w
    return " ".join(words)


def add_noise(text: str, rng: random.Random, protected: frozenset[str]) -> str:
    """One or two realistic user slips: typo, dropped article, dropped punctuation."""
    for _ in range(1 + (rng.random() < 0.3)):
        kind = rng.randrange(3)
        if kind == 0:
            text = typo(text, rng, protected)
        elif kind == 1:
            text = drop_article(text, rng)
        else:
            text = drop_punctuation(text, rng)
    return text
