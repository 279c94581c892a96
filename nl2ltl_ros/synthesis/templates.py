"""Human back-translation templates per LTL structure (paper §V-B/C: Cleanup, Pick).

A domain YAML may give a structure ``english:`` templates in the slot language
of :mod:`.realise`, with the structure's placeholders as roles::

    - name: sequenced_visit
      template: "F(a & F b)"
      english: ["{go:a} first , and then {go:b}"]

A formula of that structure is said by filling each template with the APs its
assignment binds.  Templates are checked when a domain is first used, so a
typo in a YAML file is a clear error, not a silent ``{b}`` in the corpus.
"""

from __future__ import annotations

from typing import Optional

from ..domain import Domain, Structure
from ..ltl.ast import Formula
from .realise import SLOT, Chooser, FirstChoice, Realiser, TemplateError


def check_templates(domain: Domain) -> None:
    """Every template names only its structure's placeholders and known slots."""
    realiser = Realiser(domain, FirstChoice())
    for s in domain.structures:
        assignments = s.assignments()
        for t in s.english:
            for m in SLOT.finditer(t):
                kind, args = m.group(1), m.group(2)
                ok = all(r in s.placeholders for r in args.split(",")) if args else (
                    kind in s.placeholders or kind in ("then", "or_done"))
                if not ok:
                    raise TemplateError(
                        f"domain {domain.name!r}, structure {s.name!r}: template {t!r} uses "
                        f"{m.group(0)}; placeholders are {list(s.placeholders)}")
            if assignments:
                realiser.fill(t, assignments[0])  # unknown slot kinds raise here


# Domains hold dicts (unhashable); cache by identity and keep the domain alive with it.
_INDEX: dict[int, tuple[Domain, dict[Formula, tuple[Structure, dict[str, str]]]]] = {}


def _assignment_index(domain: Domain) -> dict[Formula, tuple[Structure, dict[str, str]]]:
    cached = _INDEX.get(id(domain))
    if cached is None or cached[0] is not domain:
        index: dict[Formula, tuple[Structure, dict[str, str]]] = {}
        for s in domain.structures:
            for a in s.assignments():
                index.setdefault(s.instantiate(a), (s, a))
        cached = _INDEX[id(domain)] = (domain, index)
    return cached[1]


def structure_assignment(domain: Domain, f: Formula) -> Optional[tuple[Structure, dict[str, str]]]:
    """The structure generating ``f`` and the APs bound to its placeholders."""
    return _assignment_index(domain).get(f)


def has_templates(domain: Domain, f: Formula) -> bool:
    found = structure_assignment(domain, f)
    return bool(found and found[0].english)


def template_sentences(domain: Domain, f: Formula, chooser: Chooser | None = None) -> list[str]:
    """One sentence per human template of ``f``'s structure ([] when it has none)."""
    found = structure_assignment(domain, f)
    if not found or not found[0].english:
        return []
    structure, assignment = found
    realiser = Realiser(domain, chooser or FirstChoice())
    return [realiser.fill(t, assignment) for t in structure.english]


def template_sentence(domain: Domain, f: Formula, chooser: Chooser) -> Optional[str]:
    """One template, itself chosen by ``chooser``, filled by it (None without templates)."""
    found = structure_assignment(domain, f)
    if not found or not found[0].english:
        return None
    structure, assignment = found
    return Realiser(domain, chooser).fill(chooser.pick(structure.english), assignment)
