"""Lexical grounding: find a command's referring expressions, lift it, ground a lifted formula.

``lift(text, domain)`` finds the spans of ``text`` that name the domain's APs
(runs of the domain's RE words, see :mod:`.lexicon`), resolves each to an AP and
replaces it by a placeholder in order of first mention (the same AP twice is one
placeholder).  A span whose best AP is not clearly ahead of the next is
*ambiguous*; a known head noun under a colour the domain does not have ("the
purple room" in a domain without one), or a place noun no RE matches ("the
garage"), is *unknown*.  Both make the translation a ``clarify`` naming the
candidates.  ``ground`` maps a lifted formula back and refuses anything that
is not one of the domain's APs, so a grounded formula never names an unknown AP.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Mapping, Optional

from ..domain import Domain
from ..ltl.ast import Atom, Formula, atoms, substitute
from .context import complement_lists, in_context
from .lexicon import BREAKERS, COLOURS, NEGATION, ORDINALS, STOPWORDS, Lexicon, norm, tokens
from .patterns import MAX_REFERENCES, PLACEHOLDERS

#: the best AP must beat the runner-up by this much to be chosen
MARGIN = 0.15
#: words a run may skip ("the room painted blue", "cubes that are not red"): never prepositions,
#: so "the kitchen to the lobby" stays two mentions
RUN_GAP = frozenset("the a an that is are painted colored coloured marked called named labelled labeled".split())
#: gap length inside a run; runs this far apart (+1) may still merge (see _merge)
MAX_GAP = 2
#: head nouns of places and things: a phrase ending in one that names no AP is an unknown reference
PLACE_NOUNS = frozenset("""room area zone floor level hall hallway corridor office kitchen lobby garage
    garden basement roof lab laboratory closet bathroom toilet elevator lift stair stairs staircase
    entrance exit door gate dock station desk shelf warehouse yard courtyard wing tower
    landmark building cafeteria library reception""".split())


class GroundingError(ValueError):
    """A lifted formula that cannot be grounded in the domain (the message says why)."""


@dataclass(frozen=True)
class Mention:
    start: int                   # token span [start, end) in the command's tokens
    end: int
    text: str
    status: str                  # grounded | ambiguous | unknown
    candidates: tuple[str, ...]  # APs, best first (one when grounded)
    negated: bool = False        # "the room that is not yellow": the complement of the AP named

    @property
    def ap(self) -> Optional[str]:
        return self.candidates[0] if self.status == "grounded" else None


@dataclass(frozen=True)
class LiftedCommand:
    text: str                              # the command with placeholders
    mapping: Mapping[str, str]             # placeholder → AP
    mentions: tuple[Mention, ...] = ()
    problems: tuple[Mention, ...] = field(default=())  # ambiguous and unknown mentions

    @property
    def references(self) -> int:
        return len(self.mapping)

    def question(self) -> str:
        """What to ask the user, one clause per problem."""
        parts = []
        for m in self.problems:
            if m.status == "ambiguous":
                parts.append(f"{m.text!r} could be {', '.join(m.candidates)}")
            else:
                near = f"; nearest: {', '.join(m.candidates)}" if m.candidates else ""
                parts.append(f"{m.text!r} names nothing in this domain{near}")
        if len(self.mapping) > MAX_REFERENCES:
            parts.append(f"the command names {len(self.mapping)} things; at most {MAX_REFERENCES} are supported")
        return "; ".join(parts)


_LEXICONS: dict[int, tuple[Domain, Lexicon]] = {}


def lexicon(domain: Domain) -> Lexicon:
    """The domain's lexicon, built once per Domain object (domains are cached by the loader)."""
    hit = _LEXICONS.get(id(domain))
    if hit is None or hit[0] is not domain:
        hit = _LEXICONS[id(domain)] = (domain, Lexicon(domain))
    return hit[1]


def _runs(toks: list[str], lex: Lexicon) -> list[tuple[int, int]]:
    """Maximal spans of RE words, allowing up to MAX_GAP stopwords inside."""
    runs, i, n = [], 0, len(toks)
    while i < n:
        if lex.spell(toks[i]) not in lex.vocabulary or toks[i] in BREAKERS:
            i += 1
            continue
        start = end = i + 1
        j = i + 1
        while j < n:
            w = toks[j]
            if w in BREAKERS:
                break
            if lex.spell(w) in lex.vocabulary:
                end = j = j + 1
                continue
            if w in RUN_GAP and j - end < MAX_GAP:
                j += 1
                continue
            break
        runs.append((start - 1, end))
        i = end
    return runs


def _words(toks, span, lex) -> frozenset[str]:
    return lex.words(toks[span[0]:span[1]])


def _resolve(scores: dict[str, float]) -> tuple[str, tuple[str, ...]]:
    if not scores:
        return "unknown", ()
    ranked = sorted(scores, key=lambda a: (-scores[a], a))
    best = scores[ranked[0]]
    close = tuple(a for a in ranked if scores[a] > best - MARGIN)
    return ("grounded", close[:1]) if len(close) == 1 else ("ambiguous", close)


def _merge(toks, runs, lex) -> tuple[list[tuple[int, int]], set[tuple[int, int]]]:
    """Join a run that names nothing on its own with a close neighbour when together
    they name one AP ("the chair" + "the blue room" → the blue room with the chair).
    A negation between them that no RE of the domain has ("the room that is not
    yellow") makes the joined span a *negated* mention (returned in the set): the
    complement of the AP, written "not <placeholder>" in the lifted command."""
    out, negated = list(runs), set()
    i = 0
    while i + 1 < len(out):
        a, b = out[i], out[i + 1]
        gap = toks[a[1]:b[0]]
        joined = (a[0], b[1])
        negation = any(norm(t) == NEGATION for t in gap) and NEGATION not in lex.vocabulary
        if len(gap) <= MAX_GAP + 1 and not any(t in BREAKERS for t in gap):
            sa, _ = _resolve(lex.score(_words(toks, a, lex)))
            sb, _ = _resolve(lex.score(_words(toks, b, lex)))
            words = _words(toks, joined, lex)
            sj, cj = _resolve(lex.score(words))
            # only when the joined words are all one RE's ("chair" + "red room" is not a red room)
            exact = sj == "grounded" and any(words <= r for r in lex.expressions[cj[0]])
            if exact and (sa != "grounded" or sb != "grounded"):
                out[i : i + 2] = [joined]
                if negation:
                    negated.add(joined)
                continue
        i += 1
    return out, negated


def find_mentions(text: str, domain: Domain) -> tuple[list[str], list[Mention]]:
    """(tokens, mentions in order) of ``text`` against ``domain``'s REs, unknown place phrases included."""
    lex = lexicon(domain)
    toks = tokens(text)
    mentions = []
    spans, negated = _merge(toks, _runs(toks, lex), lex)
    for span in spans:
        neg = span in negated
        while span[1] - span[0] > 1 and lex.spell(toks[span[1] - 1]) in ORDINALS:  # "… the yellow room first"
            span = (span[0], span[1] - 1)
        words = _words(toks, span, lex)
        if words <= ORDINALS:  # "first go to landmark 2"
            continue
        status, cands = _resolve(lex.score(words))
        start = span[0]
        before = toks[start - 1] if start > 0 else ""
        if before in COLOURS and before not in lex.vocabulary:  # "the purple room" where none is purple
            start, status = start - 1, "unknown"
        after = toks[span[1]] if span[1] < len(toks) else ""
        if status == "ambiguous" and after in COLOURS and after not in lex.vocabulary:
            span = (span[0], span[1] + 1)  # "cubes that are not orange": the colour decides, by similarity
        mentions.append(Mention(start, span[1], " ".join(toks[start:span[1]]), status, cands, neg))
    for lo, hi, ap in complement_lists(toks, lex):  # "the yellow , green and blue cubes" = not red
        mentions = [m for m in mentions if m.end <= lo or m.start >= hi]
        mentions.append(Mention(lo, hi, " ".join(toks[lo:hi]), "grounded", (ap,)))
    covered = {i for m in mentions for i in range(m.start, m.end)}
    for i, t in enumerate(toks):  # place nouns outside every mention: "go to the garage"
        if t in PLACE_NOUNS and i not in covered and lex.spell(t) not in lex.vocabulary:
            start = i
            while start > 0 and toks[start - 1] not in STOPWORDS and toks[start - 1] not in BREAKERS \
                    and toks[start - 1].isalnum() and i - start < 2:
                start -= 1
            mentions.append(Mention(start, i + 1, " ".join(toks[start:i + 1]), "unknown", ()))
    mentions.sort(key=lambda m: m.start)
    return toks, in_context(toks, mentions, lex)


def lift(text: str, domain: Domain) -> LiftedCommand:
    """``text`` with each grounded referring expression replaced by its placeholder."""
    return lift_with_readings(text, domain, {})[0]


def lift_with_readings(text: str, domain: Domain, options: Mapping[str, list[str]]
                       ) -> tuple[LiftedCommand, list[list[str]]]:
    """Like :func:`lift`, but an ambiguous or unknown mention whose text is a key of ``options``
    gets a placeholder too (mapped to its first reading).  Also returns, per placeholder in
    order, its readings: the one AP of a grounded mention, ``options[text]`` of a problem one."""
    toks, mentions = find_mentions(text, domain)
    mapping: dict[str, str] = {}
    readings: list[list[str]] = []
    by_key: dict[tuple, str] = {}
    out, i = [], 0
    for m in mentions:
        start = m.start - 1 if m.start > 0 and toks[m.start - 1] in ("the", "a", "an") else m.start
        out.extend(toks[i:start])
        i = m.end
        if m.status == "grounded":
            key, reading = ("ap", m.ap), [m.ap]
        elif options.get(m.text):
            key, reading = ("text", m.text), list(options[m.text])
        else:
            out.extend(toks[start:m.end])
            continue
        if key not in by_key:
            ph = PLACEHOLDERS[len(by_key)] if len(by_key) < len(PLACEHOLDERS) else f"extra{len(by_key)}"
            by_key[key] = ph
            mapping[ph] = reading[0]
            readings.append(reading)
        out.extend([NEGATION, by_key[key]] if m.negated else [by_key[key]])
    out.extend(toks[i:])
    # a problem's candidates are the readings it was given (e.g. ranked by sentence similarity)
    problems = tuple(replace(m, candidates=tuple(options.get(m.text) or m.candidates))
                     for m in mentions if m.status != "grounded")
    return LiftedCommand(" ".join(out), mapping, tuple(mentions), problems), readings


def lift_formula(f: Formula, mapping: Mapping[str, str]) -> Formula:
    """A domain formula with its APs replaced by the mapping's placeholders (training labels)."""
    inverse = {ap: ph for ph, ap in mapping.items()}
    missing = sorted(atoms(f) - set(inverse))
    if missing:
        raise GroundingError(f"the formula names {missing[0]!r}, which the command does not mention")
    return substitute(f, {ap: Atom(ph) for ap, ph in inverse.items()})


def ground(lifted: Formula, mapping: Mapping[str, str], domain: Domain) -> Formula:
    """The lifted formula over the domain's APs; GroundingError if a placeholder has no AP
    or an AP is not the domain's (never emits a formula over unknown APs)."""
    free = sorted(atoms(lifted) - set(mapping))
    if free:
        raise GroundingError(f"placeholder {free[0]!r} refers to nothing the command names")
    f = substitute(lifted, {ph: Atom(ap) for ph, ap in mapping.items()})
    unknown = sorted(atoms(f) - set(domain.atom_names))
    if unknown:
        raise GroundingError(f"domain {domain.name!r} has no atomic proposition {unknown[0]!r}")
    return f
