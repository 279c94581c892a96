"""Other names of an attribute value: the domain's ``value_names`` said in synthesised commands.

A domain may declare that a value its APs' words say has other names
(``value_names: {red: [orange, pink, peach]}`` in pick, whose red cubes look orange on camera).
The rules paraphraser then says, now and then, one of those names for the word wherever a
command says it: in an AP's descriptions ("every cube that is not orange"), in a complement
named by the values it keeps ("the blue , orange and green cubes" for non-yellow), in an
exception ("all but the orange ones").  One name per command, for every mention of the word
(a person who calls red "orange" does so throughout), and never in back-translation rows,
which keep the domain's own words.

The word is replaced as a whole word only, and the loader has refused names that another AP
says, so a renamed command means what it meant.  A domain without ``value_names`` draws
nothing from the generator: its corpus is what it was.
"""

from __future__ import annotations

import random
import re
from typing import Sequence

from ..domain import Domain
from .realise import prefer_first

#: share of commands that say a value word which say one of its other names instead: the
#: domain's own word stays the majority (60%), as the paraphrases are taught it first
RATE = 0.4


def name_words(domain: Domain) -> tuple[str, ...]:
    """Every other name the domain declares, as single words (for the noise layer to protect)."""
    return tuple(w for _, names in domain.value_names for n in names for w in n.split())


def _pattern(word: str) -> re.Pattern:
    return re.compile(rf"(?<!\w){re.escape(word)}(?!\w)")


def rename_values(text: str, value_names: Sequence[tuple[str, Sequence[str]]], rng: random.Random,
                  rate: float = RATE) -> str:
    """``text`` with each declared value word it says replaced, with probability ``rate``, by
    one of the value's other names (the same name for every mention; the first listed, the name
    most people use, half the time).  Draws from ``rng`` only for the words the text says."""
    for word, names in value_names:
        pattern = _pattern(word)
        if not pattern.search(text) or rng.random() >= rate:
            continue
        pool = prefer_first(names, 0.5)
        name = pool[rng.randrange(len(pool))]
        text = pattern.sub(name, text)
    return text
