"""The pattern catalogue's formulas against their English definitions.

Each definition is written here a second time, as a plain Python predicate on a lasso word
(prefix, then a loop repeated forever), and compared with the catalogue formula evaluated by
the trace evaluator on random lassos; the blind set's gold formulas, expanded by someone who
only had the definitions, are compared with the catalogue by Spot.
"""

from __future__ import annotations

import json
import random
from pathlib import Path

import pytest

from nl2ltl_ros.lifted.catalogue import CATALOGUE, MAX_PLACES, SLOTS, instances, pattern
from nl2ltl_ros.lifted.patterns import MAX_REFERENCES, PATTERNS, PLACEHOLDERS, lifted_domain
from nl2ltl_ros.ltl.ast import Atom, ac_key, atoms, substitute
from nl2ltl_ros.ltl.infix import parse_infix
from nl2ltl_ros.ltl.trace import evaluate

BLIND = Path(__file__).resolve().parents[2] / "benchmarks" / "data" / "harbour_blind.jsonl"


# --- lasso words --------------------------------------------------------------------------
def random_lasso(rng: random.Random, places: list[str]):
    n = rng.randint(1, 7)
    word = []
    for _ in range(n):
        u = rng.random()
        if u < 0.15:
            word.append(frozenset())
        elif u < 0.9:
            word.append(frozenset([rng.choice(places)]))
        else:
            word.append(frozenset(rng.sample(places, min(2, len(places)))))
    return word, rng.randrange(n)


def unroll(word, loop, times):
    return list(word) + list(word[loop:]) * times


def succ(i, word, loop):
    return i + 1 if i + 1 < len(word) else loop


def future(i, word, loop):
    """Positions reachable from i (i included), as indices of the lasso."""
    return set(range(i, len(word))) | set(range(loop, len(word)))


def first(x, seq):
    return next((i for i, w in enumerate(seq) if x in w), None)


def subsequence(places, seq, start=0):
    i = start
    for x in places:
        while i < len(seq) and x not in seq[i]:
            i += 1
        if i == len(seq):
            return False
    return True


def stays(x, word, loop):
    """Separate stays in x on the infinite word (a large number for infinitely many)."""
    body = word[loop:]
    if any(x in w for w in body) and not all(x in w for w in body):
        return 10 ** 6
    seq = unroll(word, loop, 2)
    count, inside = 0, False
    for w in seq:
        if x in w and not inside:
            count += 1
        inside = x in w
    return count


# --- the definitions, in Python ----------------------------------------------------------
def d_visit(s, w, l):
    return all(any(x in v for v in w) for x in s)


def d_sequenced(s, w, l):
    return subsequence(s, unroll(w, l, len(s) + 1))


def d_ordered(s, w, l):
    seq = unroll(w, l, len(s) + 1)
    if not d_sequenced(s, w, l):
        return False
    for a, b in zip(s, s[1:]):  # b never before the first a
        fa, fb = first(a, seq), first(b, seq)
        if fa is None or (fb is not None and fb < fa):
            return False
    return True


def d_patrolling(s, w, l):
    return all(any(x in v for v in w[l:]) for x in s)


def d_seq_patrolling(s, w, l):
    body = w[l:]
    return any(subsequence(s, body * (len(s) + 1), start) for start in range(len(body)))


def d_global(s, w, l):
    return not any(x in v for x in s for v in w)


def d_past(s, w, l):
    a, b = s
    fb = first(b, w + w[l:])
    return fb is not None and not any(a in v for v in (w + w[l:])[:fb])


def d_future(s, w, l):
    a, b = s
    fb = first(b, w)
    return fb is None or not any(a in v for v in unroll(w, l, 1)[fb:])


def d_count(kind, k):
    def d(s, w, l):
        n = stays(s[0], w, l)
        return {"at_most": n <= k, "at_least": n >= k, "exactly": n == k}[kind]
    return d


def d_instant(s, w, l):
    a, b = s
    return all(b in v for v in w if a in v)


def d_delayed(s, w, l):
    a, b = s
    return all(any(b in w[j] for j in future(i, w, l)) for i, v in enumerate(w) if a in v)


def d_prompt(s, w, l):
    a, b = s
    return all(b in w[succ(i, w, l)] for i, v in enumerate(w) if a in v)


def d_bound(s, w, l):
    a, b = s
    return all((a in v) == (b in w[succ(i, w, l)]) for i, v in enumerate(w))


def d_wait(s, w, l):
    a, b = s
    seq = unroll(w, l, 1)
    fb = first(b, seq)
    return fb is not None and all(a in v for v in seq[:fb])


def d_stay(s, w, l):
    return all(s[0] in v for v in w[l:])


DEFINITIONS = {
    "visit": d_visit, "sequenced_visit": d_sequenced, "ordered_visit": d_ordered, "patrolling": d_patrolling,
    "sequenced_patrolling": d_seq_patrolling, "global_avoidance": d_global, "past_avoidance": d_past,
    "future_avoidance": d_future, "instantaneous_reaction": d_instant, "delayed_reaction": d_delayed,
    "prompt_reaction": d_prompt, "bound_delay": d_bound, "wait": d_wait, "stay": d_stay,
    **{f"{kind}_{k}": d_count(kind, k) for kind in ("at_most", "at_least", "exactly") for k in (1, 2, 3)
       if (kind, k) != ("at_least", 1)},  # at least once is a visit
}


def test_every_pattern_has_a_definition_or_a_blind_cross_check():
    blind_only = {"strictly_ordered_visit", "fair_visit", "ordered_patrolling", "strictly_ordered_patrolling",
                  "fair_patrolling"}
    assert {p.name for p in CATALOGUE} == set(DEFINITIONS) | blind_only


@pytest.mark.parametrize("name", sorted(DEFINITIONS))
def test_the_formula_means_the_definition_on_random_lassos(name):
    p = pattern(name)
    rng = random.Random(name)
    for n in p.places:
        if n > 3:
            continue
        f = parse_infix(p.template(n))
        slots = list(SLOTS[:n])
        universe = slots + ["z"]  # a place outside the pattern
        for _ in range(400):
            w, l = random_lasso(rng, universe)
            assert evaluate(f, w, l) == DEFINITIONS[name](slots, w, l), (name, n, w, l)


def _first_appearance(f):
    out = []

    def walk(g):
        if isinstance(g, Atom):
            if g.name not in out:
                out.append(g.name)
        for child in (getattr(g, "operand", None), getattr(g, "left", None), getattr(g, "right", None)):
            if child is not None:
                walk(child)

    walk(f)
    return substitute(f, {a: Atom(s) for a, s in zip(out, SLOTS)})


FAMILY = {"upper_restricted_avoidance": "at_most", "lower_restricted_avoidance": "at_least",
          "exact_restricted_avoidance": "exactly"}


def test_blind_gold_formulas_are_catalogue_instances():
    """Someone who saw only the definitions expanded them to LTL; Spot finds each of their
    formulas equivalent to the catalogue's instance of that family."""
    from nl2ltl_ros.ltl.spot_bridge import equivalent, parse_spot

    rows = [json.loads(x) for x in BLIND.read_text(encoding="utf-8").splitlines() if x.strip()]
    by_family: dict[str, list] = {}
    for inst in instances():
        if len(inst.parts) == 1:
            name = inst.parts[0][0]
            fam = next((f for f, prefix in FAMILY.items() if name.startswith(prefix)), name)
            by_family.setdefault(fam, []).append(_first_appearance(parse_infix(inst.template)))
    by_family["lower_restricted_avoidance"].append(parse_infix("F a"))  # "at least once" is a visit
    checked = 0
    for row in rows:
        if row["family"] in ("combination", "unsupported"):
            continue
        gold = _first_appearance(parse_spot(row["ltl"]))
        options = [g for g in by_family[row["family"]] if atoms(g) == atoms(gold)]
        assert any(equivalent(gold, g) for g in options), (row["id"], row["ltl"])
        checked += 1
    assert checked >= 800


def test_the_library_carries_every_instance_up_to_five_places():
    assert MAX_REFERENCES == MAX_PLACES == 5 and len(PLACEHOLDERS) == 5
    library = {parse_infix(t) for _, t in PATTERNS}
    for inst in instances():
        assert parse_infix(inst.template) in library, inst.name
    assert lifted_domain(5).formulas and all(atoms(f) == set(PLACEHOLDERS) for f in lifted_domain(5).formulas)


def test_the_documented_table_is_the_catalogue():
    """docs/patterns.md shows each pattern's formula; it must be the catalogue's, not a copy
    that drifted."""
    import re

    from nl2ltl_ros.ltl.spot_bridge import parse_spot

    doc = (Path(__file__).resolve().parents[2] / "docs" / "patterns.md").read_text(encoding="utf-8")
    by_name = {i.name: i for i in instances()}
    shown = re.findall(r"^\| \w+ \| `([\w+]+)` \| [\d–]+ \| `([^`]+)` \|", doc, flags=re.M)
    assert len(shown) == len(CATALOGUE) + 1
    for name, ltl in shown:
        # Spot's parser merges repeated & operands: equal up to &/| order and repetition
        assert ac_key(parse_spot(ltl.replace("\\|", "|"))) == ac_key(parse_infix(by_name[name].template)), name
