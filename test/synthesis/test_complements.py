"""Set complements and room partitions: "not b" said by the rest of b's set keeps its meaning.

The oracles read a command as a person would (which colours are to be picked up; which room
is kept out of); they know nothing of the lexicon's wordings.
"""

from __future__ import annotations

import re

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import parse_infix
from nl2ltl_ros.synthesis import backtranslate
from nl2ltl_ros.synthesis.complements import complement_classes, room_partition
from nl2ltl_ros.synthesis.paraphrase.rules import RulesConfig, RulesParaphraser
from nl2ltl_ros.synthesis.templates import template_sentences

PICK_COLOURS = {"red", "blue", "yellow", "green"}
#: the other names pick.yaml gives a colour ("orange" for red): read as the colour they name
OTHER_NAMES = {n: w for w, names in load_domain("pick").value_names for n in names}
#: words that put the colour after them outside the set ("all but red", "leave the red ones")
EXCLUDERS = {"not", "non", "but", "except", "other", "than", "leave", "leaving", "ignore", "ignoring",
             "skip", "skipping", "unless", "apart", "save", "touch", "isn't"}


def _outputs(domain, formula, n=40, seeds=range(6)):
    out = []
    for seed in seeds:
        para = RulesParaphraser(domain, RulesConfig(seed=seed, noise=0.0))
        out += para.paraphrase(backtranslate(formula, domain), formula, n)
    return out


def kept_colours(text: str, other_names: dict = None) -> set[str]:
    """The colours a pick command asks for: the ones it names, or all but the ones it excepts
    (``other_names``: name → the colour it stands for; default pick.yaml's)."""
    names = OTHER_NAMES if other_names is None else other_names
    w = [names.get(t, t) for t in text.replace(",", " , ").replace(".", " . ").split()]
    named = [(i, c) for i, c in enumerate(w) if c in PICK_COLOURS]
    excluded = {c for i, c in named if EXCLUDERS & set(w[max(0, i - 4): i])}
    if excluded:
        return PICK_COLOURS - excluded
    return {c for _, c in named} or set(PICK_COLOURS)


def test_the_oracle_reads_hand_written_commands():
    assert kept_colours("pick up the blue , green and yellow blocks") == {"blue", "green", "yellow"}
    assert kept_colours("pick up all cubes , but leave the red ones") == {"blue", "green", "yellow"}
    assert kept_colours("grab every block that is not yellow") == {"blue", "green", "red"}
    assert kept_colours("put all the cubes in the crate") == PICK_COLOURS


def test_complement_classes_are_read_off_the_domain_file():
    classes = complement_classes(load_domain("pick"))
    assert set(classes) == {"non_red_cubes", "non_blue_cubes", "non_yellow_cubes", "non_green_cubes"}
    red = classes["non_red_cubes"]
    assert (red.excluded, set(red.rest), red.universe) == ("red", {"blue", "yellow", "green"}, "any_cubes")
    for name in ("drone", "cleanup", "office"):
        assert complement_classes(load_domain(name)) == {}


def test_rooms_are_a_partition_only_where_every_place_is_a_room():
    assert set(room_partition(load_domain("cleanup"))) == {"blue_room", "red_room", "yellow_room", "green_room"}
    for name in ("drone", "pick"):  # drone mixes rooms with landmarks and floors
        assert room_partition(load_domain(name)) == ()


@pytest.mark.parametrize("ap,colour", [("non_red_cubes", "red"), ("non_green_cubes", "green")])
def test_a_complement_is_said_by_the_colours_it_keeps_or_by_excepting_the_other(ap, colour):
    dom = load_domain("pick")
    f = parse_infix(f"G((scan U !{ap}) & F {ap})")
    outs = _outputs(dom, f)
    rest = PICK_COLOURS - {colour}
    listed = excepted = 0
    for p in outs:
        assert p.formula == f
        assert kept_colours(p.text) == rest, p.text
        words = set(p.text.replace(",", " ").split())
        listed += colour not in words and rest <= words
        excepted += bool(re.search(rf"\b(leave|ignore|ignoring|skip|skipping|except|but|apart)\b.*\b{colour}\b",
                                   p.text))
    assert listed >= 3 and excepted >= 10, (listed, excepted)


def test_any_cubes_is_never_said_with_an_exception():
    dom = load_domain("pick")
    f = parse_infix("G((scan U !any_cubes) & F any_cubes)")
    outs = _outputs(dom, f)
    assert any(re.search(r"\b(colou?red|colou?rs?)\b", p.text) for p in outs)
    for p in outs:
        assert p.formula == f
        assert kept_colours(p.text) == PICK_COLOURS, p.text


def test_back_translation_keeps_the_domain_words():
    dom = load_domain("pick")
    f = parse_infix("G((scan U !non_red_cubes) & F non_red_cubes)")
    assert all("any non red cubes" in s for s in template_sentences(dom, f))
    assert "push the chair into the green room" in backtranslate(
        parse_infix("F(red_room & F green_room_with_chair)"), load_domain("cleanup"))


def test_the_room_that_is_not_b_is_kept_out_of_and_the_rest_are_named_with_not_b():
    dom = load_domain("cleanup")
    f = parse_infix("F blue_room & G !green_room")
    outs = _outputs(dom, f)
    partition = 0
    for p in outs:
        assert p.formula == f
        w = p.text.replace(",", " , ").split()
        if "yellow" in w or "red" in w:  # the other rooms named: only beside "not green"
            assert "green" in w and {"not", "non", "than", "but"} & set(w[max(0, w.index("green") - 5): w.index("green")]), p.text
        partition += bool(re.search(r"(that is not|that isn't|which is not|non|other than|but) (the )?green", p.text))
    assert partition >= 5


def test_rooms_wordings_stay_out_of_a_domain_of_mixed_places():
    dom = load_domain("drone")
    outs = _outputs(dom, parse_infix("F blue_room & G !green_room"), seeds=range(3))
    assert not any(re.search(r"that is not|non green|other than", p.text) for p in outs)
    assert not any(re.search(r"\bto (blue|green)\b(?! (room|area))", p.text) for p in outs)  # no bare colour


def test_a_moved_object_may_be_called_generically():
    dom = load_domain("cleanup")
    f = parse_infix("F(red_room & F green_room_with_chair)")
    outs = _outputs(dom, f)
    generic = [p for p in outs if re.search(r"\bthe (object|item|thing)\b", p.text)]
    assert generic and all(p.formula == f and "green" in p.text for p in generic)
