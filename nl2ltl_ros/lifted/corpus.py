"""Lifted corpus synthesis: real commands from the source domains, lifted by the grounder.

For each source domain the ordinary synthesis pipeline (back-translation + the
rules paraphraser) writes commands over the domain's own APs and structures;
a pseudo-domain of generic referring expressions (:mod:`.nouns`) does the same
over every pattern of the library.  Each row is then lifted by :func:`.grounding.lift`
with its own domain, exactly as a command is lifted at translation time, and its
formula is rewritten over the placeholders.  Rows whose formula names something
the grounder did not find (typo noise, a verb-only mention) are dropped and
counted, so the model only learns from inputs the grounder can produce.
"""

from __future__ import annotations

import random
from collections import Counter
from dataclasses import dataclass, field

from ..domain import Domain, load_domain
from ..domain.loader import domain_from_dict
from ..ltl.ast import Atom, atoms, substitute
from ..ltl.infix import parse_infix
from .catalogue import instances, pair
from .catalogue_english import say
from .grounding import GroundingError, lift, lift_formula
from .nouns import GENERIC_REFERENCES, generic_domain_dict
from .patterns import MAX_REFERENCES, PATTERNS, lifted_domain, pattern_slots

#: catalogue commands per pattern instance, and per place it names beyond the first (longer
#: lists and more orders to learn); noise and register rates as the rules paraphraser's
CATALOGUE_ROWS = 60
CATALOGUE_ROWS_PER_PLACE = 25
CATALOGUE_NOISE = 0.1
#: commands that say two catalogue patterns at once, any two, five places at most (beyond the
#: library's own combinations with avoidance): the model learns conjunction, not a list of pairs
CATALOGUE_PAIRS = 2500
#: patterns too long to say beside another one
_UNPAIRED = ("strictly_ordered_patrolling", "ordered_patrolling", "fair_patrolling", "fair_visit")


@dataclass
class LiftedCorpusReport:
    sources: list = field(default_factory=list)
    rows: int = 0
    rows_by_source: dict = field(default_factory=dict)
    rows_by_pattern: dict = field(default_factory=dict)
    dropped: dict = field(default_factory=dict)


#: human templates for the generic pseudo-domain (slots: nl2ltl_ros/synthesis/realise.py); a pattern
#: without any is back-translated by rule.  Sequences are said in either order, "through" and "via"
#: included (added after an error analysis on cleanup golden-dev: "go through a into b").
GENERIC_TEMPLATES = {
    "sequenced_visit": ["{go:a} {then} {go:b}", "{through:a} to get to {b}", "go through {a} into {b}",
                        "{go:b} via {a}", "{go:b} through {a}", "{go:b} after {going:a}",
                        "before {going:b} , {go:a}", "{go:b} , but first {go:a}"],
}


_GENERIC: list = []


def generic_domain() -> Domain:
    """The generic pseudo-domain with the dataset structures of the library (the catalogue's
    commands are written by :func:`catalogue_rows`, not by back-translation)."""
    from .patterns import DATASET_PATTERNS

    if not _GENERIC:
        structures = [{"name": n, "template": t,
                       **({"english": GENERIC_TEMPLATES[n]} if n in GENERIC_TEMPLATES else {})}
                      for n, t in DATASET_PATTERNS]
        _GENERIC.append(domain_from_dict(generic_domain_dict(structures)))
    return _GENERIC[0]


def _sample_formulas(domain: Domain, per_pattern: int, rng: random.Random) -> list:
    out = []
    for s in domain.structures:
        assignments = s.assignments()
        rng.shuffle(assignments)
        out.extend(s.instantiate(a) for a in assignments[:per_pattern])
    return out


def catalogue_rows(rng: random.Random, per_instance: int = CATALOGUE_ROWS,
                   per_place: int = CATALOGUE_ROWS_PER_PLACE) -> list[dict]:
    """Commands for every catalogue instance over the generic references, said by
    :func:`.catalogue_english.say` and filled by the realiser (domain rows: natural, raw)."""
    from ..synthesis.paraphrase import noise as nz
    from ..synthesis.realise import RandomChoice, Realiser

    gen = generic_domain()
    realiser = Realiser(gen, RandomChoice(rng))
    names = [n for n, *_ in GENERIC_REFERENCES]
    protected = nz.protected_words(t for a in gen.aps for t in (a.phrase, *a.descriptions))
    out = []
    single = [i for i in instances() if len(i.parts) == 1 and i.parts[0][0] not in _UNPAIRED and i.places <= 4]
    pairs = []
    while len(pairs) < CATALOGUE_PAIRS * per_instance // CATALOGUE_ROWS:
        a, b = rng.sample(single, 2)
        if a.places + b.places <= MAX_REFERENCES:
            pairs.append(pair(a, b))
    todo = [(i, per_instance + per_place * (i.places - 1)) for i in instances()] + [(p, 1) for p in pairs]
    for inst, count in todo:
        template = parse_infix(inst.template)
        slots = sorted(atoms(template))
        for _ in range(count):
            roles = dict(zip(slots, rng.sample(names, len(slots))))
            f = substitute(template, {r: Atom(ap) for r, ap in roles.items()})
            text = nz.tidy(realiser.fill(say(inst, rng), roles))
            u = rng.random()
            if u < 0.12:
                text = nz.polite(text, rng)
            elif u < 0.2:
                text = nz.narrative(text, rng)
            elif u < 0.25:
                text = nz.terse(text, rng)
            if rng.random() < 0.3:
                text = nz.contract(text, rng)
            if rng.random() < CATALOGUE_NOISE:
                text = nz.add_noise(text, rng, protected)
            out.append({"natural": " ".join(text.split()), "raw": gen.print(f, "raw"), "pattern": inst.name})
    return out


def lift_rows(rows: list[dict], domain: Domain, report: LiftedCorpusReport, max_rows: int,
              rng: random.Random) -> list[dict]:
    """Lifted ``{"natural", "raw_ltl", "source"}`` rows of one domain's synthesized rows."""
    lifted_dom = lifted_domain()
    out, dropped = [], Counter()
    rows = list(rows)
    rng.shuffle(rows)
    for row in rows:
        if len(out) >= max_rows:
            break
        f = domain.parse(row["raw"], "raw")
        cmd = lift(row["natural"], domain)
        if cmd.problems:
            dropped["ambiguous or unknown mention"] += 1
            continue
        if set(cmd.mapping.values()) != atoms(f) or cmd.references > MAX_REFERENCES:
            dropped["mentions differ from the formula's APs"] += 1
            continue
        try:
            g = lift_formula(f, cmd.mapping)
        except GroundingError:
            dropped["mentions differ from the formula's APs"] += 1
            continue
        out.append({"natural": cmd.text, "raw_ltl": lifted_dom.print(g, "raw"), "source": domain.name})
    for k, v in dropped.items():
        report.dropped[f"{domain.name}: {k}"] = v
    return out


def synthesize_lifted(sources: list[str], *, seed: int = 0, per_pattern: int = 150, per_sentence: int = 10,
                      max_rows_per_source: int = 5000, catalogue: int = CATALOGUE_ROWS,
                      progress: bool = False) -> tuple[list[dict], LiftedCorpusReport]:
    """The lifted training corpus from the named source domains (names or YAML paths), the
    generic references and the pattern catalogue (``catalogue`` commands per instance, more for
    more places).  Deterministic under ``seed``."""
    from ..synthesis import SynthesisConfig, synthesize

    rng = random.Random(seed)
    report = LiftedCorpusReport(sources=list(sources))
    cfg = SynthesisConfig(paraphraser="rules", per_sentence=per_sentence, seed=seed)
    rows: list[dict] = []
    for name in sources:
        dom = load_domain(name)
        synth, _ = synthesize(dom, cfg, progress=progress)
        rows.extend(lift_rows(synth, dom, report, max_rows_per_source, rng))
    gen = generic_domain()
    synth, _ = synthesize(gen, cfg, progress=progress, formulas=_sample_formulas(gen, per_pattern, rng))
    rows.extend(lift_rows(synth, gen, report, max_rows_per_source, rng))
    said = catalogue_rows(rng, catalogue, CATALOGUE_ROWS_PER_PLACE * catalogue // CATALOGUE_ROWS)
    lifted = lift_rows(said, gen, report, len(said), rng)
    rows.extend(dict(r, source="catalogue") for r in lifted)
    seen, unique = set(), []
    for r in rows:
        key = (r["natural"], r["raw_ltl"])
        if key not in seen:
            seen.add(key)
            unique.append(r)
    lifted_dom = lifted_domain()
    report.rows = len(unique)
    report.rows_by_source = dict(Counter(r["source"] for r in unique))
    by_pattern = Counter()
    for r in unique:
        s = lifted_dom.structure_of(lifted_dom.parse(r["raw_ltl"]))
        by_pattern[s.name if s else "other"] += 1
    report.rows_by_pattern = dict(by_pattern)
    return unique, report


__all__ = ["LiftedCorpusReport", "generic_domain", "lift_rows", "synthesize_lifted", "pattern_slots"]
