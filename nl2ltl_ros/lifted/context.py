"""Mentions read against each other and against the domain's whole vocabulary.

:func:`~.grounding.find_mentions` finds each referring expression on its own; these
rules read them together, the way a listener does: an object and the place it goes with
are one reference, a kind and its narrower mention are one thing, and a list of all but
one of the colours a domain's complement APs exclude is that complement.
"""

from __future__ import annotations

from dataclasses import replace

from .lexicon import COLOURS, NEGATION, Lexicon

#: words between a colour list and its head noun ("yellow and blue coloured blocks")
_FILLERS = frozenset("the a an that is are painted colored coloured colour color".split())


def complement_lists(toks, lex: Lexicon) -> list[tuple[int, int, str]]:
    """Spans listing colours that are all of a domain's excluded colours but one, with the
    AP that excludes that one.  Where APs are complements ("any non red cubes", one per
    colour), the colours those REs exclude are the whole range, so "the yellow, green and
    blue blocks" is the set "non red cubes" names.  Nothing happens in other domains."""
    owner: dict[str, set] = {}
    for ap, sets in lex.expressions.items():
        for r in sets:
            if NEGATION in r:
                for c in r & COLOURS:
                    owner.setdefault(c, set()).add(ap)
    if len(owner) < 3 or any(len(v) != 1 for v in owner.values()):
        return []
    out, i, n = [], 0, len(toks)
    while i < n:
        if lex.spell(toks[i]) not in owner:
            i += 1
            continue
        lo, colours, j = i, [], i
        while j < n:
            w = lex.spell(toks[j])
            if w in owner:
                colours.append(w)
                j += 1
            elif toks[j] in (",", "and", "or") and j + 1 < n and lex.spell(toks[j + 1]) in owner:
                j += 1
            else:
                break
        missing = set(owner) - set(colours)
        if len(colours) >= 2 and len(missing) == 1 and (j == n or lex.spell(toks[j]) != NEGATION):
            hi = j
            while hi < n and toks[hi] in _FILLERS:
                hi += 1
            if hi < n and lex.spell(toks[hi]) in lex.vocabulary and lex.spell(toks[hi]) not in owner:
                hi += 1  # the head noun ("blocks")
            else:
                hi = j
            (ap,) = owner[missing.pop()]
            out.append((lo, hi, ap))
        i = max(j, i + 1)
    return out


def in_context(toks, mentions: list, lex: Lexicon) -> list:
    """Read mentions against each other, as a listener does:

    * an object that several APs carry ("the chair": the blue / green room with the chair)
      and a place mentioned with it that picks one of them ("… to the green room") are one
      reference, the place's: it takes that AP and the object stays plain words;
    * a one-word kind ("blocks") grounded on its own, and a mention of a narrower AP that
      contains the word ("the blocks that are not red"), are the same thing: both take the
      narrower AP (one placeholder)."""
    words = {(m.start, m.end): lex.words(toks[m.start:m.end]) for m in mentions}
    out = list(mentions)
    for m in mentions:
        if m.status != "ambiguous" or m not in out:
            continue
        later = [n for n in out if n.start > m.start] + [n for n in reversed(out) if n.start < m.start]
        for n in later:
            if n.status != "grounded":
                continue
            both = words[m.start, m.end] | words[n.start, n.end]
            fits = [c for c in m.candidates if any(both <= r for r in lex.expressions[c])]
            if len(fits) == 1:
                out[out.index(n)] = replace(n, candidates=(fits[0],))
                out.remove(m)
                break
    for i, m in enumerate(out):
        w = words[m.start, m.end]
        if m.status != "grounded" or m.negated or len(w) != 1:
            continue
        wider = [n for n in out if n.status == "grounded" and n.ap != m.ap
                 and any(w < r for r in lex.expressions[n.ap]) and words[n.start, n.end] - w]
        if len({n.ap for n in wider}) == 1:
            out[i] = replace(m, candidates=(wider[0].ap,))
    return out
