"""``nl2ltl-ros ltl``: parse a formula in any supported syntax, print it in the others."""

from __future__ import annotations

import argparse
import json
import sys

HELP = "parse an LTL formula (infix/Spot, prefix or canonical) and print it in other syntaxes"
SYNTAXES = ("infix", "prefix", "canonical", "spot", "raw")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("formula", help="the formula text, e.g. 'F ( blue_room & F ( green_room ) )'")
    p.add_argument("--domain", help="read atoms/letters/phrases from this domain (name or YAML path)")
    p.add_argument("--from", dest="source", default="auto", choices=("auto",) + SYNTAXES,
                   help="syntax of the input (default: try the domain's raw syntax, then the others)")
    p.add_argument("--to", dest="targets", action="append", choices=SYNTAXES,
                   help="output syntax (repeatable; default: all)")
    p.add_argument("--json", action="store_true", help="print a JSON object")


def _render(f, domain, syntax: str) -> str:
    from ..ltl import print_canonical, print_infix, print_prefix, to_spot_string

    if domain is not None:
        return domain.print(f, syntax)
    if syntax in ("infix", "raw"):
        return print_infix(f)
    if syntax == "prefix":
        return print_prefix(f)
    if syntax == "canonical":
        return print_canonical(f)
    return to_spot_string(f)


def _parse(text: str, domain, source: str):
    from ..ltl import parse_canonical, parse_infix, parse_prefix, LTLSyntaxError

    if domain is not None:
        if source == "auto":
            return domain.parse_any(text)[0]
        return domain.parse(text, "infix" if source == "spot" else source)
    parsers = {"infix": parse_infix, "spot": parse_infix, "raw": parse_infix,
               "prefix": parse_prefix, "canonical": parse_canonical}
    if source != "auto":
        return parsers[source](text)
    first = None
    for name in ("infix", "prefix", "canonical"):
        try:
            return parsers[name](text)
        except LTLSyntaxError as e:
            first = first or e
    raise first


def run(args: argparse.Namespace) -> int:
    from ..domain import DomainError, load_domain
    from ..ltl import LTLSyntaxError

    try:
        domain = load_domain(args.domain) if args.domain else None
        f = _parse(args.formula, domain, args.source)
    except DomainError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except LTLSyntaxError as e:
        print(f"error: {e}\n{e.pointer()}", file=sys.stderr)
        return 2
    targets = args.targets or ["infix", "prefix", "canonical", "spot"]
    out = {}
    for t in targets:
        try:
            out[t] = _render(f, domain, t)
        except ValueError as e:  # e.g. an atom without a prefix letter
            out[t] = None
            print(f"warning: cannot print in {t}: {e}", file=sys.stderr)
    if args.json:
        print(json.dumps(out, indent=2))
    elif len(targets) == 1:
        print(out[targets[0]] if out[targets[0]] is not None else "")
    else:
        for t in targets:
            if out[t] is not None:
                print(f"{t:>9}: {out[t]}")
    return 0 if all(v is not None for v in out.values()) else 1
