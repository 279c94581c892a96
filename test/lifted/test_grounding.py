"""Lexical grounding: mentions, ambiguity, unknown references, a new YAML domain, domain-safe grounding."""

from __future__ import annotations

import pytest

from nl2ltl_ros.domain import load_domain
from nl2ltl_ros.lifted.grounding import GroundingError, ground, lift, lift_formula, lift_with_readings
from nl2ltl_ros.lifted.patterns import lifted_domain
from nl2ltl_ros.ltl.ast import atoms
from nl2ltl_ros.ltl.infix import parse_infix

NEW_DOMAIN = """
name: lab
description: a test lab
atomic_propositions:
  - {name: freezer, phrase: the freezer, descriptions: [the freezer, the cold box]}
  - {name: bench_1, phrase: bench 1, descriptions: [bench 1, the first bench]}
  - {name: bench_2, phrase: bench 2, descriptions: [bench 2, the second bench]}
  - {name: sink, phrase: the sink, descriptions: [the sink, the wash basin]}
structures:
  - {name: visit, template: "F a"}
"""


@pytest.fixture
def lab(tmp_path):
    p = tmp_path / "lab.yaml"
    p.write_text(NEW_DOMAIN)
    return load_domain(p)


def test_placeholders_follow_first_mention_and_repeat_for_the_same_ap():
    cmd = lift("go to the green room after the blue room , then back to the green room", load_domain("drone"))
    assert cmd.text == "go to alpha after bravo , then back to alpha"
    assert dict(cmd.mapping) == {"alpha": "green_room", "bravo": "blue_room"}
    assert not cmd.problems


def test_numbers_descriptions_and_one_letter_typos_ground():
    drone = load_domain("drone")
    assert dict(lift("fly to landmark three then the top floor", drone).mapping) == {
        "alpha": "landmark_3", "bravo": "third_floor"}
    assert dict(lift("go to the yelow room", drone).mapping) == {"alpha": "yellow_room"}


def test_a_part_joins_its_neighbour_when_together_they_name_one_ap():
    cmd = lift("go to the red room and push the chair into the blue room", load_domain("cleanup"))
    assert dict(cmd.mapping) == {"alpha": "red_room", "bravo": "blue_room_with_chair"}
    # alone, "blue room" is the room, not the chair goal
    assert dict(lift("go to the blue room", load_domain("cleanup")).mapping) == {"alpha": "blue_room"}


def test_ambiguous_reference_names_every_candidate():
    cmd = lift("go to the room and then landmark 2", load_domain("drone"))
    assert dict(cmd.mapping) == {"alpha": "landmark_2"}
    (problem,) = cmd.problems
    assert problem.status == "ambiguous"
    assert set(problem.candidates) == {a.name for a in load_domain("drone").aps if "room" in a.tags}
    assert "could be" in cmd.question()


def test_unknown_colour_and_unknown_place_are_reported():
    cleanup = load_domain("cleanup")
    (purple,) = lift("go to the purple room", cleanup).problems
    assert purple.status == "unknown" and purple.text == "purple room"
    cmd = lift("fly to the garage", load_domain("drone"))
    assert [m.status for m in cmd.problems] == ["unknown"] and not cmd.mapping
    assert "names nothing" in cmd.question()


def test_a_new_yaml_domain_grounds_without_code_or_training(lab):
    cmd = lift("take the sample from the cold box to the second bench", lab)
    assert dict(cmd.mapping) == {"alpha": "freezer", "bravo": "bench_2"}
    f = ground(parse_infix("F(alpha & F bravo)"), cmd.mapping, lab)
    assert atoms(f) == {"freezer", "bench_2"}
    (problem,) = lift("wipe the bench", lab).problems
    assert set(problem.candidates) == {"bench_1", "bench_2"}


def test_readings_give_problem_mentions_a_placeholder(lab):
    cmd, readings = lift_with_readings("go to the bench and then the sink", lab, {"bench": ["bench_1", "bench_2"]})
    assert cmd.text == "go to alpha and then bravo"
    assert readings == [["bench_1", "bench_2"], ["sink"]]


def test_grounding_never_emits_an_ap_outside_the_domain(lab):
    lifted = parse_infix("F(alpha & F bravo)")
    with pytest.raises(GroundingError, match="placeholder 'bravo'"):
        ground(lifted, {"alpha": "sink"}, lab)
    with pytest.raises(GroundingError, match="no atomic proposition 'blue_room'"):
        ground(lifted, {"alpha": "sink", "bravo": "blue_room"}, lab)


def test_lifting_a_label_and_grounding_it_round_trip():
    drone = load_domain("drone")
    f = drone.parse("F ( blue_room & F ( green_room ) )")
    mapping = {"alpha": "green_room", "bravo": "blue_room"}
    g = lift_formula(f, mapping)
    assert lifted_domain().print(g, "infix") == "F ( bravo & F ( alpha ) )"
    assert lifted_domain().print(g) == "F & bravo F alpha"  # the lifted labels are prefix: half the tokens
    assert ground(g, mapping, drone) == f
    with pytest.raises(GroundingError):
        lift_formula(f, {"alpha": "green_room"})


def test_an_ordinal_alone_is_an_adverb_not_a_reference():
    cmd = lift("first go to landmark two , then the yellow room first", load_domain("drone"))
    assert dict(cmd.mapping) == {"alpha": "landmark_2", "bravo": "yellow_room"} and not cmd.problems
    assert dict(lift("go to the onest floor", load_domain("drone")).mapping) == {"alpha": "first_floor"}


def test_a_negated_reference_is_the_complement_of_the_ap_it_names():
    cleanup = load_domain("cleanup")
    cmd = lift("go through the room that isn't yellow to get to the green room", cleanup)
    assert cmd.text == "go through not alpha to get to bravo"
    assert dict(cmd.mapping) == {"alpha": "yellow_room", "bravo": "green_room"} and not cmd.problems
    # a domain whose own REs say "not" (pick's non red cubes) grounds the whole phrase to that AP
    pick = load_domain("pick")
    for said in ("all but the red cubes", "every block other than the red ones", "the blocks except for the red ones"):
        assert dict(lift(f"pick up {said}", pick).mapping) == {"alpha": "non_red_cubes"}, said


def test_an_object_takes_the_place_it_goes_with():
    cleanup = load_domain("cleanup")
    cmd = lift("go to the red room , get the chair and then go back to the blue room", cleanup)
    assert dict(cmd.mapping) == {"alpha": "red_room", "bravo": "blue_room_with_chair"} and not cmd.problems
    assert "chair" in cmd.text  # the object stays words; the place is the reference
    # without a place that picks one, the object is still ambiguous
    (problem,) = lift("go to the red room and get the chair", cleanup).problems
    assert set(problem.candidates) == {"blue_room_with_chair", "green_room_with_chair"}


def test_a_kind_and_its_narrower_mention_are_one_reference():
    cmd = lift("scan for blocks and pick up all but the red ones", load_domain("pick"))
    assert dict(cmd.mapping) == {"alpha": "scan", "bravo": "non_red_cubes"}
    assert cmd.text.split().count("bravo") == 2
    # two different places of one kind stay two references
    drone = load_domain("drone")
    assert dict(lift("go to the blue room then the green room", drone).mapping) == {
        "alpha": "blue_room", "bravo": "green_room"}


def test_an_unknown_colour_after_an_ambiguous_mention_is_part_of_it():
    (problem,) = lift("pick up any block that is not pink", load_domain("pick")).problems
    assert problem.status == "ambiguous" and problem.text.endswith("pink")
    assert set(problem.candidates) == {"non_red_cubes", "non_blue_cubes", "non_yellow_cubes", "non_green_cubes"}


def test_a_list_of_all_colours_but_one_is_the_complement_ap():
    pick = load_domain("pick")
    cmd = lift("pick up the yellow , green and blue blocks while ignoring the red blocks", pick)
    assert dict(cmd.mapping) == {"alpha": "non_red_cubes"} and not cmd.problems
    # two of four colours are no complement: each stays its own reference
    assert len(lift("pick up the red and blue cubes", pick).mapping) == 2
    # a domain without complement APs never reads a colour list so
    assert len(lift("go to the red or blue room then the green room", load_domain("cleanup")).mapping) == 3
