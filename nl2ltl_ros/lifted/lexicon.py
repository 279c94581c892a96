"""Words of a domain's referring expressions, normalised for matching.

Every AP of a domain contributes referring expressions (REs): its name
(``blue_room`` → "blue room"), its canonical phrase without a leading motion verb
("go to the blue room" → "the blue room"), its descriptions, and its action
phrases without their verb ("push the chair into the blue room" → "the chair
into the blue room").  Each RE becomes a set of *content tokens*: lower-cased,
number words as digits, plural -s removed, object synonyms folded, function words
and fillers ("the", "painted", "coloured") dropped.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cached_property

from ..domain import Domain

TOKEN = re.compile(r"[a-z0-9]+|[^\sa-z0-9]")
NUMBERS = {w: str(i) for i, w in enumerate(
    "zero one two three four five six seven eight nine ten eleven twelve".split())}
ORDINAL_DIGITS = {"1st": "first", "2nd": "second", "3rd": "third", "4th": "fourth", "5th": "fifth",
                  # "1st" read out digit by digit, as in the drone data ("the twond floor")
                  "onest": "first", "twond": "second", "threerd": "third"}
#: an ordinal alone is an adverb ("first go to …"), never a reference
ORDINALS = frozenset("first second third fourth fifth last next".split())
#: words that refer to the same kind of thing (first entry is the folded form)
FOLD = {"block": "cube", "object": "cube", "item": "cube", "piece": "cube", "box": "box",
        "coloured": "colored", "colour": "color", "grey": "gray",
        # every way of excluding a kind is one word, so "non red cubes", "cubes that are not red"
        # and "all cubes except the red ones" share it (see NEGATION)
        "non": "not", "except": "not", "excluding": "not", "besides": "not"}
#: the one matching form of a negation inside a referring expression
NEGATION = "not"
#: never content: articles, prepositions, quantifiers, fillers inside REs
STOPWORDS = frozenset("""the a an to of with into in on at that this is are be which who its
    painted colored color marked called named labelled labeled any all every each some
    area's""".split())
#: words that end a mention run (logic and sequence words never belong to an RE)
BREAKERS = frozenset("""and or then , . ; : ! ? before after until while when once without
    avoid never go visit reach enter through via from but""".split())
#: leading motion verbs stripped from canonical phrases ("go to the blue room")
LEADING_VERBS = ("go to ", "go into ", "visit ", "reach ", "enter ")
#: colour words: a colour the domain does not know, before a known head noun, is an unknown place
COLOURS = frozenset("""red green blue yellow orange purple pink black white brown gray cyan
    magenta violet teal gold silver beige maroon navy turquoise indigo""".split())


_POSSESSIVE = re.compile(r"'s\b")
#: multi-word exclusions, read as "except" ("all but the red cubes" is not a breaker's "but")
_EXCLUDING = re.compile(r"\b(all|any|every|everything|anything|anywhere) but\b|\bother than\b|\bapart from\b"
                        r"|\bexcept for\b")
_NEGATED = re.compile(r"\b(is|are|do|does|was|were|has|have)n ?'? ?t\b")


def tokens(text: str) -> list[str]:
    """Lower-cased word and punctuation tokens; "isn't" / "isn t" become "is not"."""
    text = _POSSESSIVE.sub("", _NEGATED.sub(r"\1 not", text.lower()))
    text = _EXCLUDING.sub(lambda m: f"{m.group(1)} except" if m.group(1) else "except", text)
    return TOKEN.findall(text)


def norm(tok: str) -> str:
    """The matching form of one token."""
    tok = ORDINAL_DIGITS.get(tok, tok)
    if tok in NUMBERS:
        return NUMBERS[tok]
    if len(tok) > 3 and tok.endswith("s") and not tok.endswith(("ss", "us", "is")):
        tok = tok[:-1]
    return FOLD.get(tok, tok)


def content(text: str) -> frozenset[str]:
    return frozenset(n for n in (norm(t) for t in tokens(text)) if n not in STOPWORDS and n not in BREAKERS
                     and TOKEN.fullmatch(n) and n.isalnum())


def _strip_verb(phrase: str) -> str:
    for v in LEADING_VERBS:
        if phrase.startswith(v):
            return phrase[len(v):]
    return phrase


def _action_object(action: str) -> str:
    """An action phrase without its verb: "push the chair into the blue room" → "the chair into the blue room";
    two-word verbs ("pick up") lose both words."""
    words = action.split()
    drop = 2 if len(words) > 2 and words[1] in ("up", "down", "over", "out") else 1
    return " ".join(words[drop:])


@dataclass(frozen=True, eq=False)
class Lexicon:
    """The REs of one domain as content-token sets, per AP."""

    domain: Domain

    @cached_property
    def expressions(self) -> dict[str, tuple[frozenset[str], ...]]:
        out = {}
        for ap in self.domain.aps:
            texts = [ap.name.replace("_", " "), _strip_verb(ap.phrase), *ap.descriptions,
                     *(_action_object(a) for a in ap.actions)]
            sets = {c for c in (content(t) for t in texts) if c}
            out[ap.name] = tuple(sorted(sets, key=lambda s: (len(s), sorted(s))))
        return out

    @cached_property
    def vocabulary(self) -> frozenset[str]:
        return frozenset(w for sets in self.expressions.values() for s in sets for w in s)

    def spell(self, tok: str) -> str:
        """``tok``'s matching form, or the one vocabulary word it is a one-edit typo of (words of 5+ letters)."""
        n = norm(tok)
        if n in self.vocabulary or n in STOPWORDS or len(n) < 5 or not n.isalpha():
            return n
        near = [w for w in self.vocabulary if len(w) >= 5 and _one_edit(n, w)]
        return near[0] if len(near) == 1 else n

    def words(self, toks) -> frozenset[str]:
        """The vocabulary words of a token span, in their matching forms."""
        return frozenset(w for w in (self.spell(t) for t in toks) if w in self.vocabulary)

    def score(self, words: frozenset[str]) -> dict[str, float]:
        """AP → how well ``words`` name it: 1 when they are one of its REs, |M|/|R| when a
        part of one, else the Jaccard overlap with its best RE (0 when nothing is shared)."""
        out = {}
        for ap, sets in self.expressions.items():
            best = 0.0
            for r in sets:
                if words <= r:
                    s = len(words) / len(r)
                else:
                    s = len(words & r) / len(words | r)
                best = max(best, s)
            if best > 0:
                out[ap] = best
        return out


def _one_edit(a: str, b: str) -> bool:
    if a == b or abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        return len(diff) == 1 or (len(diff) == 2 and diff[1] == diff[0] + 1 and a[diff[0]] == b[diff[1]]
                                  and a[diff[1]] == b[diff[0]])
    short, long_ = (a, b) if len(a) < len(b) else (b, a)
    return any(long_[:i] + long_[i + 1:] == short for i in range(len(long_)))
