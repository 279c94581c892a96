"""Back-translation: every structure of every domain, and random formulas of the whole grammar."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.ltl import Atom, Binary, Constant, Op, Unary, parse_infix
from nl2ltl_ros.ltl.grammar import OP_SPECS
from nl2ltl_ros.synthesis import backtranslate, backtranslations
from nl2ltl_ros.synthesis.realise import TemplateError
from nl2ltl_ros.synthesis.templates import check_templates

DOMAINS = ("drone", "cleanup", "pick")


def _mentions(domain, name: str, text: str) -> bool:
    """The sentence names the AP by its first description or one of its actions."""
    ap = domain.ap(name)
    return any(t in text for t in (ap.descriptions[:1] + ap.actions) or (ap.phrase,))


@pytest.mark.parametrize("name", DOMAINS)
def test_every_formula_of_every_structure_gets_a_complete_sentence(name):
    dom = load_domain(name)
    check_templates(dom)
    structures = set()
    for f in dom.formulas:
        structures.add(dom.structure_of(f).name)
        for text in backtranslations(dom, f):
            assert text and "{" not in text and "}" not in text, (f, text)
            placeholders = dom.structure_of(f).placeholders
            _, assignment = next((s, a) for s in [dom.structure_of(f)] for a in s.assignments()
                                 if s.instantiate(a) == f)
            for p in placeholders:
                assert _mentions(dom, assignment[p], text), (f, text)
    assert structures == {s.name for s in dom.structures}


def test_structured_english_of_the_drone_structures():
    dom = load_domain("drone")
    expected = {
        "F blue_room": "go to the blue room",
        "F(blue_room & F green_room)": "go to the blue room , and then go to the green room",
        "F blue_room & G green_room": "go to the blue room , and always stay in the green room",
        "F(blue_room & !green_room)": "go to the blue room , and avoid the green room",
        "!blue_room U green_room": "avoid the blue room until you reach the green room",
        "F(third_floor & F landmark_2)": "go to the third floor , and then go to landmark 2",
    }
    for text, sentence in expected.items():
        assert backtranslate(parse_infix(text), dom) == sentence


def test_human_templates_fill_cleanup_and_pick():
    cleanup, pick = load_domain("cleanup"), load_domain("pick")
    assert backtranslations(cleanup, cleanup.parse("F & B F R")) == ["go to the blue room first , and then go to the red room"]
    assert backtranslations(cleanup, cleanup.parse("F & R F X")) == [
        "go to the red room first , and then push the chair into the blue room"]
    assert backtranslations(cleanup, cleanup.parse("& F B G ! Y")) == [
        "go to the blue room , and do not ever go to the yellow room"]
    assert backtranslations(pick, pick.parse("G & U S ! C F C"))[0] == (
        "look for and pick up any non green cubes and put them in the crate")
    # the rule-based translator is still available for a templated domain
    rules = backtranslations(cleanup, cleanup.parse("F & B F R"), mode="rules")
    assert rules == ["go to the blue room , and then go to the red room"]


def test_back_translation_has_a_rule_for_every_operator_of_the_grammar():
    dom = load_domain("drone")
    a, b = Atom("blue_room"), Atom("red_room")
    for op, spec in OP_SPECS.items():
        f = Unary(op, a) if spec.arity == 1 else Binary(op, Unary(Op.NEXT, a), Unary(Op.NOT, b))
        text = backtranslate(f, dom)
        assert "the blue room" in text and "{" not in text, (op, text)


def test_unknown_atom_and_bad_template_are_clear_errors():
    dom = load_domain("drone")
    with pytest.raises(KeyError, match="kitchen"):
        backtranslate(Atom("kitchen"), dom)
    from dataclasses import replace

    bad = replace(dom.structures[0], english=("go to {z}",))
    with pytest.raises(TemplateError, match=r"\{z\}"):
        check_templates(replace(dom, structures=(bad,)))


_DRONE = load_domain("drone")
_atoms = st.sampled_from(_DRONE.atom_names).map(Atom)
_leaves = st.one_of(_atoms, st.sampled_from([Constant(True), Constant(False)]))
_formulas = st.recursive(
    _leaves,
    lambda sub: st.one_of(
        st.builds(Unary, st.sampled_from([op for op, s in OP_SPECS.items() if s.arity == 1]), sub),
        st.builds(Binary, st.sampled_from([op for op, s in OP_SPECS.items() if s.arity == 2]), sub, sub),
    ),
    max_leaves=8,
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_formulas)
def test_random_grammar_formulas_get_a_sentence_naming_every_atom(f):
    from nl2ltl_ros.ltl import atoms

    text = backtranslate(f, _DRONE)
    assert text.strip() and "{" not in text and "}" not in text
    for name in atoms(f):
        assert _DRONE.ap(name).descriptions[0] in text, (f, text)
    assert backtranslate(f, _DRONE) == text  # deterministic
