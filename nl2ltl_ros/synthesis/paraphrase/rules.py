"""The embedded, offline paraphraser: a rule-based augmenter for robot commands.

For a sentence and the formula it means, each paraphrase is built in layers:

1. *Content* — one of: an idiom realisation from :mod:`..phrasebook` (verbs,
   connectives, "before B, A" / "B via A" orders, referring expressions from
   the domain's AP descriptions), a human template of the structure with
   content-word synonyms, the source sentence itself with synonyms, or the
   compositional back-translation with sampled words (any other formula).
2. *Reordering* of a commutative operator (∨ in "a or b, then c"): the row is
   labelled with the reordered formula when the domain has it, so mention
   order keeps matching label order as in the human data.  ∧ reorders
   ("avoid b and go to a") live in the templates; they keep the label.
3. *Register* — imperative, polite, narrative or terse.
4. *Noise* (probability ``noise``) — typos, dropped articles or punctuation.

Every choice comes from one ``random.Random`` seeded by (seed, sentence,
formula), so the output is deterministic under a seed and independent of the
order sentences are processed in.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from ...domain import Domain
from ...ltl import parse_infix
from ...ltl.ast import Formula, atoms, rename_atoms
from .. import complements as cx
from .. import lexicon as lx
from .. import names as nm
from ..backtranslate import BackTranslator
from ..frames import match_frame
from ..phrasebook import PHRASEBOOK
from ..realise import RandomChoice, Realiser
from ..templates import structure_assignment, template_sentence
from . import noise as nz
from .base import Paraphrase


@dataclass(frozen=True)
class RulesConfig:
    seed: int = 0
    noise: float = 0.1          # probability that a paraphrase gets user noise
    synonym_rate: float = 0.5   # per matched content word, in template/source text
    #: register probabilities: imperative, polite, narrative, terse (rest: imperative)
    polite: float = 0.15
    narrative: float = 0.1
    terse: float = 0.08
    contraction: float = 0.3    # "do not" → "don't" / "do n't"
    ending: float = 0.04        # "… and stop" after a command that ends at a goal
    exception: float = 0.3      # "all the cubes , but leave the red ones" for "any non red cubes"
    value_name: float = nm.RATE  # a value's other name said for it (domain value_names, names.py)
    #: in a room partition, a visit said with the room it starts in ("leave the red room and go
    #: to a", phrasebook visit_from); no draw in other domains
    start_room: float = 0.15
    #: attempts per requested paraphrase before giving up on distinct ones
    attempts_per_output: int = 12

    def __post_init__(self) -> None:
        for name in ("noise", "synonym_rate", "polite", "narrative", "terse", "contraction", "ending", "exception",
                     "value_name", "start_room"):
            v = getattr(self, name)
            if not 0.0 <= v <= 1.0:
                raise ValueError(f"RulesConfig.{name} must be in [0, 1], got {v}")
        if self.polite + self.narrative + self.terse > 1.0:
            raise ValueError("RulesConfig: polite + narrative + terse must not exceed 1")


class RulesParaphraser:
    name = "rules"

    def __init__(self, domain: Domain, config: RulesConfig = RulesConfig()):
        self.domain, self.config = domain, config
        texts = [d for ap in domain.aps for d in ap.descriptions + ap.actions] + [ap.phrase for ap in domain.aps]
        self.protected = nz.protected_words(texts + list(nm.name_words(domain)))
        self.complements, self.rooms = cx.complement_classes(domain), cx.room_partition(domain)
        if self.complements or self.rooms:  # their exceptions' words carry logic there
            self.protected = self.protected | lx.EXCEPTION_WORDS

    # --- layers -------------------------------------------------------------
    def content(self, source: str, f: Formula, rng: random.Random) -> tuple[str, Formula]:
        choose = RandomChoice(rng)
        frame = match_frame(f)
        options = ["source"]
        if frame is not None:
            options += ["frame"] * 6
        has_template = template_sentence(self.domain, f, choose) is not None
        if has_template:
            options += ["template"] * (2 if frame is not None else 8)
        if frame is None and not has_template:
            options += ["compositional"] * 2
        kind = rng.choice(options)
        if kind == "frame":
            roles, label = dict(frame.roles), f
            for x, y in frame.swaps:
                if rng.random() < 0.5:
                    swapped = rename_atoms(f, {roles[x]: roles[y], roles[y]: roles[x]})
                    if swapped in self.domain.formula_set or f not in self.domain.formula_set:
                        roles[x], roles[y], label = roles[y], roles[x], swapped
            realiser = Realiser(self.domain, choose)
            pool = self.templates(frame.kind, roles)
            if self.starts(frame.kind, roles) and rng.random() < self.config.start_room:  # drone: no draw
                pool = PHRASEBOOK[f"{frame.kind}_from"]
            templates = [t for t in pool if realiser.fillable(t, roles)]
            return realiser.fill(rng.choice(templates), roles), label
        if kind == "template":
            text = self.excepting(f, choose) or template_sentence(self.domain, f, choose) or source
            return nz.substitute_synonyms(text, rng, self.config.synonym_rate), f
        if kind == "compositional":
            return BackTranslator(self.domain, choose)(f), f
        return nz.substitute_synonyms(source.lower(), rng, self.config.synonym_rate), f

    def excepting(self, f: Formula, choose: RandomChoice) -> str | None:
        """With probability ``exception``, a formula over "any non x <noun>" said as its template
        over "any <noun>" with x excepted ("… and put them in the crate , but leave the red ones")."""
        found = structure_assignment(self.domain, f) if self.complements else None
        if not found or not found[0].english:
            return None
        structure, assignment = found
        roles = [r for r, ap in assignment.items() if ap in self.complements and self.complements[ap].universe]
        if len(roles) != 1 or choose.rng.random() >= self.config.exception:
            return None
        c = self.complements[assignment[roles[0]]]
        realiser = Realiser(self.domain, choose)
        realiser.name_values = False  # not "the red , blue and green cubes , but leave the red ones"
        # said of every <noun>, or of the values kept named ("the blue , yellow and green cubes ,
        # ignoring the red ones"): both except x
        realiser.listed = choose.pick((False, True))
        keep = assignment if realiser.listed else {**assignment, roles[0]: c.universe}
        return cx.say_exception(c, realiser.fill(choose.pick(structure.english), keep), choose)

    def starts(self, kind: str, roles: dict[str, str]) -> bool:
        """May this frame be said with the room the robot starts in (a room partition's visit of
        a room; then with probability ``start_room``)?"""
        return bool(self.rooms) and kind == "visit" and roles.get("a") in self.rooms

    def templates(self, kind: str, roles: dict[str, str]) -> tuple[str, ...]:
        """The frame's phrasings; F(a & !b) also takes "always avoid b" / "never b" wordings
        where the domain cannot say F a & G !b (people use them for the formula it has)."""
        if kind == "visit_while_not":
            strict = parse_infix(f"F {roles['a']} & G !{roles['b']}")
            if strict not in self.domain.formula_set:
                return PHRASEBOOK[kind] + PHRASEBOOK["visit_while_never"]
        in_rooms = bool(self.rooms) and all(r in self.rooms for r in roles.values())
        if kind == "visit_avoid_always" and in_rooms:
            return PHRASEBOOK[kind] + PHRASEBOOK["visit_avoid_rooms"]
        if kind in ("sequence", "either_then") and in_rooms:  # "… but only through a"; "go to a , go to b"
            return PHRASEBOOK[kind] + PHRASEBOOK[f"{kind}_rooms"] + PHRASEBOOK.get(f"{kind}_side_by_side", ())
        return PHRASEBOOK[kind]

    def register(self, text: str, rng: random.Random) -> str:
        c, r = self.config, rng.random()
        if r < c.polite:
            return nz.polite(text, rng)
        if r < c.polite + c.narrative:
            return nz.narrative(text, rng)
        if r < c.polite + c.narrative + c.terse:
            return nz.terse(text, rng)
        return text

    def endings(self, label: Formula) -> tuple[str, ...]:
        """Closings after a command that ends at a goal; "and stop once inside" where every place
        it names is a room of a partition (a domain of mixed places keeps the plain ones)."""
        rooms = self.rooms and all(a in self.rooms for a in atoms(label))
        return lx.ENDINGS + (lx.ENDINGS_INSIDE if rooms else ())

    def one(self, source: str, f: Formula, rng: random.Random) -> Paraphrase:
        text, label = self.content(source, f, rng)
        if self.domain.value_names:  # "every cube that is not orange" (no draws elsewhere)
            text = nm.rename_values(text, self.domain.value_names, rng, self.config.value_name)
        text = self.register(nz.tidy(text), rng)
        if rng.random() < self.config.contraction:
            text = nz.contract(text, rng)
        if rng.random() < self.config.ending and (frame := match_frame(label)) and frame.kind in lx.ENDS_AT_GOAL:
            text = f"{text.rstrip(' .?')} {rng.choice(self.endings(label))}"
        if rng.random() < self.config.noise:
            text = nz.add_noise(text, rng, self.protected)
        if rng.random() < 0.3:
            text = f"{text} ."
        return Paraphrase(nz.tidy(text), label)

    # --- interface ------------------------------------------------------------
    def paraphrase(self, source: str, formula: Formula, n: int) -> list[Paraphrase]:
        if n <= 0:
            return []
        self.domain.check_atoms(formula)
        rng = random.Random(f"{self.config.seed}|{source}|{formula!r}")
        seen = {nz.tidy(source)}
        out: list[Paraphrase] = []
        for _ in range(n * self.config.attempts_per_output):
            p = self.one(source, formula, rng)
            key = p.text.rstrip(" .")
            if p.text and key not in seen:
                seen.add(key)
                out.append(p)
                if len(out) == n:
                    break
        return out
