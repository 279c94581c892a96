"""Storey wordings and the "always avoid" reading of F(a & !b) in the rules paraphraser."""

from __future__ import annotations

import random

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import parse_infix
from nl2ltl_ros.synthesis import backtranslate
from nl2ltl_ros.synthesis.paraphrase.rules import RulesConfig, RulesParaphraser
from nl2ltl_ros.synthesis.realise import RandomChoice, Realiser, TemplateError

FLOORS = ("first", "second", "third")


def _outputs(domain, text: str, seeds=range(6), n: int = 40):
    f = parse_infix(text)
    out = []
    for seed in seeds:
        para = RulesParaphraser(domain, RulesConfig(seed=seed, noise=0.0))
        out += para.paraphrase(backtranslate(f, domain), f, n)
    return f, out


def test_others_names_every_other_storey_and_only_storeys():
    dom = load_domain("drone")
    r = Realiser(dom, RandomChoice(random.Random(0)))
    assert r.level_mates("second_floor") == ["first_floor", "third_floor"]
    assert r.level_mates("blue_room") == [] and r.level_mates("landmark_1") == []
    for _ in range(20):
        said = r.fill("{others:b}", {"b": "second_floor"})
        assert "first" in said and "third" in said and "second" not in said, said
    assert r.fillable("avoid {others:b}", {"b": "third_floor"})
    assert not r.fillable("avoid {others:b}", {"b": "red_room"})
    with pytest.raises(TemplateError):
        r.fill("{others:b}", {"b": "red_room"})


def test_staying_on_a_floor_may_be_said_as_keeping_off_the_other_floors():
    dom = load_domain("drone")
    f, outs = _outputs(dom, "F landmark_1 & G second_floor")
    own = dom.ap("second_floor").descriptions  # "the second floor", "the middle floor", "floor two"
    complement = [p.text for p in outs if not any(d.split()[-1 if d.startswith("the") else 0] in p.text.split()
                                                  and d.split()[-2 if d.startswith("the") else -1] in p.text.split()
                                                  for d in own)]
    assert complement, "some paraphrases should name the other floors instead"
    for text in complement:
        w = text.replace(",", " , ").split()
        assert "first" in w and "third" in w, text
        i = min(j for j, t in enumerate(w) if t in ("floor", "floors"))  # the first storey named
        assert {"avoid", "avoiding", "off", "not", "don't", "n't"} & set(w[max(0, i - 8): i]), text
    assert all(p.formula == f for p in outs)
    # a room is not a storey: its paraphrases never name another room
    _, outs = _outputs(dom, "F landmark_1 & G blue_room", seeds=range(3))
    for p in outs:
        assert not {"red", "green", "yellow", "purple", "orange"} & set(p.text.split()), p.text


def test_floors_take_level_verbs_and_rooms_do_not():
    dom = load_domain("drone")
    _, outs = _outputs(dom, "F third_floor", seeds=range(4), n=8)
    _, rooms = _outputs(dom, "F red_room", seeds=range(4), n=8)
    level = ("take the stairs", "go up to", "go down to", "fly up to", "fly down to")
    assert not any(v in p.text for p in rooms for v in level)
    r = Realiser(dom, RandomChoice(random.Random(1)))
    said = {r.fill("{go:a}", {"a": "third_floor"}) for _ in range(300)}
    assert any(any(v in s for v in level) for s in said)


def test_always_avoid_wording_only_where_the_domain_lacks_f_a_and_g_not_b():
    drone, cleanup = load_domain("drone"), load_domain("cleanup")
    assert parse_infix("F red_room & G !green_room") not in drone.formula_set
    strict = "F green_room & G !yellow_room"
    assert parse_infix(strict) in cleanup.formula_set
    _, outs = _outputs(drone, "F(red_room & !green_room)")
    assert any({"always", "never"} & set(p.text.split()) for p in outs)
    loose = None
    for f in cleanup.formulas:
        text = cleanup.print(f, "raw")
        if text.startswith("F (") and "& ~" in text and "F (" not in text[3:]:
            loose = f
            break
    if loose is not None:
        para = RulesParaphraser(cleanup, RulesConfig(seed=0, noise=0.0))
        outs = para.paraphrase(backtranslate(loose, cleanup), loose, 40)
        assert not any({"always", "never"} & set(p.text.split()) for p in outs)


def test_only_a_flying_robot_is_told_to_fly():
    drone, cleanup = load_domain("drone"), load_domain("cleanup")
    assert Realiser(drone).aerial and not Realiser(cleanup).aerial
    for dom, f in ((drone, "F(blue_room & F green_room)"), (cleanup, "F(blue_room & F green_room)")):
        _, outs = _outputs(dom, f, seeds=range(8), n=20)
        flies = [p.text for p in outs if {"fly", "flying"} & set(p.text.split())]
        assert bool(flies) == (dom is drone), flies[:3]
