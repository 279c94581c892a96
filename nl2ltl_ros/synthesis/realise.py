"""Fill slot templates with a domain's words.

A template is plain text with slots in braces; a slot names a phrasing and the
frame roles it applies to::

    {a}            referring expression of role a      ("the blue room")
    {go:a}         imperative "reach a"                ("go to the blue room",
                   or the AP's own action, "push the chair into the blue room")
    {going:a}      gerund of {go:a}                    ("heading to the blue room")
    {reach:a} {reaching:a}      arriving, after "you" / as gerund
    {reached:a}    having arrived, after "you"        ("if you have reached a")
    {or_done}      what else may follow a wait         ("or stay there")
    {avoid:a} {avoiding:a}      keep out of a
    {enter:a} {entering:a}      after a negation    ("do not enter a")
    {without:a}    "without entering a"
    {without_visiting:a}  "without visiting a", {visit:a} "visit a" (never "through")
    {through:a} / {passing:a}  "pass through a" / "passing through a"
    {never:a}      "never go to a"
    {stay:a} {staying:a}        remain in/on a
    {leave:a} {leaving:a}       go out of a, after a negation ("do not navigate away from a")
    {others:a}     the places that partition the space with a, a storey ("the first and third
                   floors" for the second): only for roles that ``fillable`` accepts
    {not:b}        a room of the partition other than b ("the room that is not green"), and
    {rest:a,b}     the partition's rooms other than a and b ("the yellow or red room"): only in a
                   domain whose places are all rooms (complements.room_partition)
    {start:a,b}    one room of the partition other than a and b, the room the robot starts in
                   ("leave the red room and go to a"): the formula says nothing of it (partition only)
    {then}         sequencing connective           ("and then")
    {np_or:a,b} {go_or:a,b} {going_or:a,b}   disjunction, "the blue or red room"
    {chain}        a sequence of any length over roles a0, a1, …

Which phrasing fills a slot is up to a :class:`Chooser`: :class:`FirstChoice`
gives the structured English of back-translation, :class:`RandomChoice` the
variation of the rules paraphraser.
"""

from __future__ import annotations

import random
import re
from typing import Mapping, Protocol, Sequence, TypeVar

from ..domain import Domain
from . import complements as cx
from . import lexicon as lx

T = TypeVar("T")
#: slot → (leading word, verb list) for the slots that name going into a place
ENTER_SLOTS = {
    "enter": ("", lx.ENTER), "entering": ("", lx.ENTERING), "without": ("without ", lx.ENTERING),
    "visit": ("", lx.VISIT), "without_visiting": ("without ", lx.VISITING), "never": ("", lx.NEVER),
}
SLOT = re.compile(r"\{(\w+)(?::([\w,]+))?\}")


def _flies(words) -> bool:
    """Does a verb entry or template say "fly"?"""
    text = " ".join(words) if isinstance(words, tuple) else str(words)
    return bool(re.search(r"\bfl(y|ying|ies)\b", text))


class TemplateError(ValueError):
    """A template names an unknown slot or a role the frame does not bind."""


class Chooser(Protocol):
    def pick(self, options: Sequence[T]) -> T: ...


class FirstChoice:
    """Always the first option: deterministic structured English."""

    def pick(self, options: Sequence[T]) -> T:
        return options[0]


class RandomChoice:
    """A uniformly random option from a seeded generator."""

    def __init__(self, rng: random.Random):
        self.rng = rng

    def pick(self, options: Sequence[T]) -> T:
        return options[self.rng.randrange(len(options))]


def prefer_first(options: Sequence[T], weight: float) -> tuple[T, ...]:
    """``options`` with the first repeated so a uniform pick returns it with about
    probability ``weight``: the plain wording stays the most common, as in real use."""
    rest = len(options) - 1
    if rest <= 0 or weight <= 0:
        return tuple(options)
    extra = max(0, round(weight * rest / (1 - weight)) - 1) if weight < 1 else 0
    return (options[0],) * extra + tuple(options)


class Realiser:
    """Turns slot templates into English for one domain."""

    def __init__(self, domain: Domain, chooser: Chooser | None = None):
        self.domain, self.choose = domain, chooser or FirstChoice()
        words = set(re.findall(r"\w+", f"{domain.name} {domain.description}".lower()))
        self.aerial = bool(words & lx.AERIAL_WORDS)
        self.complements = cx.complement_classes(domain)
        self.universes = cx.universe_values(domain)
        self.rooms = cx.room_partition(domain)
        self.name_values = True  # "the red , blue , yellow and green cubes" for "any cubes"
        self.listed = False  # always name a complement by the values it keeps

    def _ground(self, verbs: Sequence[T]) -> Sequence[T]:
        """``verbs`` without the flying ones unless the robot flies."""
        if self.aerial:
            return verbs
        kept = [v for v in verbs if not _flies(v)]
        return kept or verbs

    # --- words for one AP ---------------------------------------------------
    def np(self, name: str) -> str:
        ap = self.domain.ap(name)
        # set complements: "not red" said by the other colours (4 in 9) or by excepting red (2 in
        # 9; FirstChoice picks False: back-translation keeps the domain's own words).  Naming the
        # kept colours is the form a model learns slowest (the one left out decides): at 1 in 4
        # the pick model got 50% of a fresh seed's listed commands, 99% of the excepted ones
        if name in self.complements and (self.listed or self.choose.pick((False, True, True))):
            return cx.say_complement(self.complements[name], self.choose,
                                     listed=self.listed or self.choose.pick((True, True, False)))
        if name in self.universes and self.choose.pick((False, False, True)):
            return cx.say_universe(*self.universes[name], self.choose, self.name_values)
        options = ap.descriptions
        if name in self.rooms and (adj := cx.room_adjective(self.domain, name)):
            options = options + (adj,)  # rooms that are the whole space: "go to blue"
        return self.choose.pick(prefer_first(options, 0.5)) if options else ap.phrase

    def _actions(self, name: str) -> tuple[str, ...]:
        return self.domain.ap(name).actions

    def _enclosed(self, np: str) -> bool:
        return lx.head_noun(np) in lx.ENCLOSED_NOUNS

    def _prep(self, np: str) -> str:
        return "on" if lx.head_noun(np) in lx.ON_NOUNS else "in"

    def _move(self, np: str) -> tuple[str, str]:
        verbs = lx.MOVE + (lx.MOVE_ENCLOSED if self._enclosed(np) else ()) + (
            lx.MOVE_LEVEL if lx.head_noun(np) in lx.LEVEL_NOUNS else ())
        return self.choose.pick(prefer_first(self._ground(verbs), 0.3))

    def _enter_words(self, np: str, words: Sequence[str]) -> Sequence[str]:
        if self._enclosed(np):
            return words
        return [w for w in words if not any(k in w for k in ("enter", "into", " in"))] or words

    def go(self, name: str) -> str:
        actions = self._actions(name)
        if actions:
            return self._generic_object(self.choose.pick(actions))
        np = self.np(name)
        return f"{self._move(np)[0]} {np}"

    def _generic_object(self, action: str) -> str:
        """"push the chair into …", or as people who were not told its name say it, "push the
        object into …" (one-word verbs only; FirstChoice keeps the action)."""
        verb, sep, rest = action.partition(" the ")
        if not sep or " " in verb or not self.choose.pick((False, True)):
            return action
        return f"{verb} {self.choose.pick(lx.GENERIC_OBJECTS)} {rest.partition(' ')[2]}"

    def going(self, name: str) -> str:
        actions = self._actions(name)
        if actions:
            return lx.gerund(self._generic_object(self.choose.pick(actions)))
        np = self.np(name)
        return f"{self._move(np)[1]} {np}"

    def slot(self, kind: str, names: Sequence[str]) -> str:
        if kind == "np":
            return self.np(names[0])
        if kind in ("go", "going"):
            return self.go(names[0]) if kind == "go" else self.going(names[0])
        np = self.np(names[0]) if names else ""
        if kind == "reach":
            return f"{self.choose.pick(lx.ARRIVE)} {np}"
        if kind == "reaching":
            return f"{self.choose.pick(lx.ARRIVING)} {np}"
        if kind == "reached":
            return f"{self.choose.pick(lx.REACHED)} {np}"
        if kind == "or_done":
            return self.choose.pick(lx.OR_DONE)
        if kind in ("avoid", "avoiding"):
            return f"{self.choose.pick(lx.AVOID)[kind == 'avoiding']} {np}"
        if kind in ENTER_SLOTS:  # verbs of going into a place, by how the slot phrases them
            lead, words = ENTER_SLOTS[kind]
            return f"{lead}{self.choose.pick(self._enter_words(np, words))} {np}"
        if kind in ("through", "passing"):
            return f"{self.choose.pick(lx.THROUGH)[kind == 'passing']} {np}"
        if kind in ("stay", "staying"):
            verb = self.choose.pick(lx.STAY)[kind == "staying"].format(prep=self._prep(np))
            return f"{verb} {np}"
        if kind in ("leave", "leaving"):
            return f"{self.choose.pick(self._ground(lx.LEAVE))[kind == 'leaving']} {np}"
        if kind == "others":
            return self._others(names[0])
        if kind == "not":
            return cx.say_not_room(np, cx.room_adjective(self.domain, names[0]), self.choose)
        if kind == "rest":
            return self._rest(names)
        if kind == "start":
            return self.np(self.choose.pick([r for r in self.rooms if r not in names]))
        if kind == "then":
            return self.choose.pick(lx.THEN)
        if kind in ("np_or", "go_or", "going_or"):
            return self._disjunction(kind, names)
        raise TemplateError(f"unknown slot {{{kind}}}")

    def _disjunction(self, kind: str, names: Sequence[str]) -> str:
        first, second = self.np(names[0]), self.np(names[1])
        phrase = f"{first} or {second}"
        # "the blue room or the red room" → "the blue or red room" (shared determiner and head)
        w1, w2 = first.split(), second.split()
        if len(w1) == len(w2) == 3 and w1[0] == w2[0] and w1[2] == w2[2] and self.choose.pick((False, True)):
            phrase = f"{w1[0]} {w1[1]} or {w2[1]} {w1[2]}"
        if kind == "np_or":
            return phrase
        verb = self._move(first)[kind == "going_or"]
        return f"{verb} {'either ' if self.choose.pick((False, True)) else ''}{phrase}"

    def _rest(self, names: Sequence[str]) -> str:
        rest = [r for r in self.rooms if r not in names]
        if len(rest) == 2:
            return self._disjunction("np_or", rest)
        return cx.word_list([self.np(r) for r in rest], "or", self.choose)

    def level_mates(self, name: str) -> list[str]:
        """The other storeys of ``name``'s building (the APs sharing its storey tag), or []."""
        ap = self.domain.ap(name)
        if lx.head_noun(ap.phrase) not in lx.LEVEL_NOUNS:
            return []
        tags = set(ap.tags)
        return [o.name for o in self.domain.aps
                if o.name != name and tags & set(o.tags) and lx.head_noun(o.phrase) in lx.LEVEL_NOUNS]

    def _others(self, name: str) -> str:
        mates = [self.domain.ap(m).phrase for m in self.level_mates(name)]
        if not mates:
            raise TemplateError(f"{{others}} needs a storey with other storeys, got {name!r}")
        words = [m.split() for m in mates]
        shared = all(len(w) == 3 and w[0] == words[0][0] and w[2] == words[0][2] for w in words)
        if len(mates) > 1 and shared and self.choose.pick((False, True)):
            # "the first floor", "the third floor" → "the first and third floors"
            head = words[0][2] + self.choose.pick(("s", ""))
            return f"{words[0][0]} {' , '.join(w[1] for w in words[:-1])} and {words[-1][1]} {head}"
        return " , ".join(mates[:-1]) + (" and " if len(mates) > 1 else "") + mates[-1]

    def fillable(self, template: str, roles: Mapping[str, str]) -> bool:
        """Can ``template`` be said of these roles ({others:b} needs b to be a storey; "fly"
        needs a flying robot)?"""
        if not self.aerial and _flies(template):
            return False
        for m in SLOT.finditer(template):
            if m.group(1) == "others" and not all(
                    r in roles and self.level_mates(roles[r]) for r in (m.group(2) or "").split(",")):
                return False
            if m.group(1) in ("not", "rest") and not all(
                    r in roles and roles[r] in self.rooms for r in (m.group(2) or "").split(",")):
                return False
            if m.group(1) == "start" and not [
                    r for r in self.rooms if r not in {roles.get(x) for x in (m.group(2) or "").split(",")}]:
                return False  # no partition, or no room left to start in
        return True

    # --- templates ----------------------------------------------------------
    def fill(self, template: str, roles: Mapping[str, str]) -> str:
        def one(m: re.Match) -> str:
            kind, arg = m.group(1), m.group(2)
            if kind == "chain":
                return self._chain(roles)
            if arg is None and kind in roles:  # bare {a}
                return self.np(roles[kind])
            names = []
            for role in (arg.split(",") if arg else []):
                if role not in roles:
                    raise TemplateError(f"template {template!r} uses role {role!r}, bound: {sorted(roles)}")
                names.append(roles[role])
            return self.slot(kind, names)

        return " ".join(SLOT.sub(one, template).split())

    def _chain(self, roles: Mapping[str, str]) -> str:
        ordered = [roles[k] for k in sorted(roles, key=lambda r: int(r[1:]))]
        parts = [self.go(ordered[0])]
        for name in ordered[1:]:
            parts.append(f", {self.choose.pick(lx.THEN)} {self.go(name)}")
        return " ".join(parts)
