"""A domain's ``value_names`` (pick: red is also "orange") and the room-partition "only through"
wordings: declared, checked, said where they belong and nowhere else.

The colour oracle reads a pick command as a person would (the colours it keeps), with a
declared other name read as the colour it names; it knows nothing of the templates.
"""

from __future__ import annotations

import copy
import random
import re

import pytest
import yaml

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.domain.loader import DomainError, domain_from_dict, domains_dir
from nl2ltl_ros.ltl import parse_infix
from nl2ltl_ros.synthesis import SynthesisConfig, backtranslate, synthesize
from nl2ltl_ros.synthesis import names as nm
from nl2ltl_ros.synthesis import phrasebook
from nl2ltl_ros.synthesis.paraphrase.rules import RulesConfig, RulesParaphraser
from nl2ltl_ros.synthesis.realise import RandomChoice, Realiser

from test_complements import PICK_COLOURS as COLOURS  # the one colour oracle, shared
from test_complements import kept_colours

PICK_APS = {"A": None, "R": "red", "B": "blue", "Y": "yellow", "C": "green"}


def _pick_data() -> dict:
    return yaml.safe_load((domains_dir() / "pick.yaml").read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def pick_rows():
    rows = []
    for seed in range(3):
        rows += synthesize(load_domain("pick"), SynthesisConfig(per_sentence=10, seed=seed), progress=False)[0]
    return rows


def test_the_loader_keeps_pick_s_other_names_and_a_domain_without_them_has_none():
    assert load_domain("pick").value_names == (("red", ("orange", "pink", "peach")),)
    assert load_domain("drone").value_names == () and load_domain("cleanup").value_names == ()


@pytest.mark.parametrize("spec,why", [
    ({"purple": ["violet"]}, "no AP says"),                 # a typo'd or absent value
    ({"red": ["blue"]}, "already a word"),                  # would make red and blue one colour
    ({"red": ["orange"], "green": ["orange"]}, "already a word"),  # one name, two values
    ({"red": "orange"}, "needs a list"),
    ({"red": []}, "needs a list"),
    ({"red": ["or4nge"]}, "must be words"),
    (["red", "orange"], "must be a mapping"),
])
def test_the_loader_refuses_malformed_value_names(spec, why):
    data = _pick_data()
    data["value_names"] = spec
    with pytest.raises(DomainError, match=why):
        domain_from_dict(data)


def test_a_declared_name_replaces_whole_words_only_and_the_same_everywhere():
    value_names = (("red", ("orange", "pink")),)
    text = "pick up all but the red cubes , leave the red ones , not the reddish or bored ones"
    out = nm.rename_values(text, value_names, random.Random(0), rate=1.0)
    name = "orange" if "orange" in out else "pink"
    assert out == text.replace(" red ", f" {name} ")
    rng = random.Random(5)
    state = rng.getstate()
    assert nm.rename_values("the blue cubes", value_names, rng, rate=1.0) == "the blue cubes"
    assert rng.getstate() == state, "a command without the word draws nothing"
    assert nm.rename_values(text, value_names, random.Random(0), rate=0.0) == text


def test_pick_says_orange_for_red_sometimes_and_the_colours_keep_their_meaning(pick_rows):
    dom = load_domain("pick")
    names = {n: w for w, ns in dom.value_names for n in ns}
    said = {"red": 0, "other": 0}
    for row in pick_rows:
        excluded = PICK_APS[row["raw"].split()[-1]]
        expected = COLOURS - {excluded} if excluded else COLOURS
        assert kept_colours(row["natural"], names) == expected, row
        words = set(re.findall(r"[a-z']+", row["natural"]))
        alias = words & set(names)
        assert not (alias and "red" in words), f"one name per command: {row['natural']}"
        if row["source"] == "backtranslation":
            assert not alias, "back-translation keeps the domain's own words"
        elif "red" in words or alias:
            said["other" if alias else "red"] += 1
    assert said["other"] > 0, "the other names are said"
    assert said["red"] > said["other"], "the domain's own word stays the majority"


def test_complements_listing_the_kept_values_say_orange_for_red(pick_rows):
    listed = [r["natural"] for r in pick_rows if r["raw"].endswith("Y F Y")
              and re.search(r"\b(orange|pink|peach)\b", r["natural"]) and "yellow" not in r["natural"]]
    assert listed, "non-yellow said as 'the blue , orange and green cubes'"
    excepting = [r["natural"] for r in pick_rows if r["raw"].endswith("R F R")
                 and re.search(r"\b(not|but|except|non)\b.{0,12}\b(orange|pink|peach)\b", r["natural"])]
    assert excepting, "non-red said as 'all but the orange ones'"


def test_noise_never_garbles_a_declared_name():
    para = RulesParaphraser(load_domain("pick"), RulesConfig(noise=1.0))
    assert {"orange", "pink", "peach"} <= para.protected


def _sequence_outputs(domain_name: str, text: str, n: int = 40):
    dom, f = load_domain(domain_name), parse_infix(text)
    out = []
    for seed in range(4):
        out += RulesParaphraser(dom, RulesConfig(seed=seed, noise=0.0)).paraphrase(backtranslate(f, dom), f, n)
    return out


def test_cleanup_says_only_through_a_for_a_then_b_and_a_comes_first():
    outs = _sequence_outputs("cleanup", "F(yellow_room & F blue_room)")
    only = [p.text for p in outs if re.search(r"\bonly\b", p.text)]
    assert only, "the room partition says 'go to b but only through a'"
    for t in only:  # the room after "through" / "via" / "by" is the one crossed first
        marked = re.search(r"\b(?:through|via|by)\b[^,]*?\b(yellow|blue)\b", t)
        assert marked and marked.group(1) == "yellow", t


def test_every_only_wording_names_the_room_crossed_first_after_through_via_or_by():
    dom = load_domain("cleanup")
    roles = {"a": "yellow_room", "b": "blue_room", "c": "green_room"}
    for kind in ("sequence_rooms", "either_then_rooms"):
        for template in phrasebook.PHRASEBOOK[kind]:
            for seed in range(8):
                text = Realiser(dom, RandomChoice(random.Random(seed))).fill(template, roles)
                marked = re.search(r"\b(?:through|via|by)\b[^,]*?\b(yellow|blue|green)\b", text)
                assert marked and marked.group(1) == "yellow", (template, text)


def test_cleanup_avoid_said_with_only_always_negates_the_avoided_room():
    outs = _sequence_outputs("cleanup", "F blue_room & G !red_room", n=60)
    for p in outs:
        if re.search(r"\bonly\b", p.text) and "red" in p.text:
            negated = (r"(?:\bnot|\bnon|n't|\bthan|\bother|\bexcept)\b[^,]{0,25}\bred\b"
                       r"|\bbut (?:the )?(?:room painted )?red\b")
            assert re.search(negated, p.text), p.text


@pytest.mark.parametrize("domain_name", ["drone", "office"])
def test_mixed_places_never_reach_the_new_wordings_and_their_corpus_is_unchanged(domain_name, monkeypatch):
    dom = load_domain(domain_name)
    formulas = dom.formulas[:: max(1, len(dom.formulas) // 60)]
    config = SynthesisConfig(per_sentence=3, seed=1)
    before = synthesize(dom, config, progress=False, formulas=formulas)[0]
    book = copy.deepcopy(phrasebook.PHRASEBOOK)
    for key in ("sequence_rooms", "either_then_rooms", "visit_avoid_rooms"):
        book[key] = ("SENTINEL {a}",) * 50
    monkeypatch.setattr("nl2ltl_ros.synthesis.paraphrase.rules.PHRASEBOOK", book)

    def refuse(*args, **kwargs):
        raise AssertionError("a domain without value_names renamed a value")

    monkeypatch.setattr(nm, "rename_values", refuse)
    after = synthesize(dom, config, progress=False, formulas=formulas)[0]
    assert after == before
    assert not any("SENTINEL" in r["natural"] or re.search(r"\bbut only (?:through|via)\b", r["natural"])
                   for r in after)
