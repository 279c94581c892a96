"""The lifted pattern library: LTL structures over placeholders instead of APs.

A lifted formula names its referring expressions by order of first mention in
the command: ``alpha`` is the first place or object the command names, ``bravo``
the second, and so on, whatever the formula's order (``go to B after A`` is
``F(bravo & F alpha)``).  The library holds the three datasets' structures and
the robotic-mission pattern catalogue (:mod:`.catalogue`: visits, surveillance,
avoidance, reactions, wait, stay, and their combinations with avoidance, up to
five places), so one model covers every domain whose tasks use them; a domain's
own names never reach the model.

The library is data in the same shape as a domain file, so it is a
:class:`~nl2ltl_ros.domain.Domain` ("lifted") and every parser, printer,
constraint and the trainer work on it unchanged.
"""

from __future__ import annotations

from functools import lru_cache

from ..domain import Domain
from ..domain.loader import domain_from_dict
from .catalogue import MAX_PLACES, SLOTS, instances

#: placeholder atoms, in order of first mention (one word each for the tokenizer)
PLACEHOLDERS = ("alpha", "bravo", "charlie", "delta", "echo")
#: the most referring expressions one lifted command may carry
MAX_REFERENCES = MAX_PLACES
LIFTED_DOMAIN = "lifted"

#: the three datasets' structures (name, template over slot letters)
DATASET_PATTERNS: tuple[tuple[str, str], ...] = (
    ("visit", "F a"),
    ("sequenced_visit", "F(a & F b)"),
    ("sequenced_visit_3", "F(a & F(b & F c))"),
    ("unordered_visits", "F a & F b"),
    ("unordered_visits_3", "F a & F b & F c"),
    ("visit_either", "F(a | b)"),
    ("visit_and_always", "F a & G b"),        # go to a, staying in b the whole time
    ("visit_while_avoiding", "F(a & !b)"),    # be in a and not in b
    ("avoid_until", "!a U b"),                 # keep out of a until b
    ("visit_and_avoid", "F a & G !b"),        # go to a, never go to b
    ("either_then_visit", "F((a | b) & F c)"),
    ("patrol", "G F a & G F b"),
    ("response", "G(a -> F b)"),
    ("avoid", "G !a"),
    ("stay", "F G a"),
    ("until", "a U b"),
    ("scan_and_pick", "G((a U !b) & F b)"),  # keep doing a until b shows up, then get b (pick)
)


def _library() -> tuple[tuple[str, str], ...]:
    """The dataset structures, then every catalogue instance whose formula they lack."""
    from ..ltl.infix import parse_infix

    seen = {parse_infix(t) for _, t in DATASET_PATTERNS}
    out = list(DATASET_PATTERNS)
    for inst in instances():
        f = parse_infix(inst.template)
        if f not in seen:
            seen.add(f)
            out.append((inst.name, inst.template))
    return tuple(out)


#: (name, template over slot letters a…e); the template's letters are the pattern's slots
PATTERNS: tuple[tuple[str, str], ...] = _library()
_SLOTS = SLOTS


def pattern_slots(template: str) -> int:
    """How many placeholders a template uses."""
    from ..ltl.ast import atoms
    from ..ltl.infix import parse_infix

    return len(atoms(parse_infix(template)) & set(_SLOTS))


def lifted_domain_dict(references: int | None = None) -> dict:
    """The library as a domain file's mapping.  With ``references`` = k, only the
    patterns with exactly k slots, filled with the first k placeholders (the
    formulas a command naming k things can mean); otherwise every pattern."""
    structures = []
    for name, template in PATTERNS:
        k = pattern_slots(template)
        if references is not None and k != references:
            continue
        pool = list(PLACEHOLDERS[: references or MAX_REFERENCES])
        # slots renamed to placeholders by the loader's fill: each slot ranges over the pool
        text = template
        structures.append({"name": name, "template": text,
                           "fill": [{s: pool for s in _SLOTS[:k]}], "distinct": True})
    aps = [{"name": p, "letter": p, "phrase": p, "descriptions": [p], "tags": ["placeholder"]}
           for p in PLACEHOLDERS[: references or MAX_REFERENCES]]
    return {"name": LIFTED_DOMAIN if references is None else f"{LIFTED_DOMAIN}_{references}",
            "description": "lifted LTL pattern library over placeholder atoms",
            "raw_syntax": "prefix", "atomic_propositions": aps, "structures": structures}


@lru_cache(maxsize=None)
def lifted_domain(references: int | None = None) -> Domain:
    """The pattern library as a Domain (see :func:`lifted_domain_dict`)."""
    return domain_from_dict(lifted_domain_dict(references))
