"""Sets that a domain's APs partition, so that "not X" can be said by the rest of the set.

Two shapes are read off a domain file, by structure alone:

* **Complement classes.** APs whose phrase is ``any non <adj> <noun>`` beside siblings of the
  same tag and shape (pick's ``any non red cubes``, ``any non blue cubes``, …) name one value
  of an attribute each; the attribute's values are their adjectives.  "Not red" is then also
  "the blue , yellow and green cubes", "all but the red ones", or "all the cubes , but leave
  the red ones"; and the tag's ``any <noun>`` AP (``any cubes``) is also "cubes of any colour"
  or all the values named.
* **Room partitions.** When every place of the domain (an AP without actions) is one of a
  group of rooms sharing a tag, the rooms are the whole space: moving while not in b is
  moving through the other rooms ("the room that is not green", "via the yellow or red room").
  A room named ``the <adj> room`` may then be called by its adjective alone ("go to blue").

Neither shape exists in a domain that mixes rooms with landmarks and floors (drone), so
nothing here changes what is said of it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Optional

from ..domain import Domain
from . import lexicon as lx

_NON = re.compile(r"^(?:any|all|every) non[ -](\w+) (\w+)$")
_ANY = re.compile(r"^(?:any|all|every) (\w+)$")
_ADJ_ROOM = re.compile(r"^the (\w+) (\w+)$")


@dataclass(frozen=True)
class Complement:
    """The AP "any non <excluded> <noun>": the values it keeps and the AP of them all."""

    excluded: str
    rest: tuple[str, ...]
    noun: str
    universe: Optional[str] = None  # AP name of "any <noun>", when the domain has it

    @property
    def one(self) -> str:
        """The noun in the singular ("cube")."""
        return self.noun[:-1] if self.noun.endswith("s") else self.noun


def complement_classes(domain: Domain) -> dict[str, Complement]:
    """AP name → its complement class (empty for domains without one)."""
    by_tag: dict[tuple[str, str], list[tuple[str, str]]] = {}
    universes: dict[tuple[str, str], str] = {}
    for ap in domain.aps:
        for tag in ap.tags:
            if (m := _NON.match(ap.phrase)):
                by_tag.setdefault((tag, m.group(2)), []).append((ap.name, m.group(1)))
            elif (m := _ANY.match(ap.phrase)):
                universes[(tag, m.group(1))] = ap.name
    out: dict[str, Complement] = {}
    for (tag, noun), members in by_tag.items():
        if len(members) < 2:
            continue
        values = tuple(v for _, v in members)
        for name, value in members:
            out[name] = Complement(value, tuple(v for v in values if v != value), noun,
                                   universes.get((tag, noun)))
    return out


def universe_values(domain: Domain) -> dict[str, tuple[str, tuple[str, ...]]]:
    """AP name of each "any <noun>" AP with a complement class → (noun, every value, in the
    order the domain lists its complement APs)."""
    out: dict[str, tuple[str, tuple[str, ...]]] = {}
    for c in complement_classes(domain).values():
        if c.universe:
            noun, values = out.get(c.universe, (c.noun, ()))
            out[c.universe] = (noun, values + (c.excluded,))
    return out


def room_partition(domain: Domain) -> tuple[str, ...]:
    """The rooms that make up the whole space (AP names), or () when the places are mixed."""
    places = [ap for ap in domain.aps if not ap.actions]
    if len(places) < 3:
        return ()
    common = set(places[0].tags)
    for ap in places[1:]:
        common &= set(ap.tags)
    if not common or not all(lx.head_noun(ap.phrase) in lx.ENCLOSED_NOUNS or
                             any(lx.head_noun(d) in lx.ENCLOSED_NOUNS for d in ap.descriptions)
                             for ap in places):
        return ()
    return tuple(ap.name for ap in places)


def room_adjective(domain: Domain, name: str) -> Optional[str]:
    """"blue" for a partition room described as "the blue room", else None."""
    ap = domain.ap(name)
    for text in (ap.phrase, *ap.descriptions):
        m = _ADJ_ROOM.match(text)
        if m and m.group(2) in lx.ENCLOSED_NOUNS and m.group(1) in lx.COLOURS:
            return m.group(1)
    return None


# --- saying them (a chooser picks every wording; FirstChoice never gets here) -----------------
def _shuffled(values, choose) -> list:
    pool, out = list(values), []
    while pool:
        out.append(pool.pop(pool.index(choose.pick(pool))))
    return out


def word_list(values, conj: str, choose) -> str:
    """"blue , yellow and green" in a random order, with or without the commas people drop."""
    vals = _shuffled(values, choose)
    if len(vals) == 1:
        return vals[0]
    sep = choose.pick((" , ", " "))
    last = choose.pick((f" {conj} ", f" , {conj} ")) if sep == " , " and len(vals) > 2 else f" {conj} "
    return sep.join(vals[:-1]) + last + vals[-1]


def _fill(template: str, choose, **words) -> str:
    words.setdefault("colour", choose.pick(lx.COLOUR_NOUNS))
    words.setdefault("coloured", choose.pick(lx.COLOURED))
    return " ".join(template.format(**words).split())


def say_complement(c: Complement, choose, listed: bool) -> str:
    """A noun phrase for "any non <x> <noun>" that names the rest (``listed``) or excepts x."""
    forms = lx.COMPLEMENT_LISTED if listed else lx.COMPLEMENT_EXCEPTED
    return _fill(choose.pick(forms), choose, x=c.excluded, noun=c.noun, one=c.one,
                 rest_and=word_list(c.rest, "and", choose), rest_or=word_list(c.rest, "or", choose))


def say_universe(noun: str, values, choose, name_values: bool = True) -> str:
    """A noun phrase for "any <noun>" of an attribute: "cubes of any colour", or every value
    named (not when a value is to be excepted after it)."""
    one = noun[:-1] if noun.endswith("s") else noun
    forms = lx.UNIVERSE_NPS if name_values else [t for t in lx.UNIVERSE_NPS if "{all_and}" not in t]
    return _fill(choose.pick(forms), choose, noun=noun, one=one, all_and=word_list(values, "and", choose))


def say_exception(c: Complement, sentence: str, choose) -> str:
    """``sentence`` (said of every <noun>) with x excepted: "… , but leave the red ones"."""
    if choose.pick((False, False, True)):
        return _fill(choose.pick(lx.EXCEPTION_OPENERS), choose, x=c.excluded, noun=c.noun, one=c.one, s=sentence)
    return _fill("{s} " + choose.pick(lx.EXCEPTION_CLAUSES), choose, x=c.excluded, noun=c.noun, one=c.one,
                 s=sentence.rstrip(" ."))


def say_not_room(np: str, adjective: Optional[str], choose) -> str:
    """A room of the partition other than the one ``np`` names ("the room that is not green")."""
    noun = lx.head_noun(np) if lx.head_noun(np) in lx.ENCLOSED_NOUNS else "room"
    forms = lx.NOT_ROOM + (lx.NOT_ROOM_ADJ if adjective else ())
    return _fill(choose.pick(forms), choose, b=np, c=adjective or "", room=noun)
