"""``nl2ltl-ros domains``: list the task domains, their APs and LTL structures."""

from __future__ import annotations

import argparse
import json
import sys

HELP = "list the task domains, their atomic propositions and LTL structures"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("names", nargs="*", metavar="DOMAIN", help="only these domains (default: all)")
    p.add_argument("--json", action="store_true", help="machine-readable output")


#: past this many assignments the domain's formula count is the structures' sum (repeats across
#: structures not removed): building 136k formulas of an 8-place, 5-slot domain took 12 s
EXACT_COUNT_LIMIT = 20_000


def _describe(dom) -> dict:
    per_structure = [len(s.assignments()) for s in dom.structures]
    total = len(dom.formulas) if sum(per_structure) <= EXACT_COUNT_LIMIT else sum(per_structure)
    return {
        "name": dom.name,
        "description": dom.description,
        "raw_syntax": dom.raw_syntax.value,
        "formulas": total,
        "atomic_propositions": [
            {"name": a.name, "letter": a.letter, "phrase": a.phrase, "tags": list(a.tags)} for a in dom.aps
        ],
        "structures": [
            {"name": s.name, "template": s.template_text, "formulas": n}
            for s, n in zip(dom.structures, per_structure)
        ],
    }


def run(args: argparse.Namespace) -> int:
    from ..domain import DomainError, list_domains, load_domain

    try:
        doms = [load_domain(n) for n in (args.names or list_domains())]
    except DomainError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps([_describe(d) for d in doms], indent=2))
        return 0
    for d in doms:
        info = _describe(d)
        print(f"{d.name}: {d.description}")
        print(f"  raw syntax: {info['raw_syntax']}; {info['formulas']} formulas")
        print("  atomic propositions:")
        for a in info["atomic_propositions"]:
            letter = f" [{a['letter']}]" if a["letter"] else ""
            print(f"    {a['name']}{letter}: {a['phrase']}")
        print("  structures:")
        for s in info["structures"]:
            print(f"    {s['name']}: {s['template']} ({s['formulas']} formulas)")
    return 0
